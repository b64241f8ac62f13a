// Running a sweep: each case as a `pistongap run` child process writing its own
// folder atomically (a temporary folder renamed when complete), a local pool of workers or
// the ranks of an MPI job, resume after a kill, and the index of all cases.
#pragma once

#include <filesystem>
#include <functional>
#include <string>

#include <nlohmann/json.hpp>

#include "study/sweep.hpp"

namespace pg::study {

struct RunnerOptions {
  std::filesystem::path out_dir;
  int jobs = 1;               // local worker processes
  bool resume = false;        // skip completed cases of an existing sweep folder
  bool retry_failed = false;  // with resume: rerun failed cases (not only killed ones)
  bool quiet = false;         // no progress lines
  std::string executable;     // the pistongap binary that runs each case
  int rank = 0, ranks = 1;    // MPI: this process runs cases with index % ranks == rank
  bool mpi = false;
  // A signal received (0: none): no new case starts, the running ones are passed it once
  // and their interrupted folders recorded.
  std::function<int()> interrupted;
};

struct SweepTally {
  int total = 0, done = 0, skipped = 0, failed = 0;  // failed: not converged or invalid
  int rerun = 0;   // finished-looking cases that did not pass the resume check
  int signal = 0;  // the signal that interrupted the sweep (0: none)
};

/// What a case folder holds, checked on --resume and by the index (never trusted blindly).
struct CaseFolderCheck {
  bool finished = false;  // a complete record: keep it (and skip the case)
  std::string status;     // of the record ("" if there is none)
  std::string problem;    // why it is not finished, for the message
};

/// Checks cases/<id>: sweep_case.json present, parses, has the fields of its kind; a run
/// that ended (converged, not periodic) has a summary.json that parses, with the same status
/// and `expected_hash` (io::case_hash of the case it would run; "" skips this check).
/// Interrupted cases, cases killed by a signal, and with retry_failed failed ones, are not
/// finished.
CaseFolderCheck check_case_folder(const std::filesystem::path& dir,
                                  const std::string& expected_hash, bool retry_failed);

/// Prepares the sweep folder (sweep.toml, sweep.json; refuses an existing sweep folder
/// unless resuming it, and then checks that the cases are the same). Removes temporary
/// folders of cases that were in flight when a previous run was killed. Call on one
/// process only (rank 0), holding the folder's lock (io::FolderLock). Throws
/// pg::InputError.
void prepare_sweep_folder(const Sweep& s, const RunnerOptions& o);

/// Runs this process's share of the cases with up to o.jobs children at a time, skipping
/// the cases whose folders pass check_case_folder (a folder that does not is removed and
/// its case run again); rewrites the index after every case when o.ranks == 1.
SweepTally run_cases(const Sweep& s, const RunnerOptions& o);

/// The columns of a sweep's index row that come from a run's summary.json (revolutions,
/// mean leakage and friction power, mixed-lubrication intervals, stability, the output
/// table's index statistics under "statistics"); missing values are null. The Python
/// module's sweeps build their rows with it too.
nlohmann::ordered_json index_row_from_summary(const nlohmann::ordered_json& summary);

/// Writes DIR/index.csv and DIR/index.json from the case folders present (atomic files).
/// Returns the tally over all cases.
SweepTally write_index(const Sweep& s, const std::filesystem::path& out_dir);

}  // namespace pg::study
