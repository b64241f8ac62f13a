#include <chrono>
#include <cmath>
#include <filesystem>
#include <numbers>
#include <optional>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "app/api.hpp"
#include "app/commands.hpp"
#include "app/console.hpp"
#include "core/error.hpp"
#include "film/film_output.hpp"
#include "film/film_solver.hpp"
#include "io/fields.hpp"
#include "io/pose.hpp"
#include "io/result_folder.hpp"
#include "io/schema.hpp"
#include "pistongap/version.hpp"
#include "sim/outputs.hpp"
#include "sim/recorder.hpp"

namespace pg::app {

namespace {

using nlohmann::ordered_json;

film::FilmState state_for(const film::FilmSolver& solver, const io::Pose& pose) {
  film::FilmState s = solver.nominal_state(pose.shaft_angle);
  s.ecc_x = pose.ecc_x;
  s.ecc_y = pose.ecc_y;
  s.tilt_x = pose.tilt_x;
  s.tilt_y = pose.tilt_y;
  s.ecc_x_rate = pose.ecc_x_rate;
  s.ecc_y_rate = pose.ecc_y_rate;
  s.tilt_x_rate = pose.tilt_x_rate;
  s.tilt_y_rate = pose.tilt_y_rate;
  if (pose.outer_edge) s.outer_edge = *pose.outer_edge;
  if (pose.inner_edge) s.inner_edge = *pose.inner_edge;
  if (pose.axial_velocity) s.axial_velocity = *pose.axial_velocity;
  if (pose.sliding_velocity) s.sliding_velocity = *pose.sliding_velocity;
  if (pose.chamber_pressure) s.chamber_pressure = *pose.chamber_pressure;
  return s;
}

// How far the rigid piston may sit into the bore in a pose: |e(ζ)| ≤ 2 c at both edges,
// i.e. a penetration of at most one clearance. The baseline's deepest contact penetrates
// 0.19 c; a pose beyond c is a slip of a unit (the film and contact loads there are
// meaningless, 1e40 N for 1 m in 15 µm).
constexpr double kMaxEccentricityOverClearance = 2.0;

// The pose against the case: both edges on the piston body and in the right order, and the
// piston axis within kMaxEccentricityOverClearance · c of the bore axis at both edges.
// Throws pg::InputError naming the pose file and the keys.
void check_pose_fits(const film::FilmModel& m, const film::FilmState& s, const std::string& file) {
  const io::Case& c = m.case_description();
  try {
    m.check_edges(s);
  } catch (const InputError& e) {
    throw InputError(fmt::format(
        "invalid pose {}: pose.outer_edge, pose.inner_edge: the edges do not fit: {} (without "
        "them they follow from pose.shaft_angle)",
        file, e.what()));
  }
  const double limit = kMaxEccentricityOverClearance * c.bore.clearance;
  for (const double zeta : {s.outer_edge, s.inner_edge}) {
    const double e = std::hypot(s.ecc_x_at(zeta), s.ecc_y_at(zeta));
    if (!(e <= limit)) {
      throw InputError(fmt::format(
          "invalid pose {}: pose.eccentricity_x, pose.eccentricity_y, pose.tilt_x, pose.tilt_y: "
          "the piston axis lies {:.4g} um from the bore axis at ζ = {:.3f} mm, more than {} × "
          "the clearance ({:.4g} um): the piston would be outside the bore",
          file, e * 1e6, zeta * 1e3, kMaxEccentricityOverClearance, limit * 1e6));
    }
  }
}

}  // namespace

film::FilmState film_state_for_pose(const film::FilmSolver& solver, const io::Pose& pose,
                                    const std::string& pose_name) {
  const film::FilmState state = state_for(solver, pose);
  check_pose_fits(solver.model(), state, pose_name);
  return state;
}

namespace {

// One solve of a `film --from` path: its fraction of the way and what it gave.
struct PathRow {
  int step = 0;
  double lambda = 0;
  film::FilmLoads loads;
};

constexpr const char* kPathCsvHeader =
    "step,lambda,solves,force_x [N],force_y [N],moment_x [N m],moment_y [N m],"
    "friction_moment_x [N m],friction_moment_y [N m],pressure_max [Pa],moft [m],"
    "piston_deformation_min [m],piston_deformation_max [m],bore_deformation_max [m]\n";

// The solves a row took: the coupled solve's evaluations, or a rigid one's factorisations.
long path_solves(const film::FilmSolver& solver, const film::FilmLoads& l) {
  return solver.model().coupled() ? l.coupled_iterations : l.factorizations;
}

std::string path_csv(const film::FilmSolver& solver, const std::vector<PathRow>& rows) {
  std::string out = kPathCsvHeader;
  for (const PathRow& r : rows) {
    const film::FilmLoads& l = r.loads;
    out += fmt::format(
        "{},{:.17g},{},{:.17g},{:.17g},{:.17g},{:.17g},{:.17g},{:.17g},{:.17g},"
        "{:.17g},{:.17g},{:.17g},{:.17g}\n",
        r.step, r.lambda, path_solves(solver, l), l.force_x, l.force_y, l.moment_x, l.moment_y,
        l.friction_moment_x, l.friction_moment_y, l.pressure_max, l.moft, l.piston_deformation_min,
        l.piston_deformation_max, l.bore_deformation_max);
  }
  return out;
}

void print_path_row(const film::FilmSolver& solver, const PathRow& r) {
  const film::FilmLoads& l = r.loads;
  oprint(
      "  {:5d} {:7.4f} {:6d} {:12.4f} {:12.4f} {:11.5f} {:11.5f} {:11.3f} {:10.4f} "
      "{:9.3f} {:9.3f}\n",
      r.step, r.lambda, path_solves(solver, l), l.force_x, l.force_y, l.moment_x, l.moment_y,
      l.pressure_max * 1e-6, l.moft * 1e6, l.piston_deformation_min * 1e6,
      l.piston_deformation_max * 1e6);
}

}  // namespace

ordered_json film_results_json(const film::FilmSolver& solver, const film::FilmState& state,
                               const film::FilmLoads& loads, double wall_time_s) {
  const io::Case& c = solver.model().case_description();
  ordered_json j;
  j["pistongap"] = {{"version", kVersion}, {"commit", kGitCommit}};
  // The state, results and their units from the output table (sim/outputs.hpp).
  const dynamics::PistonSnapshot snap = sim::film_snapshot(state, loads);
  ordered_json state_json;
  ordered_json state_units;
  ordered_json results;
  ordered_json units;
  for (const auto& q : sim::output_quantities()) {
    const std::string name(q.name);
    if (q.uses & sim::kFilmState) {
      state_json[name] = q.value(snap);
      state_units[name] = q.unit;
    }
    if (q.uses & sim::kFilmResult) {
      results[name] = q.value(snap);
      units[name] = q.unit;
    }
  }
  j["state"] = state_json;
  j["state_units"] = state_units;
  j["results"] = results;
  j["units"] = units;
  j["solver"] = {{"mesh", io::choice_name(c, "film.mesh")},
                 {"elements_circumferential", solver.fem().n_theta()},
                 {"mesh_rows", solver.mesh_rows()},
                 {"rows_in_gap", solver.fem().row_hi() - solver.fem().row_lo() + 1},
                 {"factorizations", loads.factorizations},
                 {"active_set_iterations", loads.active_set_iterations},
                 {"coupled_iterations", loads.coupled_iterations},
                 {"coupled_continuation_steps", loads.coupled_continuation_steps},
                 {"coupled_residual", loads.coupled_residual},
                 {"wall_time_s", wall_time_s}};
  // No result file holds NaN or inf: a non-finite load is a failed solve (exit 1).
  for (const auto& [name, value] : results.items()) {
    if (!std::isfinite(value.get<double>())) {
      throw SolverError(fmt::format("film solve gave a non-finite {} ({}); nothing is written",
                                    name, value.get<double>()));
    }
  }
  return j;
}

int run_film(const FilmOptions& options) {
  const io::LoadedCase loaded = load_checked_case(options.case_path, options.overrides);
  const io::Case& c = loaded.value;
  const io::Pose pose = io::read_pose(options.pose_path);

  film::FilmSolver solver(c);
  const film::FilmState state = film_state_for_pose(solver, pose, options.pose_path);
  // The result folder is checked and locked before the solve (docs/user-guide.md).
  std::optional<io::ResultFolder> folder;
  if (!options.out_dir.empty()) {
    folder.emplace(options.out_dir,
                   io::ResultFolderOptions{"--out", options.overwrite, "results.json",
                                           sim::estimated_field_bytes(c)});
  }
  const auto t0 = std::chrono::steady_clock::now();
  // A path (--from): the start pose, then --steps poses on the line to the pose (the last
  // one the pose itself), each solve warm-started from the one before; a failed step ends
  // the command (exit 1) with the rows it has, in path.csv of a result folder marked failed
  // when --out is given.
  std::vector<PathRow> path;
  const std::optional<io::Pose> from_pose =
      options.from_pose_path.empty() ? std::nullopt
                                     : std::optional(io::read_pose(options.from_pose_path));
  // The provenance files of a folder, and the path's when there is one.
  const auto write_inputs = [&](const std::filesystem::path& dir) {
    io::write_case_provenance(dir, c, options.command_line);
    io::write_text_atomically(dir / "pose.toml", io::pose_toml(pose));
    if (from_pose) {
      io::write_text_atomically(dir / "path.csv", path_csv(solver, path));
      io::write_text_atomically(dir / "from_pose.toml", io::pose_toml(*from_pose));
    }
  };
  if (from_pose) {
    const film::FilmState from = film_state_for_pose(solver, *from_pose, options.from_pose_path);
    const int n = options.path_steps;
    path.reserve(static_cast<std::size_t>(n) + 1);
    oprint("pistongap {}: film path from {} to {} in {} steps\n", kVersion, options.from_pose_path,
           options.pose_path, n);
    oprint("  {:>5} {:>7} {:>6} {:>12} {:>12} {:>11} {:>11} {:>11} {:>10} {:>9} {:>9}\n", "step",
           "lambda", "solves", "F_x [N]", "F_y [N]", "M_x [N m]", "M_y [N m]", "p_max [MPa]",
           "MOFT [um]", "dp_min", "dp_max");
    for (int k = 0; k <= n; ++k) {
      const double lambda = static_cast<double>(k) / n;
      try {
        path.push_back(
            {k, lambda, solver.solve(k == n ? state : film::states_between(from, state, lambda))});
      } catch (const SolverError& e) {
        const std::string why =
            fmt::format("film path from {} to {}: step {} of {} (lambda = {:.6g}) failed: {}",
                        options.from_pose_path, options.pose_path, k, n, lambda, e.what());
        if (folder) {
          ordered_json f;
          f["pistongap"] = {{"version", kVersion}, {"commit", kGitCommit}};
          f["case"] = options.case_path;
          f["pose_file"] = options.pose_path;
          f["status"] = "failed";
          f["error"] = why;
          f["path"] = {{"from", options.from_pose_path}, {"steps", n}, {"completed", k}};
          io::write_text_atomically(folder->staging() / "results.json", f.dump(2) + "\n");
          write_inputs(folder->staging());
          folder->commit();
          eprint("  wrote the {} completed step(s) to {} (status failed)\n", k,
                 folder->target().string());
        }
        throw SolverError(why);
      }
      print_path_row(solver, path.back());
    }
  }
  const film::FilmLoads loads = from_pose ? path.back().loads : solver.solve(state);
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();

  // The case and pose files after the version, then the shared part (update keeps the
  // version where it is).
  ordered_json j;
  j["pistongap"] = nullptr;
  j["case"] = options.case_path;
  j["pose_file"] = options.pose_path;
  j.update(film_results_json(solver, state, loads, wall));
  if (from_pose) {
    j["path"] = {{"from", options.from_pose_path},
                 {"steps", options.path_steps},
                 {"completed", options.path_steps}};
  }
  const std::string json_text = j.dump(2) + "\n";

  oprint("pistongap {}: film at shaft angle {:.2f} deg ({} mesh, {} × {} rows in the gap)\n",
         kVersion, pose.shaft_angle * 180.0 / std::numbers::pi, io::choice_name(c, "film.mesh"),
         solver.fem().n_theta(), solver.fem().row_hi() - solver.fem().row_lo() + 1);
  oprint("  gap {:.3f} mm (ζ {:.3f} … {:.3f} mm), v_p {:.4f} m/s, u {:.4f} m/s, p_DC {:.3f} MPa\n",
         loads.gap_length * 1e3, state.outer_edge * 1e3, state.inner_edge * 1e3,
         state.axial_velocity, state.sliding_velocity, state.chamber_pressure * 1e-6);
  oprint("  force x/y        {:12.4f} {:12.4f} N      moment x/y {:12.5f} {:12.5f} N m\n",
         loads.force_x, loads.force_y, loads.moment_x, loads.moment_y);
  oprint("  friction axial   {:12.4f} N (viscous {:.4f}, contact {:.4f})\n",
         loads.friction_force_axial, loads.friction_axial_viscous, loads.friction_axial_contact);
  oprint("  leakage outer    {:12.4e} m^3/s (Poiseuille {:.4e}, Couette {:.4e})\n",
         loads.leakage_outer_poiseuille + loads.leakage_outer_couette,
         loads.leakage_outer_poiseuille, loads.leakage_outer_couette);
  oprint("  power loss       {:12.4f} W (viscous {:.4f}, contact {:.4f})\n",
         loads.power_loss_viscous + loads.power_loss_contact, loads.power_loss_viscous,
         loads.power_loss_contact);
  oprint("  MOFT             {:12.4f} um at θ {:.1f} deg, ζ {:.3f} mm; contact force {:.3f} N\n",
         loads.moft * 1e6, loads.moft_theta * 180 / std::numbers::pi, loads.moft_zeta * 1e3,
         loads.contact_force);
  oprint(
      "  cavitated        {:12.4f} of the area; p_max {:.3f} MPa; {} factorisation(s), {:.2f} ms\n",
      loads.cavitated_area_fraction, loads.pressure_max * 1e-6, loads.factorizations, wall * 1e3);
  if (solver.model().coupled()) {
    oprint(
        "  coupled          {} evaluation(s){}, residual {:.2e} (elastic.tolerance); δ_bore "
        "{:.3f} … {:.3f} um, δ_piston {:.3f} … {:.3f} um\n",
        loads.coupled_iterations,
        loads.coupled_continuation_steps > 0
            ? fmt::format(" over {} continuation states", loads.coupled_continuation_steps)
            : std::string(),
        loads.coupled_residual, loads.bore_deformation_min * 1e6, loads.bore_deformation_max * 1e6,
        loads.piston_deformation_min * 1e6, loads.piston_deformation_max * 1e6);
    oprint("  full system      {} Schur factorisation(s), {} GMRES iteration(s) in all solves\n",
           solver.workspace().schur_factorizations(), solver.workspace().schur_gmres_iterations());
  }
  if (solver.model().variable_viscosity()) {
    oprint("  viscosity        μ_max {:.4g} Pa s (fluid.viscosity_law)\n", loads.viscosity_max);
    if (loads.viscosity_capped_area_fraction > 0) {
      eprint(
          "warning: μ(p) is at its cap ({:g} μ0, above {:.0f} MPa) on {:.3g} % of the gap: "
          "the film's reduced pressure there exceeds {:.2f} MPa, about the viscosity law's "
          "limit q(∞), beyond which the oil's pressure has no finite value; the pressures "
          "and loads there are the cap's (docs/theory.md, piezoviscous limit)\n",
          film::FilmModel::kMaxViscosityRatio,
          solver.model().reduced_pressure().cap_pressure() * 1e-6,
          100 * loads.viscosity_capped_area_fraction,
          solver.model().reduced_pressure().cap_reduced() * 1e-6);
    }
  }

  if (!options.json_path.empty()) io::write_text_atomically(options.json_path, json_text);
  if (folder) {
    const std::filesystem::path dir = folder->staging();
    const film::FilmFields fields = solver.fields();
    io::write_text_atomically(dir / "results.json", json_text);
    io::write_text_atomically(dir / "fields.csv", film::fields_csv(fields));
    film::write_field_vtu(dir / "film_unwrapped.vtu", fields, c.piston.radius, false);
    if (options.wrapped_vtu) {
      film::write_field_vtu(dir / "film_wrapped.vtu", fields, c.piston.radius, true);
    }
    write_inputs(dir);
    folder->commit();
    oprint("  wrote {}\n", folder->target().string());
  }
  return kExitOk;
}

}  // namespace pg::app
