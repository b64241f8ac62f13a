#include "sim/recorder.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include <fmt/format.h>

#include "core/error.hpp"
#include "film/film_output.hpp"
#include "io/fields.hpp"
#include "io/loader.hpp"
#include "io/schema.hpp"
#include "pistongap/version.hpp"
#include "sim/outputs.hpp"

namespace pg::sim {

namespace {
constexpr double kRadToDeg = 180.0 / std::numbers::pi;
}  // namespace

using nlohmann::ordered_json;

std::string timeseries_csv(const std::vector<dynamics::PistonSnapshot>& samples) {
  fmt::memory_buffer b;
  auto out = std::back_inserter(b);
  bool first = true;
  for (const auto& q : output_quantities()) {
    if (!(q.uses & kTimeSeries)) continue;
    fmt::format_to(out, "{}{} [{}]", first ? "" : ",", q.name, q.unit);
    first = false;
  }
  fmt::format_to(out, "\n");
  for (const auto& s : samples) {
    first = true;
    for (const auto& q : output_quantities()) {
      if (!(q.uses & kTimeSeries)) continue;
      fmt::format_to(out, "{}{:.10g}", first ? "" : ",", q.value(s));
      first = false;
    }
    fmt::format_to(out, "\n");
  }
  return fmt::to_string(b);
}

ordered_json statistics(const std::vector<dynamics::PistonSnapshot>& samples) {
  ordered_json stats = ordered_json::object();
  if (samples.empty()) return stats;
  for (const auto& q : output_quantities()) {
    if (!(q.uses & kTimeSeries)) continue;
    double sum = 0, lo = 1e300, hi = -1e300;
    for (const auto& s : samples) {
      const double v = q.value(s);
      sum += v;
      lo = std::min(lo, v);
      hi = std::max(hi, v);
    }
    stats[std::string(q.name)] = {{"mean", sum / static_cast<double>(samples.size())},
                                  {"min", lo},
                                  {"max", hi},
                                  {"unit", q.unit}};
  }
  return stats;
}

std::vector<std::pair<double, double>> mixed_intervals(
    const std::vector<dynamics::PistonSnapshot>& samples, double step_deg) {
  std::vector<std::pair<double, double>> runs;
  const std::size_t n = samples.size();
  std::size_t k = 0;
  while (k < n) {
    if (samples[k].loads.contact_force <= 0) {
      ++k;
      continue;
    }
    const std::size_t start = k;
    while (k < n && samples[k].loads.contact_force > 0) ++k;
    runs.emplace_back(samples[start].shaft_angle * kRadToDeg,
                      samples[k - 1].shaft_angle * kRadToDeg);
  }
  if (runs.size() > 1 && n > 0 && samples.front().loads.contact_force > 0 &&
      samples.back().loads.contact_force > 0 &&
      std::abs(samples.back().shaft_angle * kRadToDeg + step_deg - 360.0) < 1e-6) {
    // One run through 0°: it starts in [0°, 360°) and ends past 360°.
    runs.back().second = runs.front().second + 360.0;
    runs.erase(runs.begin());
  }
  return runs;
}

namespace {
ordered_json multipliers_json(const std::vector<dynamics::FloquetMultiplier>& ms) {
  ordered_json out = ordered_json::array();
  for (const auto& m : ms) {
    out.push_back({{"re", m.value.real()},
                   {"im", m.value.imag()},
                   {"modulus", m.modulus},
                   {"frequency_ratio", m.frequency_ratio}});
  }
  return out;
}
}  // namespace

ordered_json periodic_json(const io::Case& c, const PeriodicOutcome& p, int revolutions) {
  ordered_json j;
  j["method"] = io::choice_name(c, "periodic.method");
  j["revolutions"] = revolutions;
  j["sensitivity_revolutions"] = p.sensitivity_revolutions;
  j["newton_iterations"] = p.newton_iterations;
  j["notes"] = p.notes;
  if (p.stability) {
    const Stability& s = *p.stability;
    j["stability"] = {
        {"source", s.source},
        {"verdict", dynamics::to_string(s.verdict)},
        {"largest_modulus", s.multipliers.empty() ? 0.0 : s.multipliers.front().modulus},
        {"largest_frequency_ratio",
         s.multipliers.empty() ? 0.0 : s.multipliers.front().frequency_ratio},
        {"marginal_band", dynamics::kMarginalBand},
        {"multipliers", multipliers_json(s.multipliers)},
        {"mode",
         {{"eccentricity_x", s.mode[0]},
          {"eccentricity_y", s.mode[1]},
          {"tilt_x", s.mode[2]},
          {"tilt_y", s.mode[3]},
          {"outer_edge", s.mode_edges[0]},
          {"inner_edge", s.mode_edges[1]}}},
        {"description", s.description}};
  }
  if (p.diagnosis) {
    const Diagnosis& d = *p.diagnosis;
    j["diagnosis"] = {
        {"kind", d.kind},
        {"contraction", d.contraction},
        {"revolutions_needed", d.revolutions_needed},
        {"frequency_ratio", d.frequency_ratio},
        {"amplitude_m", d.amplitude},
        {"end", d.end},
        {"growth_per_revolution", d.growth},
        {"estimated_largest_modulus", d.estimated.empty() ? 0.0 : d.estimated.front().modulus},
        {"estimated_multipliers", multipliers_json(d.estimated)},
        {"text", d.text}};
  }
  j["estimated_multipliers"] = multipliers_json(p.estimated);
  j["last_revolutions_file"] = p.tail.empty() ? "" : "last_revolutions.csv";
  return j;
}

ordered_json run_summary(const io::Case& c, const RunResult& r, const RunInfo& info) {
  ordered_json summary;
  summary["pistongap"] = {{"version", kVersion}, {"commit", kGitCommit}};
  summary["command"] = info.command_line;
  summary["case"] = info.case_path;
  summary["case_name"] = c.name;
  summary["case_hash"] = io::case_hash(c);
  summary["case_description"] = c.description;
  // The few case values the plots and reports need, in SI (the full case is in
  // case.resolved.toml).
  summary["case_si"] = {{"clearance_m", c.bore.clearance},
                        {"piston_radius_m", c.piston.radius},
                        {"piston_length_m", c.piston.length},
                        {"cylinder_length_m", c.bore.cylinder_length},
                        {"tilt_rad", c.pump.tilt},
                        {"shaft_speed_rad_s", c.pump.shaft_speed},
                        {"high_pressure_pa", c.chamber.high_pressure},
                        {"model", io::choice_name(c, "dynamics.model")},
                        {"elements_circumferential", c.film.elements_circumferential},
                        {"elements_axial", c.film.elements_axial}};
  summary["status"] = to_string(r.status);
  summary["failure"] = r.failure;
  summary["revolutions"] = r.revolutions;
  summary["samples"] = r.samples.size();
  ordered_json history = ordered_json::array();
  for (const auto& h : r.history) {
    history.push_back({{"revolution", h.revolution},
                       {"change", h.change},
                       {"step", h.step},
                       {"sensitivities", h.sensitivities},
                       {"accepted", h.accepted},
                       {"wall_time_s", h.wall_time_s}});
  }
  const sim::CoarseStart& cs = r.coarse_start;
  ordered_json start = {{"kind", c.periodic.start == io::PeriodicStart::kCoarse && cs.used
                                     ? "coarse"
                                     : "concentric"}};
  if (c.periodic.start == io::PeriodicStart::kCoarse) {
    start["coarse_run"] = {
        {"used", cs.used},
        {"note", cs.note},
        {"elements_circumferential", cs.elements_circumferential},
        {"elements_axial", cs.elements_axial},
        {"status", cs.status ? std::string(to_string(*cs.status)) : std::string()},
        {"revolutions", cs.revolutions},
        {"film_solves", cs.film_solves},
        {"wall_time_s", cs.wall_time_s}};
  }
  summary["periodic_convergence"] = {
      {"tolerance", c.periodic.tolerance}, {"start", start}, {"history", history}};
  summary["periodic"] = periodic_json(c, r.periodic, r.revolutions);
  const ordered_json stats = statistics(r.samples);
  summary["statistics"] = stats;
  if (!r.samples.empty()) {
    summary["mean_leakage"] = {{"value", stats["leakage_total"]["mean"]}, {"unit", "m^3/s"}};
    summary["mean_friction_power"] = {
        {"value", stats["power_loss_viscous"]["mean"].get<double>() +
                      stats["power_loss_contact"]["mean"].get<double>()},
        {"unit", "W"}};
  }
  ordered_json mixed = ordered_json::array();
  for (const auto& [a, b] : mixed_intervals(r.samples, c.output.sample_interval * kRadToDeg)) {
    mixed.push_back({a, b});
  }
  summary["mixed_lubrication_intervals_deg"] = mixed;
  const double revs = std::max(r.revolutions, 1);
  summary["solver"] = {{"integrator", "SUNDIALS CVODES BDF, dense Newton"},
                       {"steps", r.integrator.steps},
                       {"rhs_evaluations", r.integrator.rhs_evaluations},
                       {"jacobian_evaluations", r.integrator.jacobian_evaluations},
                       {"rhs_for_jacobian", r.integrator.rhs_for_jacobian},
                       {"linear_setups", r.integrator.linear_setups},
                       {"error_test_failures", r.integrator.error_test_failures},
                       {"nonlinear_iterations", r.integrator.nonlinear_iterations},
                       {"nonlinear_failures", r.integrator.nonlinear_failures},
                       {"film_solves", r.film_solves},
                       {"steps_per_revolution", static_cast<double>(r.integrator.steps) / revs},
                       {"film_solves_per_revolution", static_cast<double>(r.film_solves) / revs},
                       {"film_factorizations", r.film_factorizations},
                       {"sensitivity_jacobians", r.integrator.sensitivity_jacobians}};
  ordered_json restarts = ordered_json::array();
  for (const auto& restart : r.integrator.restarts) {
    const double t = restart.time;
    const double turns = t * c.pump.shaft_speed / (2.0 * std::numbers::pi);
    restarts.push_back({{"time_s", t},
                        {"revolution", static_cast<int>(turns) + 1},
                        {"shaft_angle_deg", (turns - std::floor(turns)) * 360.0},
                        {"reason", restart.reason}});
  }
  summary["solver"]["restarts"] = restarts;
  if (r.coupled.solves > 0) {
    const auto per_solve = [&](long v) {
      return static_cast<double>(v) / static_cast<double>(r.coupled.solves);
    };
    summary["solver"]["coupled"] = {{"solves", r.coupled.solves},
                                    {"evaluations", r.coupled.evaluations},
                                    {"evaluations_per_solve", per_solve(r.coupled.evaluations)},
                                    {"predicted", r.coupled.predicted},
                                    {"predictions_failed", r.coupled.predictions_failed}};
  }
  summary["wall_time_s"] = r.wall_time_s;

  return summary;
}

std::uintmax_t estimated_field_bytes(const io::Case& c) {
  const double nodes = (c.film.elements_circumferential + 1.0) * (c.film.elements_axial + 1.0);
  return static_cast<std::uintmax_t>(1.25 * 280.0 * nodes);
}

std::uintmax_t estimated_run_folder_bytes(const io::Case& c) {
  const double rows = std::ceil(2.0 * std::numbers::pi / c.output.sample_interval) + 1.0;
  const double snapshots = static_cast<double>(c.output.snapshot_angles.size()) + 1.0;
  const double bytes =
      1.25 * 620.0 * rows + static_cast<double>(estimated_field_bytes(c)) * snapshots + 65536.0;
  return static_cast<std::uintmax_t>(bytes);
}

ordered_json write_run_folder(const std::filesystem::path& dir, const io::Case& c,
                              const RunResult& r,
                              const std::shared_ptr<const film::FilmModel>& film_model,
                              const RunInfo& info) {
  std::filesystem::create_directories(dir);
  io::write_text_atomically(dir / "timeseries.csv", timeseries_csv(r.samples));
  if (!r.periodic.tail.empty()) {
    io::write_text_atomically(dir / "last_revolutions.csv", tail_csv(r.periodic.tail));
  }
  ordered_json summary = run_summary(c, r, info);
  // Field snapshots at the requested angles and at the minimum MOFT (paper Fig. 10, 12).
  // Each is a film solve from cold; with a coupled film at 80 × 80 one takes minutes (dense
  // factorisations of the full system, docs/performance.md), so an interrupted run, whose
  // user asked it to stop, writes none (nor does a failed one).
  ordered_json snaps = ordered_json::array();
  const bool stopped = r.status == RunStatus::kInterrupted || r.status == RunStatus::kFailed;
  if (stopped) {
    summary["snapshots_note"] = fmt::format(
        "no field snapshots: the run {} (they are film solves at the sample poses, from cold)",
        r.status == RunStatus::kInterrupted ? "was interrupted" : "failed");
  } else if (!r.samples.empty()) {  // snapshots
    std::filesystem::create_directories(dir / "snapshots");
    std::vector<std::pair<std::string, std::size_t>> wanted;
    for (double a : c.output.snapshot_angles) {
      const auto k =
          static_cast<std::size_t>(std::lround(a / c.output.sample_interval)) % r.samples.size();
      wanted.emplace_back(fmt::format("{:g}deg", r.samples[k].shaft_angle * kRadToDeg), k);
    }
    std::size_t kmin = 0;
    for (std::size_t k = 0; k < r.samples.size(); ++k) {
      if (r.samples[k].loads.moft < r.samples[kmin].loads.moft) kmin = k;
    }
    wanted.emplace_back("min_moft", kmin);
    const std::string pvd_head =
        "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"0.1\">\n<Collection>\n";
    std::string pvd = pvd_head;
    std::string pvd_wrapped = pvd_head;
    film::FilmSolver snapshot_film(film_model);
    int failed_snapshots = 0;
    for (const auto& [label, k] : wanted) {
      // A transient deformation: from the reference the run's film stepped from there.
      if (k < r.sample_references.size()) {
        snapshot_film.workspace().pin_deformation_reference(r.sample_references[k]);
      }
      // A snapshot whose solve fails (a cold coupled solve can, where the run's warm one
      // converged: the 80 × 80 EHD baseline's minimum-MOFT pose, 2026-12-24) is recorded as
      // such; the run's own results stay (until then the whole folder was lost).
      ordered_json entry = {{"label", label},
                            {"shaft_angle_deg", r.samples[k].shaft_angle * kRadToDeg}};
      try {
        snapshot_film.solve(r.samples[k].film);
      } catch (const SolverError& e) {
        entry["error"] = e.what();
        snaps.push_back(entry);
        ++failed_snapshots;
        continue;
      }
      const film::FilmFields fields = snapshot_film.fields();
      const std::string stem = "film_" + label;
      io::write_text_atomically(dir / "snapshots" / (stem + ".csv"), fields_csv(fields));
      write_field_vtu(dir / "snapshots" / (stem + "_unwrapped.vtu"), fields, c.piston.radius,
                      false);
      write_field_vtu(dir / "snapshots" / (stem + "_wrapped.vtu"), fields, c.piston.radius, true);
      if (label != "min_moft") {
        pvd += fmt::format("<DataSet timestep=\"{:g}\" file=\"{}_unwrapped.vtu\"/>\n",
                           r.samples[k].shaft_angle * kRadToDeg, stem);
        pvd_wrapped += fmt::format("<DataSet timestep=\"{:g}\" file=\"{}_wrapped.vtu\"/>\n",
                                   r.samples[k].shaft_angle * kRadToDeg, stem);
      }
      entry["files"] = stem + "*";
      snaps.push_back(entry);
    }
    if (failed_snapshots > 0) {
      summary["snapshots_note"] = fmt::format(
          "{} of {} field snapshots not written: their film solve (from cold) failed; the "
          "time series is the run's own (snapshots[].error)",
          failed_snapshots, wanted.size());
    }
    pvd += "</Collection>\n</VTKFile>\n";
    pvd_wrapped += "</Collection>\n</VTKFile>\n";
    io::write_text_atomically(dir / "snapshots" / "film_unwrapped.pvd", pvd);
    io::write_text_atomically(dir / "snapshots" / "film_wrapped.pvd", pvd_wrapped);
  }
  summary["snapshots"] = snaps;
  io::write_text_atomically(dir / "summary.json", summary.dump(2) + "\n");
  io::write_case_provenance(dir, c, info.command_line);

  return summary;
}

}  // namespace pg::sim
