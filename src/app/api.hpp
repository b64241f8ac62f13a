// What the command line and the Python module (src/python) share: a pose's film state, a
// film solve's results, a case's derived quantities and committing a run's result folder.
// One implementation each, so that `pistongap film`/`check`/`run` and their Python
// counterparts give the same numbers and the same files.
#pragma once

#include <filesystem>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "film/film_solver.hpp"
#include "io/case.hpp"
#include "io/pose.hpp"
#include "io/result_folder.hpp"
#include "sim/recorder.hpp"
#include "sim/simulation.hpp"

namespace pg::app {

/// Checks a loaded case beyond its keys (`pistongap check`): the geometry over a revolution
/// (pump::validate_geometry) and the memory a run of its mesh needs against the machine's.
/// Throws pg::InputError.
void check_case(const io::Case& c);

/// The film state of `pose` for the solver's case (what the pose leaves out follows from its
/// shaft angle), checked: both edges on the piston body and in order, the piston axis within
/// two clearances of the bore axis at both edges. Throws pg::InputError naming `pose_name`
/// and the keys.
film::FilmState film_state_for_pose(const film::FilmSolver& solver, const io::Pose& pose,
                                    const std::string& pose_name);

/// results.json of a film solve: version, state, results and their units (from the output
/// table), solver counts. Throws pg::SolverError when a load is not finite.
nlohmann::ordered_json film_results_json(const film::FilmSolver& solver,
                                         const film::FilmState& state, const film::FilmLoads& loads,
                                         double wall_time_s);

/// One row of `pistongap check`'s derived quantities: its label and display text, and the
/// values it shows in SI (key, value, unit; two for a "min / max" row, none for a text).
struct DerivedQuantity {
  std::string label;
  std::string text;
  std::vector<std::pair<std::string, std::pair<double, std::string>>> values;
};

/// The derived quantities of a case (docs/user-guide.md `check`).
std::vector<DerivedQuantity> derived_quantities(const io::Case& c);

/// Writes the run's result folder into `folder`'s staging folder and commits it. When
/// writing fails (a full disk, an I/O error) the folder becomes a failure record alone and
/// this throws pg::SolverError saying so (or that nothing was written and the target is
/// unchanged). Returns the summary that was written.
nlohmann::ordered_json commit_run_folder(io::ResultFolder& folder, const io::Case& c,
                                         const sim::RunResult& r,
                                         const std::shared_ptr<const film::FilmModel>& film_model,
                                         const sim::RunInfo& info);

}  // namespace pg::app
