// The one table of output quantities: name, SI unit, description, accessor, and where each
// appears (the time series, summary.json statistics, `film` results and state, the sweep
// index). Every writer and the generated docs/outputs.md and python/pistongap/outputs.json
// (which the Python package reads instead of spelling names itself) come from it.
#pragma once

#include <span>
#include <string>
#include <string_view>

#include "dynamics/micro_motion.hpp"

namespace pg::sim {

/// Where a quantity appears (bit flags).
enum OutputUse : unsigned {
  kTimeSeries = 1u << 0,  // a column of timeseries.csv, with mean/min/max in summary.json
  kFilmResult = 1u << 1,  // a key of `results` in the `film` command's results.json
  kFilmState = 1u << 2,   // a key of `state` in the `film` command's results.json
  kIndexMin = 1u << 3,    // <name>_min in a sweep's index
  kIndexMean = 1u << 4,   // <name>_mean in a sweep's index
  kIndexMax = 1u << 5,    // <name>_max in a sweep's index
};

struct OutputQuantity {
  std::string_view name;
  std::string_view unit;  // SI (shaft_angle: deg)
  std::string_view description;
  double (*value)(const dynamics::PistonSnapshot&);
  unsigned uses;
};

/// Every output quantity, in the order of the time-series columns.
std::span<const OutputQuantity> output_quantities();

/// The quantity called `name`; throws std::out_of_range for a name that is not one.
const OutputQuantity& output_quantity(std::string_view name);

/// A snapshot that holds only a film solve (for the `film` command's results).
dynamics::PistonSnapshot film_snapshot(const film::FilmState& state, const film::FilmLoads& loads);

/// docs/outputs.md: every quantity, run status and exit code (`pistongap output-reference`).
std::string outputs_markdown();

/// python/pistongap/outputs.json: the same as machine-readable JSON
/// (`pistongap output-reference --json`).
std::string outputs_json();

}  // namespace pg::sim
