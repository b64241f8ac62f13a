// pistongap command line.
#include <CLI/CLI.hpp>
#include <cstdio>
#include <exception>
#include <string>

#include <fmt/format.h>
#include <cerrno>
#include <cstring>

#include "app/commands.hpp"
#include "app/console.hpp"
#include "app/interrupt.hpp"
#include "core/error.hpp"
#include "pistongap/version.hpp"

namespace {

int run(int argc, char** argv) {
  CLI::App app{"pistongap: the lubricated piston/bore gap of swash-plate axial piston pumps"};
  app.set_version_flag("--version", fmt::format("pistongap {} ({})", pg::kVersion, pg::kGitCommit));
  app.require_subcommand(1);

  pg::app::CheckOptions check;
  auto* check_cmd =
      app.add_subcommand("check", "Validate a case; print resolved values and derived quantities");
  check_cmd->add_option("case", check.case_path, "Case file (TOML)")->required();
  check_cmd->add_option(
      "--set", check.overrides,
      "Override a case key: --set KEY=VALUE (repeatable), e.g. --set pump.tilt=\"14 deg\"");
  check_cmd->add_option("--resolved", check.resolved_out,
                        "Also write the resolved case (TOML) to this file");

  pg::app::FilmOptions film;
  auto* film_cmd =
      app.add_subcommand("film", "Solve the gap for one piston pose (docs/model.md §2-6)");
  film_cmd->add_option("case", film.case_path, "Case file (TOML)")->required();
  film_cmd->add_option("pose", film.pose_path, "Pose file (TOML with a [pose] table)")->required();
  film_cmd->add_option("--set", film.overrides,
                       "Override a case key: --set KEY=VALUE (repeatable)");
  film_cmd->add_option("--out", film.out_dir,
                       "Write results.json, fields.csv, VTU fields and the resolved case here");
  film_cmd->add_option("--json", film.json_path, "Write the JSON result to this file");
  auto* from_opt = film_cmd->add_option(
      "--from", film.from_pose_path,
      "Start pose file of a path: solve there, then at --steps poses evenly spaced on the "
      "straight line to the pose, each warm-started from the last (loads per step; path.csv)");
  film_cmd->add_option("--steps", film.path_steps, "Solves along the --from path after its start")
      ->check(CLI::Range(1, 100000))
      ->needs(from_opt);
  film_cmd->add_flag("!--no-wrapped", film.wrapped_vtu, "Skip the wrapped (3-D cylinder) VTU");
  film_cmd->add_flag("--overwrite", film.overwrite,
                     "Replace an existing --out result folder whole (default: refuse)");

  pg::app::RunOptions run;
  auto* run_cmd = app.add_subcommand(
      "run", "Simulate revolutions until periodic; write time series and summary");
  run_cmd->add_option("case", run.case_path, "Case file (TOML)")->required();
  run_cmd->add_option("--set", run.overrides, "Override a case key: --set KEY=VALUE (repeatable)");
  run_cmd->add_option("--out", run.out_dir, "Result folder (default results/<case name>)");
  run_cmd->add_flag("--quiet", run.quiet, "No progress output");
  run_cmd->add_flag("--overwrite", run.overwrite,
                    "Replace an existing result folder whole (default: refuse)");

  pg::app::RunOptions bench;
  auto* bench_cmd = app.add_subcommand("bench", "Time a whole run of a case (no files written)");
  bench_cmd->add_option("case", bench.case_path, "Case file (TOML)")->required();
  bench_cmd->add_option("--set", bench.overrides,
                        "Override a case key: --set KEY=VALUE (repeatable)");
  bench_cmd->add_flag("--rigid-reference", bench.rigid_reference,
                      "Then time the same case with rigid bodies, constant viscosity and a "
                      "Newtonian shear, and print the ratios");

  pg::app::ElasticOptions elastic;
  auto* elastic_cmd = app.add_subcommand(
      "elastic", "Influence operators of the elastic bushing and piston (docs/model.md §13)");
  elastic_cmd->add_option("case", elastic.case_path, "Case file (TOML)")->required();
  elastic_cmd->add_option("--set", elastic.overrides,
                          "Override a case key: --set KEY=VALUE (repeatable)");
  elastic_cmd->add_option("--out", elastic.out_dir,
                          "Write elastic.json, VTU fields (uniform and patch loads) and the "
                          "resolved case here");
  elastic_cmd->add_option("--cache-dir", elastic.cache_dir,
                          "Operator cache folder (default $PISTONGAP_CACHE_DIR, else "
                          "$XDG_CACHE_HOME/pistongap, else ~/.cache/pistongap)");
  elastic_cmd->add_flag("--rebuild", elastic.rebuild,
                        "Build the operators even when the cache holds them");
  elastic_cmd->add_flag("--overwrite", elastic.overwrite,
                        "Replace an existing --out result folder whole (default: refuse)");
  elastic_cmd->add_flag("--quiet", elastic.quiet, "No progress output from the solids");

  pg::app::PlotOptions plot;
  auto* plot_cmd = app.add_subcommand(
      "plot", "Figures (PNG, SVG) and report.md/report.html of a run or sweep folder");
  plot_cmd->add_option("folder", plot.folder, "Result folder")->required();
  plot_cmd->add_flag("--quiet", plot.quiet, "Do not list the files written");

  pg::app::CompareOptions compare;
  auto* compare_cmd = app.add_subcommand(
      "compare", "Two or more run folders side by side: overlaid figures and a table");
  compare_cmd->add_option("folders", compare.folders, "Run folders (two or more)")->required();
  compare_cmd->add_option("--out", compare.out, "Comparison folder to write")->required();
  compare_cmd
      ->add_option("--label", compare.labels,
                   "A run's label, once per folder in their order (default: case names)")
      ->expected(1)
      ->multi_option_policy(CLI::MultiOptionPolicy::TakeAll);
  compare_cmd->add_flag("--overwrite", compare.overwrite,
                        "Replace an existing --out folder whole (default: refuse)");
  compare_cmd->add_flag("--quiet", compare.quiet, "Do not list the files written");

  pg::app::SweepOptions sweep;
  auto* sweep_cmd = app.add_subcommand(
      "sweep", "Run a design study (sweep file) locally in parallel or under mpirun");
  sweep_cmd->add_option("sweep", sweep.sweep_path, "Sweep file (TOML)")->required();
  sweep_cmd->add_option("--out", sweep.out_dir, "Sweep folder (default results/<sweep name>)");
  sweep_cmd->add_option("--set", sweep.overrides,
                        "Override a case key in every case: --set KEY=VALUE (repeatable)");
  sweep_cmd
      ->add_option("-j,--jobs", sweep.jobs,
                   "Cases run at once (default: the core count; per rank under MPI: 1)")
      ->check(CLI::NonNegativeNumber);
  sweep_cmd->add_flag("--resume", sweep.resume,
                      "Continue a sweep folder: check every finished case, rerun the rest");
  sweep_cmd->add_flag("--retry-failed", sweep.retry_failed,
                      "With --resume: rerun the cases that failed, too");
  sweep_cmd->add_flag("--quiet", sweep.quiet, "No progress output");

  app.add_subcommand("case-reference", "Print the case-file reference (Markdown)");
  bool outputs_json = false;
  auto* outputs_cmd = app.add_subcommand(
      "output-reference", "Print the output quantities, run statuses and exit codes (Markdown)");
  outputs_cmd->add_flag("--json", outputs_json,
                        "Print them as JSON (python/pistongap/outputs.json)");

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? pg::kExitOk : pg::kExitUsage;
  }

  try {
    if (check_cmd->parsed()) return pg::app::run_check(check);
    if (run_cmd->parsed() || sweep_cmd->parsed()) pg::app::install_interrupt_handlers();
    if (run_cmd->parsed()) {
      run.command_line = pg::app::command_line(argc, argv);
      return pg::app::run_simulation(run);
    }
    if (bench_cmd->parsed()) return pg::app::run_bench(bench);
    if (elastic_cmd->parsed()) {
      pg::app::install_interrupt_handlers();
      elastic.command_line = pg::app::command_line(argc, argv);
      return pg::app::run_elastic(elastic);
    }
    if (plot_cmd->parsed()) return pg::app::run_plot(plot);
    if (compare_cmd->parsed()) return pg::app::run_compare(compare);
    if (sweep_cmd->parsed()) return pg::app::run_sweep(sweep);
    if (film_cmd->parsed()) {
      film.command_line = pg::app::command_line(argc, argv);
      return pg::app::run_film(film);
    }
    if (app.got_subcommand("case-reference")) return pg::app::run_case_reference();
    if (outputs_cmd->parsed()) return pg::app::run_output_reference(outputs_json);
  } catch (const std::exception& e) {
    return pg::app::report_failure(e);
  }
  return pg::kExitUsage;
}

}  // namespace

int main(int argc, char** argv) {
  int code = pg::kExitFailure;
  try {
    code = run(argc, argv);
  } catch (const std::exception& e) {
    pg::app::eprint("error: {}\n", e.what());
    return pg::kExitFailure;
  }
  // Output that could not be written (a full disk, a closed pipe) is a failure, not success.
  if (std::fflush(stdout) != 0 || std::ferror(stdout) != 0) {
    pg::app::eprint("error: cannot write the standard output: {}\n", std::strerror(errno));
    return code == pg::kExitOk ? pg::kExitFailure : code;
  }
  return code;
}
