#include "sim/outputs.hpp"

#include <array>
#include <numbers>
#include <stdexcept>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "core/error.hpp"
#include "core/run_status.hpp"

namespace pg::sim {

namespace {

using S = dynamics::PistonSnapshot;
constexpr double kRadToDeg = 180.0 / std::numbers::pi;
constexpr unsigned kSeries = kTimeSeries;
constexpr unsigned kLoad = kTimeSeries | kFilmResult;  // a film load, recorded over time too
constexpr unsigned kState = kTimeSeries | kFilmState;  // a film input, recorded over time too

// clang-format off
constexpr std::array kQuantities = {
  OutputQuantity{"shaft_angle", "deg", "Shaft angle φ within the revolution (docs/model.md §1).", [](const S& s) { return s.shaft_angle * kRadToDeg; }, kSeries},
  OutputQuantity{"time", "s", "Time since the start of the run.", [](const S& s) { return s.time; }, kSeries},
  OutputQuantity{"gap_length", "m", "Lubricated length L_gap = ζ_ILE − ζ_OLE (docs/model.md §2.1).", [](const S& s) { return s.loads.gap_length; }, kLoad | kIndexMin | kIndexMax},
  OutputQuantity{"outer_edge", "m", "Outer (case-side) lubrication edge ζ_OLE, from the COM.", [](const S& s) { return s.film.outer_edge; }, kState},
  OutputQuantity{"inner_edge", "m", "Inner (chamber-side) lubrication edge ζ_ILE, from the COM.", [](const S& s) { return s.film.inner_edge; }, kState},
  OutputQuantity{"axial_velocity", "m/s", "Axial piston velocity v_p relative to the block, > 0 in the pumping stroke.", [](const S& s) { return s.film.axial_velocity; }, kState},
  OutputQuantity{"sliding_velocity", "m/s", "Circumferential sliding velocity u = ω R_p of the bore past the piston.", [](const S& s) { return s.film.sliding_velocity; }, kState},
  OutputQuantity{"chamber_pressure", "Pa", "Displacement-chamber pressure p_DC at the inner edge (docs/model.md §7).", [](const S& s) { return s.film.chamber_pressure; }, kState},
  OutputQuantity{"eccentricity_x", "m", "Eccentricity e_x of the piston axis at the COM (docs/model.md §1).", [](const S& s) { return s.film.ecc_x; }, kState},
  OutputQuantity{"eccentricity_y", "m", "Eccentricity e_y of the piston axis at the COM.", [](const S& s) { return s.film.ecc_y; }, kState | kIndexMax},
  OutputQuantity{"eccentricity_x_outer", "m", "Eccentricity e_x at the outer edge.", [](const S& s) { return s.film.ecc_x_at(s.film.outer_edge); }, kSeries},
  OutputQuantity{"eccentricity_y_outer", "m", "Eccentricity e_y at the outer edge.", [](const S& s) { return s.film.ecc_y_at(s.film.outer_edge); }, kSeries},
  OutputQuantity{"eccentricity_x_inner", "m", "Eccentricity e_x at the inner edge.", [](const S& s) { return s.film.ecc_x_at(s.film.inner_edge); }, kSeries},
  OutputQuantity{"eccentricity_y_inner", "m", "Eccentricity e_y at the inner edge.", [](const S& s) { return s.film.ecc_y_at(s.film.inner_edge); }, kSeries},
  OutputQuantity{"tilt_x", "rad", "Tilt θ_x of the piston about x.", [](const S& s) { return s.film.tilt_x; }, kState | kIndexMax},
  OutputQuantity{"tilt_y", "rad", "Tilt θ_y of the piston about y.", [](const S& s) { return s.film.tilt_y; }, kState | kIndexMin},
  OutputQuantity{"eccentricity_x_rate", "m/s", "Rate ė_x at the COM.", [](const S& s) { return s.film.ecc_x_rate; }, kFilmState},
  OutputQuantity{"eccentricity_y_rate", "m/s", "Rate ė_y at the COM.", [](const S& s) { return s.film.ecc_y_rate; }, kFilmState},
  OutputQuantity{"tilt_x_rate", "rad/s", "Rate θ̇_x.", [](const S& s) { return s.film.tilt_x_rate; }, kFilmState},
  OutputQuantity{"tilt_y_rate", "rad/s", "Rate θ̇_y.", [](const S& s) { return s.film.tilt_y_rate; }, kFilmState},
  OutputQuantity{"moft", "m", "Minimum oil-film thickness c − max|e| over the two edges; < 0 is asperity penetration (docs/model.md §2.2). With deformable bodies, the smallest nodal h = h_rigid + δ_bore + δ_piston.", [](const S& s) { return s.loads.moft; }, kLoad | kIndexMin | kIndexMean | kIndexMax},
  OutputQuantity{"moft_theta", "rad", "θ of the minimum film thickness.", [](const S& s) { return s.loads.moft_theta; }, kLoad},
  OutputQuantity{"moft_zeta", "m", "ζ of the minimum film thickness (an edge).", [](const S& s) { return s.loads.moft_zeta; }, kLoad},
  OutputQuantity{"force_x", "N", "Normal force on the piston along x, film pressure plus contact (docs/model.md §6).", [](const S& s) { return s.loads.force_x; }, kLoad},
  OutputQuantity{"force_y", "N", "Normal force on the piston along y.", [](const S& s) { return s.loads.force_y; }, kLoad},
  OutputQuantity{"moment_x", "N m", "Normal moment about x at the COM.", [](const S& s) { return s.loads.moment_x; }, kLoad},
  OutputQuantity{"moment_y", "N m", "Normal moment about y at the COM.", [](const S& s) { return s.loads.moment_y; }, kLoad},
  OutputQuantity{"contact_force_x", "N", "Asperity-contact part of force_x.", [](const S& s) { return s.loads.contact_force_x; }, kLoad},
  OutputQuantity{"contact_force_y", "N", "Asperity-contact part of force_y.", [](const S& s) { return s.loads.contact_force_y; }, kLoad},
  OutputQuantity{"contact_moment_x", "N m", "Asperity-contact part of moment_x.", [](const S& s) { return s.loads.contact_moment_x; }, kLoad},
  OutputQuantity{"contact_moment_y", "N m", "Asperity-contact part of moment_y.", [](const S& s) { return s.loads.contact_moment_y; }, kLoad},
  OutputQuantity{"friction_force_x", "N", "Friction force on the piston along x (viscous and contact).", [](const S& s) { return s.loads.friction_force_x; }, kLoad},
  OutputQuantity{"friction_force_y", "N", "Friction force on the piston along y.", [](const S& s) { return s.loads.friction_force_y; }, kLoad},
  OutputQuantity{"friction_force_axial", "N", "Axial friction force F_fz on the piston (+ζ).", [](const S& s) { return s.loads.friction_force_axial; }, kLoad},
  OutputQuantity{"friction_axial_viscous", "N", "Viscous part of the axial friction force.", [](const S& s) { return s.loads.friction_axial_viscous; }, kLoad | kIndexMean},
  OutputQuantity{"friction_axial_contact", "N", "Asperity-contact part of the axial friction force.", [](const S& s) { return s.loads.friction_axial_contact; }, kLoad | kIndexMean},
  OutputQuantity{"friction_moment_x", "N m", "Friction moment about x at the COM.", [](const S& s) { return s.loads.friction_moment_x; }, kLoad},
  OutputQuantity{"friction_moment_y", "N m", "Friction moment about y at the COM.", [](const S& s) { return s.loads.friction_moment_y; }, kLoad},
  OutputQuantity{"power_loss_viscous", "W", "Viscous friction power loss (docs/model.md §6).", [](const S& s) { return s.loads.power_loss_viscous; }, kLoad | kIndexMean},
  OutputQuantity{"power_loss_contact", "W", "Asperity-contact friction power loss.", [](const S& s) { return s.loads.power_loss_contact; }, kLoad | kIndexMean},
  OutputQuantity{"power_loss_total", "W", "Friction power loss, viscous plus contact.", [](const S& s) { return s.loads.power_loss_viscous + s.loads.power_loss_contact; }, kLoad},
  OutputQuantity{"leakage_outer_couette", "m^3/s", "Couette leakage at the outer edge into the case, positive from the chamber into the case (docs/model.md §6).", [](const S& s) { return s.loads.leakage_outer_couette; }, kLoad | kIndexMean},
  OutputQuantity{"leakage_outer_poiseuille", "m^3/s", "Poiseuille leakage at the outer edge into the case.", [](const S& s) { return s.loads.leakage_outer_poiseuille; }, kLoad | kIndexMean},
  OutputQuantity{"leakage_total", "m^3/s", "Leakage into the case, Couette plus Poiseuille at the outer edge.", [](const S& s) { return s.loads.leakage_outer_couette + s.loads.leakage_outer_poiseuille; }, kLoad | kIndexMean},
  OutputQuantity{"leakage_inner_couette", "m^3/s", "Couette flow out of the chamber at the inner edge.", [](const S& s) { return s.loads.leakage_inner_couette; }, kLoad},
  OutputQuantity{"leakage_inner_poiseuille", "m^3/s", "Poiseuille flow out of the chamber at the inner edge.", [](const S& s) { return s.loads.leakage_inner_poiseuille; }, kLoad},
  OutputQuantity{"contact_force", "N", "Total asperity-contact force ∫ p_c dA.", [](const S& s) { return s.loads.contact_force; }, kLoad | kIndexMean},
  OutputQuantity{"contact_area_fraction", "1", "Fraction of the gap in asperity contact.", [](const S& s) { return s.loads.contact_area_fraction; }, kLoad},
  OutputQuantity{"cavitated_area_fraction", "1", "Fraction of the gap that is cavitated.", [](const S& s) { return s.loads.cavitated_area_fraction; }, kLoad},
  OutputQuantity{"pressure_max", "Pa", "Largest film pressure.", [](const S& s) { return s.loads.pressure_max; }, kLoad},
  OutputQuantity{"bore_deformation_max", "m", "Largest outward bore displacement δ_bore over the gap (docs/model.md §13; 0 with rigid bodies).", [](const S& s) { return s.loads.bore_deformation_max; }, kLoad | kIndexMax},
  OutputQuantity{"piston_deformation_max", "m", "Largest inward piston displacement δ_piston over the gap (0 with rigid bodies).", [](const S& s) { return s.loads.piston_deformation_max; }, kLoad | kIndexMax},
  OutputQuantity{"piston_deformation_min", "m", "Smallest (most outward) piston displacement δ_piston over the gap.", [](const S& s) { return s.loads.piston_deformation_min; }, kLoad},
  OutputQuantity{"viscosity_max", "Pa s", "Largest viscosity μ(p) in the film (fluid.viscosity_law).", [](const S& s) { return s.loads.viscosity_max; }, kLoad},
  OutputQuantity{"viscosity_capped_area_fraction", "1", "Fraction of the gap where μ(p) is at its cap of 1e4 μ0 (fluid.viscosity_law): the film's reduced pressure exceeds the law's limit there, so its pressure is the cap's, not the oil's; expected with rigid bodies at edge contact (docs/theory.md, piezoviscous limit).", [](const S& s) { return s.loads.viscosity_capped_area_fraction; }, kLoad | kIndexMax},
  OutputQuantity{"coupled_iterations", "1", "Evaluations of the coupled film solve: Reynolds solves at an iterate and full-system residuals (elastic.model; 0 for rigid bodies).", [](const S& s) { return static_cast<double>(s.loads.coupled_iterations); }, kLoad},
  OutputQuantity{"swash_reaction", "N", "Normal force of the swash-plate constraint on the piston head, λ_1 (docs/model.md §8).", [](const S& s) { return s.swash_reaction_normal; }, kSeries},
  OutputQuantity{"constraint_residual", "m", "|Φ_1|, the swash-plate constraint residual (dynamic model; 0 for the quasistatic).", [](const S& s) { return s.constraint_residual; }, kSeries},
  OutputQuantity{"integrator_steps", "1", "BDF steps in the sample interval ending at this sample.", [](const S& s) { return static_cast<double>(s.integrator_steps); }, kSeries},
};
// clang-format on

std::string uses_text(unsigned uses) {
  std::string t;
  auto add = [&](unsigned flag, const char* what) {
    if (uses & flag) t += (t.empty() ? "" : ", ") + std::string(what);
  };
  add(kTimeSeries, "time series");
  add(kFilmResult, "film results");
  add(kFilmState, "film state");
  std::string index;
  if (uses & kIndexMin) index += "min";
  if (uses & kIndexMean) index += (index.empty() ? "" : "/") + std::string("mean");
  if (uses & kIndexMax) index += (index.empty() ? "" : "/") + std::string("max");
  if (!index.empty()) t += (t.empty() ? "" : ", ") + ("index " + index);
  return t;
}

struct ExitCodeInfo {
  const char* name;
  int code;
  const char* meaning;
};
constexpr std::array kExitCodes = {
    ExitCodeInfo{"ok", kExitOk, "success (run: the revolution converged)"},
    ExitCodeInfo{"failure", kExitFailure,
                 "a computation failed or did not converge; partial results are kept"},
    ExitCodeInfo{"usage", kExitUsage, "wrong command-line usage"},
    ExitCodeInfo{"invalid_input", kExitInvalidInput,
                 "an input file or override is invalid, or the result folder cannot be used "
                 "(exists, locked, read-only, too little space); nothing is written"},
    ExitCodeInfo{"interrupted", kExitInterrupted,
                 "stopped by SIGINT; the result folder says \"interrupted\""},
    ExitCodeInfo{"terminated", kExitTerminated,
                 "stopped by SIGTERM; the result folder says \"interrupted\""},
    ExitCodeInfo{"hangup", kExitHangup,
                 "stopped by SIGHUP (the terminal or ssh session closed); the result folder "
                 "says \"interrupted\""},
};

}  // namespace

std::span<const OutputQuantity> output_quantities() { return kQuantities; }

const OutputQuantity& output_quantity(std::string_view name) {
  for (const auto& q : kQuantities) {
    if (q.name == name) return q;
  }
  throw std::out_of_range(fmt::format("no output quantity named {}", name));
}

dynamics::PistonSnapshot film_snapshot(const film::FilmState& state, const film::FilmLoads& loads) {
  dynamics::PistonSnapshot s;
  s.shaft_angle = 0.0;
  s.film = state;
  s.loads = loads;
  return s;
}

std::string outputs_markdown() {
  std::string md =
      "# Output quantities\n\n"
      "Generated by `pistongap output-reference` from the output table (`src/sim/outputs.cpp`);\n"
      "the same table drives `timeseries.csv`, the statistics of `summary.json`, the `film`\n"
      "command's `results.json` and a sweep's `index.csv` / `index.json`, and is written as\n"
      "`python/pistongap/outputs.json` for the plotting package. Units are SI (the shaft\n"
      "angle in degrees). Every time-series quantity has `mean`, `min` and `max` in\n"
      "`summary.json` → `statistics`; \"index\" names the statistics a sweep's index lists as\n"
      "`<name>_<statistic>`.\n\n"
      "| name | unit | where | description |\n|---|---|---|---|\n";
  for (const auto& q : kQuantities) {
    md +=
        fmt::format("| `{}` | {} | {} | {} |\n", q.name, q.unit, uses_text(q.uses), q.description);
  }
  md += "\n## Run status (`summary.json` → `status`)\n\n";
  for (const RunStatus s : kAllRunStatuses) md += fmt::format("- `{}`\n", to_string(s));
  md += "\n## Exit codes\n\n| code | name | meaning |\n|---|---|---|\n";
  for (const auto& e : kExitCodes) {
    md += fmt::format("| {} | `{}` | {} |\n", e.code, e.name, e.meaning);
  }
  return md;
}

std::string outputs_json() {
  nlohmann::ordered_json j;
  j["generated_by"] = "pistongap output-reference --json";
  nlohmann::ordered_json quantities = nlohmann::ordered_json::array();
  for (const auto& q : kQuantities) {
    nlohmann::ordered_json uses = nlohmann::ordered_json::array();
    if (q.uses & kTimeSeries) uses.push_back("timeseries");
    if (q.uses & kFilmResult) uses.push_back("film_result");
    if (q.uses & kFilmState) uses.push_back("film_state");
    if (q.uses & kIndexMin) uses.push_back("index_min");
    if (q.uses & kIndexMean) uses.push_back("index_mean");
    if (q.uses & kIndexMax) uses.push_back("index_max");
    quantities.push_back(
        {{"name", q.name}, {"unit", q.unit}, {"description", q.description}, {"uses", uses}});
  }
  j["quantities"] = quantities;
  nlohmann::ordered_json statuses = nlohmann::ordered_json::array();
  for (const RunStatus s : kAllRunStatuses) statuses.push_back(to_string(s));
  j["run_statuses"] = statuses;
  nlohmann::ordered_json codes = nlohmann::ordered_json::object();
  for (const auto& e : kExitCodes) codes[e.name] = e.code;
  j["exit_codes"] = codes;
  return j.dump(2) + "\n";
}

}  // namespace pg::sim
