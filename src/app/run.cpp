#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <numbers>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "app/commands.hpp"
#include "app/field_output.hpp"
#include "core/error.hpp"
#include "io/fields.hpp"
#include "pistongap/version.hpp"
#include "sim/simulation.hpp"

namespace pg::app {

namespace {

constexpr double kRadToDeg = 180.0 / std::numbers::pi;
using Snapshot = dynamics::PistonSnapshot;
using nlohmann::ordered_json;

struct Column {
  const char* name;
  const char* unit;
  std::function<double(const Snapshot&)> value;
};

// Eccentricity of the piston axis relative to the bore axis at ζ.
double ecc_x_at(const Snapshot& s, double zeta) { return s.film.ecc_x + zeta * s.film.tilt_y; }
double ecc_y_at(const Snapshot& s, double zeta) { return s.film.ecc_y - zeta * s.film.tilt_x; }

// The time-series columns (issue 4), each with its SI unit.
const std::vector<Column>& columns() {
  static const std::vector<Column> cols = {
      {"shaft_angle", "deg", [](const Snapshot& s) { return s.shaft_angle * kRadToDeg; }},
      {"time", "s", [](const Snapshot& s) { return s.time; }},
      {"gap_length", "m", [](const Snapshot& s) { return s.loads.gap_length; }},
      {"outer_edge", "m", [](const Snapshot& s) { return s.film.outer_edge; }},
      {"inner_edge", "m", [](const Snapshot& s) { return s.film.inner_edge; }},
      {"axial_velocity", "m/s", [](const Snapshot& s) { return s.film.axial_velocity; }},
      {"chamber_pressure", "Pa", [](const Snapshot& s) { return s.film.chamber_pressure; }},
      {"ecc_x_com", "m", [](const Snapshot& s) { return s.film.ecc_x; }},
      {"ecc_y_com", "m", [](const Snapshot& s) { return s.film.ecc_y; }},
      {"ecc_x_outer", "m", [](const Snapshot& s) { return ecc_x_at(s, s.film.outer_edge); }},
      {"ecc_y_outer", "m", [](const Snapshot& s) { return ecc_y_at(s, s.film.outer_edge); }},
      {"ecc_x_inner", "m", [](const Snapshot& s) { return ecc_x_at(s, s.film.inner_edge); }},
      {"ecc_y_inner", "m", [](const Snapshot& s) { return ecc_y_at(s, s.film.inner_edge); }},
      {"tilt_x", "rad", [](const Snapshot& s) { return s.film.tilt_x; }},
      {"tilt_y", "rad", [](const Snapshot& s) { return s.film.tilt_y; }},
      {"moft", "m", [](const Snapshot& s) { return s.loads.moft; }},
      {"moft_theta", "rad", [](const Snapshot& s) { return s.loads.moft_theta; }},
      {"moft_zeta", "m", [](const Snapshot& s) { return s.loads.moft_zeta; }},
      {"force_x", "N", [](const Snapshot& s) { return s.loads.force_x; }},
      {"force_y", "N", [](const Snapshot& s) { return s.loads.force_y; }},
      {"moment_x", "N m", [](const Snapshot& s) { return s.loads.moment_x; }},
      {"moment_y", "N m", [](const Snapshot& s) { return s.loads.moment_y; }},
      {"friction_axial_viscous", "N",
       [](const Snapshot& s) { return s.loads.friction_axial_viscous; }},
      {"friction_axial_contact", "N",
       [](const Snapshot& s) { return s.loads.friction_axial_contact; }},
      {"power_loss_viscous", "W", [](const Snapshot& s) { return s.loads.power_loss_viscous; }},
      {"power_loss_contact", "W", [](const Snapshot& s) { return s.loads.power_loss_contact; }},
      {"leakage_couette", "m^3/s", [](const Snapshot& s) { return s.loads.leakage_outer_couette; }},
      {"leakage_poiseuille", "m^3/s",
       [](const Snapshot& s) { return s.loads.leakage_outer_poiseuille; }},
      {"leakage_total", "m^3/s",
       [](const Snapshot& s) {
         return s.loads.leakage_outer_couette + s.loads.leakage_outer_poiseuille;
       }},
      {"contact_force", "N", [](const Snapshot& s) { return s.loads.contact_force; }},
      {"cavitated_fraction", "1",
       [](const Snapshot& s) { return s.loads.cavitated_area_fraction; }},
      {"swash_reaction", "N", [](const Snapshot& s) { return s.swash_reaction_normal; }},
      {"constraint_residual", "m", [](const Snapshot& s) { return s.constraint_residual; }},
      {"integrator_steps", "1",
       [](const Snapshot& s) { return static_cast<double>(s.integrator_steps); }},
  };
  return cols;
}

std::string timeseries_csv(const std::vector<Snapshot>& samples) {
  fmt::memory_buffer b;
  auto out = std::back_inserter(b);
  const auto& cols = columns();
  for (std::size_t i = 0; i < cols.size(); ++i) {
    fmt::format_to(out, "{}{} [{}]", i ? "," : "", cols[i].name, cols[i].unit);
  }
  fmt::format_to(out, "\n");
  for (const auto& s : samples) {
    for (std::size_t i = 0; i < cols.size(); ++i) {
      fmt::format_to(out, "{}{:.10g}", i ? "," : "", cols[i].value(s));
    }
    fmt::format_to(out, "\n");
  }
  return fmt::to_string(b);
}

// Contiguous shaft-angle intervals with asperity contact, merged across 360° → 0°.
std::vector<std::pair<double, double>> mixed_intervals(const std::vector<Snapshot>& samples,
                                                       double step_deg) {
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

// Progress: a bar on a terminal, plain lines otherwise.
class ProgressPrinter {
 public:
  ProgressPrinter(bool quiet, double tolerance)
      : quiet_(quiet), tty_(isatty(fileno(stderr)) != 0), tol_(tolerance) {}
  void update(const sim::Progress& p) {
    if (quiet_) return;
    if (!p.message.empty()) {
      fmt::print(stderr, "{}{}\n", tty_ ? "\r\033[K" : "", p.message);
      return;
    }
    if (p.coarse_start != coarse_) {
      // A new phase (the coarse-mesh start, then the case's own run) counts from 1 again.
      coarse_ = p.coarse_start;
      revolution_ = 0;
      history_.clear();
      rev_times_.clear();
      phase_start_ = p.elapsed_s;
    }
    if (p.revolution != revolution_) {
      if (revolution_ > 0) {
        history_.push_back(p.last_change);
        rev_times_.push_back(p.elapsed_s - phase_start_);
        if (!tty_) {
          fmt::print(stderr, "{}revolution {}: change {:.3g} (ε = {}), {:.1f} s\n", prefix(),
                     revolution_, p.last_change, tol_, p.elapsed_s);
        }
      }
      revolution_ = p.revolution;
    }
    if (!tty_) return;
    const double frac = p.shaft_angle_deg / 360.0;
    const int width = 30;
    const int filled = static_cast<int>(frac * width);
    std::string bar(static_cast<std::size_t>(filled), '#');
    bar.resize(static_cast<std::size_t>(width), '.');
    fmt::print(stderr, "\r  {}revolution {:>3}/{} [{}] {:6.1f} deg  {:7.1f} s  {}   ", prefix(),
               p.revolution, p.max_revolutions, bar, p.shaft_angle_deg, p.elapsed_s, eta(p));
    std::fflush(stderr);
  }
  void finish() {
    if (!quiet_ && tty_) fmt::print(stderr, "\n");
  }

 private:
  // Remaining time from the geometric decay of the revolution-to-revolution change.
  std::string eta(const sim::Progress& p) const {
    if (history_.size() < 2 || rev_times_.empty()) return "ETA: estimating";
    const double per_rev = rev_times_.back() / static_cast<double>(rev_times_.size());
    const double last = history_.back();
    const double ratio = last / history_[history_.size() - 2];
    double remaining = 1.0;
    if (last > tol_ && ratio > 0 && ratio < 1) {
      remaining = std::ceil(std::log(tol_ / last) / std::log(ratio));
    }
    const double left = (remaining - p.shaft_angle_deg / 360.0) * per_rev;
    return fmt::format("change {:.2g}, ETA ~{:.0f} s", last, std::max(left, 0.0));
  }
  std::string prefix() const {
    return coarse_ ? fmt::format("coarse start ({} × {}): ", sim::kCoarseElementsCircumferential,
                                 sim::kCoarseElementsAxial)
                   : std::string();
  }
  bool quiet_;
  bool tty_;
  double tol_;
  bool coarse_ = false;
  double phase_start_ = 0.0;
  int revolution_ = 0;
  std::vector<double> history_;
  std::vector<double> rev_times_;
};

}  // namespace

int run_simulation(const RunOptions& options) {
  const io::LoadedCase loaded = load_checked_case(options.case_path, options.overrides);
  const io::Case& c = loaded.value;
  std::filesystem::path dir = options.out_dir;
  if (dir.empty()) {
    dir = std::filesystem::path("results") /
          (c.name.empty() ? std::filesystem::path(options.case_path).stem().string() : c.name);
  }
  if (!options.quiet) {
    fmt::print(
        stderr, "pistongap {}: {} model, {} × {} elements, ε = {}, up to {} revolutions → {}\n",
        kVersion, c.dynamics.model == io::DynamicsModel::kDynamic ? "dynamic" : "quasistatic",
        c.film.elements_circumferential, c.film.elements_axial, c.periodic.tolerance,
        c.periodic.max_revolutions, dir.string());
  }
  sim::Simulation simulation(c);
  ProgressPrinter printer(options.quiet, c.periodic.tolerance);
  const sim::RunResult r = simulation.run([&](const sim::Progress& p) { printer.update(p); });
  printer.finish();

  std::filesystem::create_directories(dir);
  io::write_text_atomically(dir / "timeseries.csv", timeseries_csv(r.samples));

  ordered_json summary;
  summary["pistongap"] = {{"version", kVersion}, {"commit", kGitCommit}};
  summary["command"] = options.command_line;
  summary["case"] = options.case_path;
  summary["case_name"] = c.name;
  summary["case_description"] = c.description;
  // The few case values the plots and reports need, in SI (the full case is in
  // case.resolved.toml).
  summary["case_si"] = {
      {"clearance_m", c.bore.clearance},
      {"piston_radius_m", c.piston.radius},
      {"piston_length_m", c.piston.length},
      {"cylinder_length_m", c.bore.cylinder_length},
      {"tilt_rad", c.pump.tilt},
      {"shaft_speed_rad_s", c.pump.shaft_speed},
      {"high_pressure_pa", c.chamber.high_pressure},
      {"model", c.dynamics.model == io::DynamicsModel::kDynamic ? "dynamic" : "quasistatic"},
      {"elements_circumferential", c.film.elements_circumferential},
      {"elements_axial", c.film.elements_axial}};
  summary["status"] = to_string(r.status);
  summary["failure"] = r.failure;
  summary["revolutions"] = r.revolutions;
  summary["samples"] = r.samples.size();
  ordered_json history = ordered_json::array();
  for (const auto& h : r.history) {
    history.push_back(
        {{"revolution", h.revolution}, {"change", h.change}, {"wall_time_s", h.wall_time_s}});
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
  ordered_json stats;
  for (const auto& col : columns()) {
    if (r.samples.empty()) break;
    double sum = 0, lo = 1e300, hi = -1e300;
    for (const auto& s : r.samples) {
      const double v = col.value(s);
      sum += v;
      lo = std::min(lo, v);
      hi = std::max(hi, v);
    }
    stats[col.name] = {{"mean", sum / static_cast<double>(r.samples.size())},
                       {"min", lo},
                       {"max", hi},
                       {"unit", col.unit}};
  }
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
  summary["solver"] = {{"integrator", "SUNDIALS CVODE BDF, dense Newton"},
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
                       {"film_factorizations", r.film_factorizations}};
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
  summary["wall_time_s"] = r.wall_time_s;

  // Field snapshots at the requested angles and at the minimum MOFT (paper Fig. 10, 12).
  ordered_json snaps = ordered_json::array();
  if (!r.samples.empty() && r.status != RunStatus::kFailed) {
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
    film::FilmSolver snapshot_film(simulation.film_model());
    for (const auto& [label, k] : wanted) {
      snapshot_film.solve(r.samples[k].film);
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
      snaps.push_back({{"label", label},
                       {"shaft_angle_deg", r.samples[k].shaft_angle * kRadToDeg},
                       {"files", stem + "*"}});
    }
    pvd += "</Collection>\n</VTKFile>\n";
    pvd_wrapped += "</Collection>\n</VTKFile>\n";
    io::write_text_atomically(dir / "snapshots" / "film_unwrapped.pvd", pvd);
    io::write_text_atomically(dir / "snapshots" / "film_wrapped.pvd", pvd_wrapped);
  }
  summary["snapshots"] = snaps;
  io::write_text_atomically(dir / "summary.json", summary.dump(2) + "\n");
  io::write_text_atomically(
      dir / "case.resolved.toml",
      io::resolved_case_toml(c, {fmt::format("pistongap {} ({})", kVersion, kGitCommit),
                                 "command: " + options.command_line}));
  io::write_text_atomically(dir / "command.txt", options.command_line + "\n");

  if (r.status == RunStatus::kConverged) {
    if (!options.quiet) {
      fmt::print(
          "converged after {} revolutions (change {:.3g} < ε = {}) in {:.1f} s; {} steps, {} film "
          "solves{}\n",
          r.revolutions, r.history.back().change, c.periodic.tolerance, r.wall_time_s,
          r.integrator.steps, r.film_solves,
          r.integrator.restarts.empty()
              ? std::string()
              : fmt::format(", {} integrator restart(s) (summary.json: solver.restarts)",
                            r.integrator.restarts.size()));
      if (!r.samples.empty()) {
        fmt::print(
            "  MOFT min {:.3f} um, mean leakage {:.4g} m^3/s, mean friction power {:.4g} W\n",
            stats["moft"]["min"].get<double>() * 1e6,
            summary["mean_leakage"]["value"].get<double>(),
            summary["mean_friction_power"]["value"].get<double>());
      }
      fmt::print("  results in {}\n", dir.string());
    }
    return kExitOk;
  }
  fmt::print(stderr, "error: run {} after {} revolution(s): {}\n  partial results in {}\n",
             to_string(r.status), r.revolutions, r.failure, dir.string());
  return kExitFailure;
}

int run_bench(const RunOptions& options) {
  const io::LoadedCase loaded = load_checked_case(options.case_path, options.overrides);
  const io::Case& c = loaded.value;
  fmt::print("pistongap {} bench: {} ({} model, {} mesh {} × {})\n", kVersion, options.case_path,
             c.dynamics.model == io::DynamicsModel::kDynamic ? "dynamic" : "quasistatic",
             c.film.mesh == io::MeshMethod::kSnapped ? "snapped" : "mapped",
             c.film.elements_circumferential, c.film.elements_axial);
  sim::Simulation simulation(c);
  const sim::RunResult r = simulation.run();
  const double revs = std::max(r.revolutions, 1);
  const sim::CoarseStart& cs = r.coarse_start;
  // The coarse start is part of the wall time; the per-revolution and per-solve figures are
  // of the case's own mesh.
  const double own_time = r.wall_time_s - cs.wall_time_s;
  fmt::print("  status                     {} after {} revolutions\n", to_string(r.status),
             r.revolutions);
  fmt::print("  wall time                  {:.2f} s\n", r.wall_time_s);
  if (cs.used) {
    fmt::print(
        "  coarse start               {:.2f} s ({} × {}, {} after {} revolutions, {} film "
        "solves)\n",
        cs.wall_time_s, cs.elements_circumferential, cs.elements_axial,
        cs.status ? to_string(*cs.status) : "", cs.revolutions, cs.film_solves);
  } else {
    fmt::print("  coarse start               none{}\n",
               cs.note.empty() ? "" : " (" + cs.note + ")");
  }
  fmt::print("  time per revolution        {:.3f} s (case mesh)\n", own_time / revs);
  fmt::print("  steps per revolution       {:.0f}\n",
             static_cast<double>(r.integrator.steps) / revs);
  fmt::print("  RHS per revolution         {:.0f}\n",
             static_cast<double>(r.integrator.rhs_evaluations) / revs);
  fmt::print("  Jacobians per revolution   {:.1f}\n",
             static_cast<double>(r.integrator.jacobian_evaluations) / revs);
  fmt::print("  film solves per revolution {:.0f}\n", static_cast<double>(r.film_solves) / revs);
  fmt::print("  integrator restarts        {}\n", r.integrator.restarts.size());
  fmt::print("  factorisations per solve   {:.2f} (numeric LDLT of the Reynolds matrix)\n",
             r.film_solves > 0
                 ? static_cast<double>(r.film_factorizations) / static_cast<double>(r.film_solves)
                 : 0.0);
  fmt::print(
      "  time per film solve        {:.3f} ms (wall time / film solves, all overheads included)\n",
      r.film_solves > 0 ? 1e3 * own_time / static_cast<double>(r.film_solves) : 0.0);
  if (r.status != RunStatus::kConverged) {
    fmt::print(stderr, "error: {}\n", r.failure);
    return kExitFailure;
  }
  return kExitOk;
}

}  // namespace pg::app
