#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <numbers>
#include <optional>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <fmt/ranges.h>
#include <nlohmann/json.hpp>

#include "app/api.hpp"
#include "app/commands.hpp"
#include "app/console.hpp"
#include "app/interrupt.hpp"
#include "core/error.hpp"
#include "film/film_model.hpp"
#include "io/result_folder.hpp"
#include "io/schema.hpp"
#include "pistongap/version.hpp"
#include "sim/recorder.hpp"
#include "sim/revolution_map.hpp"
#include "sim/simulation.hpp"

namespace pg::app {

namespace {

constexpr double kRadToDeg = 180.0 / std::numbers::pi;
// Progress: a bar on a terminal, plain lines otherwise.
class ProgressPrinter {
 public:
  ProgressPrinter(bool quiet, const io::PeriodicSpec& periodic)
      : quiet_(quiet),
        tty_(isatty(fileno(stderr)) != 0),
        tol_(periodic.tolerance),
        coarse_nc_(periodic.coarse_elements_circumferential),
        coarse_na_(periodic.coarse_elements_axial) {}
  void update(const sim::Progress& p) {
    if (quiet_) return;
    if (!p.message.empty()) {
      eprint("{}{}\n", tty_ ? "\r\033[K" : "", p.message);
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
          eprint("{}revolution {}: change {:.3g} (ε = {}), {:.1f} s\n", prefix(), revolution_,
                 p.last_change, tol_, p.elapsed_s);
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
    eprint("\r  {}revolution {:>3}/{} [{}] {:6.1f} deg  {:7.1f} s  {}   ", prefix(), p.revolution,
           p.max_revolutions, bar, p.shaft_angle_deg, p.elapsed_s, eta(p));
    std::fflush(stderr);
  }
  void finish() {
    if (!quiet_ && tty_) eprint("\n");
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
    return coarse_ ? fmt::format("coarse start ({} × {}): ", coarse_nc_, coarse_na_)
                   : std::string();
  }
  bool quiet_;
  bool tty_;
  double tol_;
  int coarse_nc_;
  int coarse_na_;
  bool coarse_ = false;
  double phase_start_ = 0.0;
  int revolution_ = 0;
  std::vector<double> history_;
  std::vector<double> rev_times_;
};

// docs/theory.md (piezoviscous limit): samples whose film has μ(p) at its cap.
void warn_if_viscosity_capped(const sim::RunResult& r) {
  int capped = 0;
  double largest = 0.0;
  for (const auto& sample : r.samples) {
    if (sample.loads.viscosity_capped_area_fraction > 0) ++capped;
    largest = std::max(largest, sample.loads.viscosity_capped_area_fraction);
  }
  if (capped == 0) return;
  eprint(
      "warning: μ(p) is at its cap of {:g} μ0 in {} of {} samples (up to {:.3g} % of the "
      "gap): there the film's reduced pressure exceeds the viscosity law's limit and the "
      "pressures are the cap's, not the oil's; expected at edge contact with rigid bodies "
      "and in the Hertzian films of elastic ones (timeseries: "
      "viscosity_capped_area_fraction; docs/theory.md, piezoviscous limit)\n",
      film::FilmModel::kMaxViscosityRatio, capped, r.samples.size(), 100 * largest);
}

// ", N of them rollbacks to a sample" where the run rolled back (docs/theory.md).
std::string rollbacks_note(const sim::RunResult& r) {
  const int n = sim::count_rollbacks(r.integrator.restarts);
  return n == 0 ? std::string() : fmt::format(", {} of them rollbacks to a sample", n);
}

}  // namespace

// The periodic-orbit method, its work and what it found, on one line.
std::string periodic_line(const io::Case& c, const sim::RunResult& r) {
  const sim::PeriodicOutcome& p = r.periodic;
  std::string line = fmt::format(
      "periodic: {}, {} revolutions ({} with sensitivities){}",
      io::choice_name(c, "periodic.method"), r.revolutions, p.sensitivity_revolutions,
      p.newton_iterations > 0 ? fmt::format(", {} Newton iterations", p.newton_iterations)
                              : std::string());
  if (p.stability) {
    line += "; " + p.stability->description;
  } else if (p.diagnosis) {
    line += "; " + p.diagnosis->text;
  }
  return line;
}

nlohmann::ordered_json commit_run_folder(io::ResultFolder& folder, const io::Case& c,
                                         const sim::RunResult& r,
                                         const std::shared_ptr<const film::FilmModel>& film_model,
                                         const sim::RunInfo& info) {
  nlohmann::ordered_json summary;
  try {
    summary = sim::write_run_folder(folder.staging(), c, r, film_model, info);
  } catch (const std::exception& e) {
    // Writing failed (a full disk, an I/O error): the folder becomes a failure record alone,
    // if even that can be written; otherwise the target stays as it was.
    const std::string why = e.what();
    folder.clear_staging();
    sim::RunResult record = r;
    record.status = RunStatus::kFailed;
    record.failure = fmt::format(
        "writing the results failed: {} (the computation ended {} after "
        "{} revolution(s); its results are lost)",
        why, to_string(r.status), r.revolutions);
    record.samples.clear();
    try {
      (void)sim::write_run_folder(folder.staging(), c, record, film_model, info);
      folder.commit();
    } catch (const std::exception& e2) {
      throw SolverError(fmt::format("{}\n  nothing was written ({}); {} is unchanged",
                                    record.failure, e2.what(), folder.target().string()));
    }
    throw SolverError(fmt::format("{}\n  the failure is recorded in {}", record.failure,
                                  (folder.target() / "summary.json").string()));
  }
  folder.commit();
  return summary;
}

int run_simulation(const RunOptions& options) {
  const io::LoadedCase loaded = load_checked_case(options.case_path, options.overrides);
  const io::Case& c = loaded.value;
  std::filesystem::path dir = options.out_dir;
  if (dir.empty()) {
    dir = std::filesystem::path("results") /
          (c.name.empty() ? std::filesystem::path(options.case_path).stem().string() : c.name);
  }
  // Checked and locked before anything is computed; written in a staging folder that
  // replaces the target only when it is complete (io/result_folder.hpp).
  io::ResultFolder folder(
      dir, {"--out", options.overwrite, "summary.json", sim::estimated_run_folder_bytes(c)});
  if (!options.quiet) {
    if (!folder.notice().empty()) eprint("note: {}\n", folder.notice());
    eprint("pistongap {}: {} model, {} × {} elements, ε = {}, up to {} revolutions → {}\n",
           kVersion, io::choice_name(c, "dynamics.model"), c.film.elements_circumferential,
           c.film.elements_axial, c.periodic.tolerance, c.periodic.max_revolutions, dir.string());
  }
  ensure_elastic_operators(options.case_path, options.overrides, c, options.quiet);
  sim::Simulation simulation(c);
  ProgressPrinter printer(options.quiet, c.periodic);
  const sim::RunResult r = simulation.run([&](const sim::Progress& p) { printer.update(p); },
                                          [] { return interrupt_reason(); });
  printer.finish();
  if (!options.quiet) warn_if_viscosity_capped(r);

  const sim::RunInfo info{options.case_path, options.command_line};
  nlohmann::ordered_json summary;
  try {
    summary = commit_run_folder(folder, c, r, simulation.film_model(), info);
  } catch (const SolverError& e) {
    eprint("error: {}\n", e.what());
    return kExitFailure;
  }
  const auto& stats = summary["statistics"];

  if (is_periodic(r.status)) {
    if (!options.quiet) {
      oprint(
          "{} after {} revolutions (change {:.3g} < ε = {}) in {:.1f} s; {} steps, {} film "
          "solves{}\n",
          r.status == RunStatus::kConverged ? "converged" : "converged to an UNSTABLE orbit",
          r.revolutions, r.history.back().change, c.periodic.tolerance, r.wall_time_s,
          r.integrator.steps, r.film_solves,
          r.integrator.restarts.empty()
              ? std::string()
              : fmt::format(", {} integrator restart(s){} (summary.json: solver.restarts)",
                            r.integrator.restarts.size(), rollbacks_note(r)));
      oprint("  {}\n", periodic_line(c, r));
      if (!r.samples.empty()) {
        oprint("  MOFT min {:.3f} um, mean leakage {:.4g} m^3/s, mean friction power {:.4g} W\n",
               stats["moft"]["min"].get<double>() * 1e6,
               summary["mean_leakage"]["value"].get<double>(),
               summary["mean_friction_power"]["value"].get<double>());
      }
      oprint("  results in {}\n", dir.string());
    }
    return kExitOk;
  }
  eprint("error: run {} after {} revolution(s): {}\n  partial results in {}\n", to_string(r.status),
         r.revolutions, r.failure, dir.string());
  if (r.status == RunStatus::kNotPeriodic && !options.quiet) {
    eprint("  {}\n  the last {} revolutions: {}\n", periodic_line(c, r),
           std::min<int>(r.revolutions, sim::kTailRevolutions),
           (dir / "last_revolutions.csv").string());
  }
  return r.status == RunStatus::kInterrupted ? interrupt_exit_code() : kExitFailure;
}

namespace {

// One timed run of `bench`, printed as its block; what the rigid reference is compared on.
struct BenchFigures {
  bool periodic = false;
  double wall_time_s = 0.0;
  double per_revolution_s = 0.0;
  double per_film_solve_ms = 0.0;
  std::string failure;
};

BenchFigures bench_once(const io::Case& c, const std::string& case_path,
                        const std::vector<std::string>& overrides, bool quiet) {
  ensure_elastic_operators(case_path, overrides, c, quiet);
  sim::Simulation simulation(c);
  const sim::RunResult r = simulation.run();
  const double revs = std::max(r.revolutions, 1);
  const sim::CoarseStart& cs = r.coarse_start;
  // The coarse start is part of the wall time; the per-revolution and per-solve figures are
  // of the case's own mesh.
  const double own_time = r.wall_time_s - cs.wall_time_s;
  oprint("  status                     {} after {} revolutions\n", to_string(r.status),
         r.revolutions);
  oprint("  wall time                  {:.2f} s\n", r.wall_time_s);
  oprint(
      "  periodic method            {} ({} revolutions with sensitivities, {} Newton "
      "iterations)\n",
      io::choice_name(c, "periodic.method"), r.periodic.sensitivity_revolutions,
      r.periodic.newton_iterations);
  if (r.periodic.stability) {
    oprint("  stability                  {}\n", r.periodic.stability->description);
  }
  if (cs.used) {
    oprint(
        "  coarse start               {:.2f} s ({} × {}, {} after {} revolutions, {} film "
        "solves)\n",
        cs.wall_time_s, cs.elements_circumferential, cs.elements_axial,
        cs.status ? to_string(*cs.status) : "", cs.revolutions, cs.film_solves);
  } else {
    oprint("  coarse start               none{}\n", cs.note.empty() ? "" : " (" + cs.note + ")");
  }
  oprint("  time per revolution        {:.3f} s (case mesh)\n", own_time / revs);
  oprint("  steps per revolution       {:.0f}\n", static_cast<double>(r.integrator.steps) / revs);
  oprint("  RHS per revolution         {:.0f}\n",
         static_cast<double>(r.integrator.rhs_evaluations) / revs);
  oprint("  Jacobians per revolution   {:.1f}\n",
         static_cast<double>(r.integrator.jacobian_evaluations) / revs);
  oprint("  film solves per revolution {:.0f}\n", static_cast<double>(r.film_solves) / revs);
  oprint("  integrator restarts        {}{}\n", r.integrator.restarts.size(), rollbacks_note(r));
  oprint("  factorisations per solve   {:.2f} (numeric LDLT of the Reynolds matrix)\n",
         r.film_solves > 0
             ? static_cast<double>(r.film_factorizations) / static_cast<double>(r.film_solves)
             : 0.0);
  if (r.coupled.solves > 0) {
    oprint(
        "  coupled evaluations        {:.2f} per solve ({} solves, {} from the secant "
        "predictor, {} of those restarted)\n",
        static_cast<double>(r.coupled.evaluations) / static_cast<double>(r.coupled.solves),
        r.coupled.solves, r.coupled.predicted, r.coupled.predictions_failed);
  }
  BenchFigures f;
  f.periodic = is_periodic(r.status);
  f.wall_time_s = r.wall_time_s;
  f.per_revolution_s = own_time / revs;
  f.per_film_solve_ms =
      r.film_solves > 0 ? 1e3 * own_time / static_cast<double>(r.film_solves) : 0.0;
  f.failure = r.failure;
  oprint(
      "  time per film solve        {:.3f} ms (wall time / film solves, all overheads included)\n",
      f.per_film_solve_ms);
  return f;
}

// The rigid reference of `bench --rigid-reference` (docs/user-guide.md, bench): the same
// case with rigid bodies, the paper's constant viscosity and a Newtonian shear.
const std::vector<std::string> kRigidReference = {
    "elastic.model=\"rigid\"", "fluid.viscosity_law=\"constant\"", "fluid.shear_limit=\"none\""};

}  // namespace

int run_bench(const RunOptions& options) {
  const io::LoadedCase loaded = load_checked_case(options.case_path, options.overrides);
  const io::Case& c = loaded.value;
  // The reference's case is loaded (and checked) before the timed run: a bad override fails
  // at once, not after minutes.
  std::vector<std::string> reference_overrides;
  std::optional<io::Case> reference;
  if (options.rigid_reference) {
    reference_overrides = options.overrides;
    reference_overrides.insert(reference_overrides.end(), kRigidReference.begin(),
                               kRigidReference.end());
    reference = load_checked_case(options.case_path, reference_overrides).value;
  }
  oprint("pistongap {} bench: {} ({} model, {} mesh {} × {})\n", kVersion, options.case_path,
         io::choice_name(c, "dynamics.model"), io::choice_name(c, "film.mesh"),
         c.film.elements_circumferential, c.film.elements_axial);
  const BenchFigures f = bench_once(c, options.case_path, options.overrides, options.quiet);
  if (!f.periodic) {
    eprint("error: {}\n", f.failure);
    return kExitFailure;
  }
  if (!reference) return kExitOk;
  oprint("rigid reference in the same sitting: {}\n", fmt::join(kRigidReference, " "));
  const BenchFigures g = bench_once(*reference, options.case_path, reference_overrides, true);
  if (!g.periodic) {
    eprint("error: the rigid reference: {}\n", g.failure);
    return kExitFailure;
  }
  oprint(
      "  case / rigid reference     wall time {:.1f}×, per revolution {:.1f}×, per film "
      "solve {:.1f}×\n",
      f.wall_time_s / g.wall_time_s, f.per_revolution_s / g.per_revolution_s,
      g.per_film_solve_ms > 0 ? f.per_film_solve_ms / g.per_film_solve_ms : 0.0);
  return kExitOk;
}

}  // namespace pg::app
