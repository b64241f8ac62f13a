// A run's result folder from its RunResult, driven by the output table (sim/outputs.hpp):
// timeseries.csv, summary.json (status, convergence history, statistics, solver counts),
// field snapshots (CSV, VTU, PVD), the resolved case and the command line.
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "film/film_model.hpp"
#include "io/case.hpp"
#include "sim/simulation.hpp"

namespace pg::sim {

/// How the run was asked for, recorded in its folder.
struct RunInfo {
  std::string case_path;
  std::string command_line;
};

/// The time series: one column per time-series quantity ("name [unit]"), one row a sample.
std::string timeseries_csv(const std::vector<dynamics::PistonSnapshot>& samples);

/// Mean, min and max of every time-series quantity over the samples.
nlohmann::ordered_json statistics(const std::vector<dynamics::PistonSnapshot>& samples);

/// Contiguous shaft-angle intervals [deg] with asperity contact, merged across 360° → 0°.
std::vector<std::pair<double, double>> mixed_intervals(
    const std::vector<dynamics::PistonSnapshot>& samples, double step_deg);

/// summary.json of a run (without the snapshot list, which write_run_folder adds).
/// The summary's "periodic" object: method, work, multipliers and verdict or diagnosis.
nlohmann::ordered_json periodic_json(const io::Case& c, const PeriodicOutcome& p, int revolutions);

nlohmann::ordered_json run_summary(const io::Case& c, const RunResult& r, const RunInfo& info);

/// What the result folder of the case takes on disk, roughly: time series rows, snapshot
/// fields (CSV and two VTU per snapshot) and the small files. Calibrated on the baseline
/// (620 B per time-series row, 280 B per mesh node and snapshot) with a margin of 1.25.
std::uintmax_t estimated_run_folder_bytes(const io::Case& c);

/// The part of it one field snapshot takes (CSV and two VTU): also a `film --out` folder.
std::uintmax_t estimated_field_bytes(const io::Case& c);

/// Writes the result folder `dir` (created if needed): every file above. Field snapshots are
/// solved again from the recorded film states at output.snapshot_angles and at the minimum
/// MOFT, in a workspace of their own. Returns the summary that was written.
nlohmann::ordered_json write_run_folder(const std::filesystem::path& dir, const io::Case& c,
                                        const RunResult& r,
                                        const std::shared_ptr<const film::FilmModel>& film_model,
                                        const RunInfo& info);

}  // namespace pg::sim
