// The pistongap subcommands. Each returns a process exit code (core/error.hpp).
#pragma once

#include <exception>
#include <string>
#include <vector>

#include "io/loader.hpp"

namespace pg::app {

/// Prints "error: <what>" on stderr (after flushing stdout) and returns the exit code of the
/// failure: kExitInvalidInput for a pg::InputError, kExitFailure otherwise.
int report_failure(const std::exception& e);

/// The program's arguments joined by spaces, as recorded in command.txt.
std::string command_line(int argc, char** argv);

/// Loads a case file with --set overrides and checks its geometry over a revolution
/// (io::load_case + pump::validate_geometry). Throws pg::InputError.
io::LoadedCase load_checked_case(const std::string& path,
                                 const std::vector<std::string>& overrides);

struct CheckOptions {
  std::string case_path;
  std::vector<std::string> overrides;
  std::string resolved_out;  // write the resolved case here ("" = no file)
};

/// `pistongap check`: validate a case, print the resolved values and derived quantities.
int run_check(const CheckOptions& options);

struct FilmOptions {
  std::string case_path;
  std::string pose_path;
  std::vector<std::string> overrides;
  std::string out_dir;    // "" = no folder
  std::string json_path;  // "" = no separate JSON file
  // --from: a pose file to start a path of film solves at, the pose being its end ("" =
  // one solve); --steps: the solves after the start (docs/user-guide.md, film path).
  std::string from_pose_path;
  int path_steps = 10;
  bool wrapped_vtu = true;
  bool overwrite = false;  // replace an existing --out result folder whole
  std::string command_line;
};

/// `pistongap film`: solve the gap for one pose; print the loads; write JSON, CSV and VTU.
int run_film(const FilmOptions& options);

struct RunOptions {
  std::string case_path;
  std::vector<std::string> overrides;
  std::string out_dir;           // "" = results/<case name>
  bool quiet = false;            // no progress output
  bool overwrite = false;        // replace an existing result folder whole
  bool rigid_reference = false;  // bench: also time the case rigid, constant viscosity
  std::string command_line;
};

/// `pistongap run`: revolutions until periodic; time series, summary, snapshots, written
/// into a staging folder and renamed into place (io/result_folder.hpp). SIGINT/SIGTERM end
/// it with status "interrupted" and exit code 130/143/129.
int run_simulation(const RunOptions& options);

/// `pistongap bench`: times one whole run of a case (no files) and prints steps and film
/// solves per revolution, time per film solve and per revolution.
int run_bench(const RunOptions& options);

struct ElasticOptions {
  std::string case_path;
  std::vector<std::string> overrides;
  std::string out_dir;    // "" = no folder (table only)
  std::string cache_dir;  // "" = elastic::default_cache_dir()
  bool rebuild = false;   // build even when the cache holds the operators
  bool overwrite = false;
  bool quiet = false;
  std::string command_line;
};

/// `pistongap elastic`: the bushing's and the piston's influence operators (from the cache,
/// or built by the pistongap-solid helper), their sizes, build times and largest
/// displacements per MPa; with --out, VTU fields and elastic.json.
int run_elastic(const ElasticOptions& options);

/// With elastic.model = "finite_element": builds the case's body operators that are not in
/// the default cache with the helper pistongap-solid (as `pistongap elastic` does), so that
/// the film model finds them. Throws on a failed build.
void ensure_elastic_operators(const std::string& case_path,
                              const std::vector<std::string>& overrides, const io::Case& c,
                              bool quiet);

struct PlotOptions {
  std::string folder;  // a run folder (pistongap run) or a sweep folder
  bool quiet = false;
};

/// `pistongap plot`: figures (PNG + SVG) and report.md/report.html of a result folder, by
/// the plotting package through /usr/bin/python3 (PISTONGAP_PYTHON overrides). Checks the
/// folder first; exit code 3 for a missing or malformed folder.
int run_plot(const PlotOptions& options);

struct CompareOptions {
  std::vector<std::string> folders;  // two or more run folders
  std::string out;                   // the comparison folder
  std::vector<std::string> labels;   // one per folder, or none (the case names)
  bool overwrite = false;
  bool quiet = false;
};

/// `pistongap compare`: two or more run folders side by side (overlaid figures, the
/// minimum-MOFT maps, compare.md and compare.json in `out`, written whole or not at all),
/// by the plotting package as `plot` is. Exit code 3 for a missing or malformed folder.
int run_compare(const CompareOptions& options);

struct SweepOptions {
  std::string sweep_path;
  std::vector<std::string> overrides;  // --set, applied to every case
  std::string out_dir;                 // "" = results/<sweep name>
  int jobs = 0;  // local workers (0: the core count); per rank under MPI (0: 1)
  bool resume = false;
  bool retry_failed = false;  // with resume: rerun the cases that failed, too
  bool quiet = false;
};

/// `pistongap sweep`: every case of a sweep file as its own run folder, in parallel locally
/// or over MPI ranks; index.csv/index.json; --resume after a kill. Exit 0 when every case
/// converged, 1 when some did not (recorded with their reason), 3 for a bad sweep file.
int run_sweep(const SweepOptions& options);

/// `pistongap case-reference`: print docs/case-reference.md.
int run_case_reference();

/// `pistongap output-reference [--json]`: print docs/outputs.md (or
/// python/pistongap/outputs.json).
int run_output_reference(bool json);

}  // namespace pg::app
