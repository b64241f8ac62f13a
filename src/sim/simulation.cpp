#include "sim/simulation.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

#include <fmt/format.h>

#include "core/error.hpp"
#include "sim/revolution_map.hpp"

namespace pg::sim {

namespace {
// A stop asked for by the caller (a signal), unwinding from a sample to Simulation::run.
class Interrupted : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};
}  // namespace

namespace {
constexpr double kTwoPi = 2.0 * std::numbers::pi;
}

Simulation::Simulation(const io::Case& c)
    : case_(c),
      film_model_(std::make_shared<const film::FilmModel>(case_)),
      model_(dynamics::make_micro_motion_model(case_, film_model_)),
      workspace_(model_->make_workspace()) {}

void Simulation::initial_state(double* y, RunResult& result,
                               const std::function<void(const Progress&)>& on_progress,
                               const std::function<std::string()>& stop) {
  model_->initial_state(y);
  CoarseStart& cs = result.coarse_start;
  if (case_.periodic.start != io::PeriodicStart::kCoarse) return;
  if (case_.film.elements_circumferential <= kCoarseElementsCircumferential &&
      case_.film.elements_axial <= kCoarseElementsAxial) {
    cs.note = "the case mesh is not finer than the coarse mesh";
    return;
  }
  io::Case coarse_case = case_;
  coarse_case.film.elements_circumferential = kCoarseElementsCircumferential;
  coarse_case.film.elements_axial = kCoarseElementsAxial;
  coarse_case.periodic.start = io::PeriodicStart::kConcentric;
  cs.elements_circumferential = kCoarseElementsCircumferential;
  cs.elements_axial = kCoarseElementsAxial;
  RunResult r;
  try {
    Simulation coarse(coarse_case);
    coarse.evaluate_samples_ = false;
    r = coarse.run(
        [&](const Progress& p) {
          if (!on_progress) return;
          Progress q = p;
          q.coarse_start = true;
          on_progress(q);
        },
        stop);
  } catch (const std::exception& e) {
    r.status = RunStatus::kFailed;
    r.failure = e.what();
  }
  if (r.status == RunStatus::kInterrupted) throw Interrupted(r.failure);
  cs.status = r.status;
  cs.revolutions = r.revolutions;
  cs.film_solves = r.film_solves;
  cs.wall_time_s = r.wall_time_s;
  // A coarse run that is not periodic within max_revolutions still ends nearer the orbit
  // than the concentric state; one that failed does not give a state.
  Progress done;
  if (r.status == RunStatus::kFailed ||
      r.final_state.size() != static_cast<std::size_t>(model_->state_size())) {
    cs.note = "the coarse run failed (" + r.failure + "); starting concentric";
    done.message = fmt::format("coarse start ({} × {}): {}", cs.elements_circumferential,
                               cs.elements_axial, cs.note);
  } else {
    std::copy(r.final_state.begin(), r.final_state.end(), y);
    cs.used = true;
    done.message = fmt::format(
        "coarse start ({} × {}): {} after {} revolutions (change {:.3g}), {:.1f} s; the case's "
        "mesh starts from its state",
        cs.elements_circumferential, cs.elements_axial, to_string(r.status), r.revolutions,
        r.history.empty() ? 0.0 : r.history.back().change, r.wall_time_s);
  }
  if (on_progress) on_progress(done);
}

RunResult Simulation::run(const std::function<void(const Progress&)>& on_progress,
                          const std::function<std::string()>& stop) {
  RunResult result;
  const auto start = std::chrono::steady_clock::now();
  auto elapsed = [&] {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  };
  RevolutionMap map(case_, *model_, *workspace_);
  const int n = map.state_size();
  const double period = map.period();
  std::vector<double> y(static_cast<std::size_t>(n));
  std::vector<double> y_start(static_cast<std::size_t>(n));
  try {
    initial_state(y.data(), result, on_progress, stop);
  } catch (const Interrupted& e) {
    result.status = RunStatus::kInterrupted;
    result.failure = std::string(e.what()) + " (during the coarse-mesh start)";
    result.wall_time_s = elapsed();
    return result;
  }
  map.restart(0.0, y.data());
  // The film is evaluated at the sample states (one force balance or film solve each) only
  // for the revolution that is kept: the converged one, the last one, or the one that failed.
  int rev_kept = 1;
  auto evaluate_samples = [&] {
    result.samples.clear();
    if (evaluate_samples_) map.evaluate_samples(rev_kept, result.samples);
  };
  Progress progress;
  progress.max_revolutions = case_.periodic.max_revolutions;
  bool converged = false;
  // The periodic-orbit method: fixed-point iteration of the revolution map from the
  // initial state (docs/model.md §8).
  try {
    for (int rev = 1; rev <= case_.periodic.max_revolutions; ++rev) {
      rev_kept = rev;
      y_start = y;
      map.advance(rev, y, [&](int k) {
        if (stop) {
          if (std::string why = stop(); !why.empty()) {
            throw Interrupted(
                fmt::format("{} during revolution {} at {:.1f} deg", why, rev,
                            k * case_.output.sample_interval * 180.0 / std::numbers::pi));
          }
        }
        if (!on_progress) return;
        progress.revolution = rev;
        progress.shaft_angle_deg = k * case_.output.sample_interval * 180.0 / std::numbers::pi;
        progress.elapsed_s = elapsed();
        on_progress(progress);
      });
      result.revolutions = rev;
      result.final_state = y;
      const double change = periodic_change(case_, *model_, (rev - 1) * period, y_start.data(),
                                            rev * period, y.data(), map.rate_maxima());
      result.history.push_back({rev, change, elapsed()});
      progress.last_change = change;
      if (change < case_.periodic.tolerance && rev > 1) {
        result.status = RunStatus::kConverged;
        converged = true;
        break;
      }
    }
    evaluate_samples();
    if (!converged) {
      result.status = RunStatus::kNotPeriodic;
      result.failure = fmt::format(
          "the motion did not become periodic to ε = {} within {} revolutions (last change {:.3g})",
          case_.periodic.tolerance, case_.periodic.max_revolutions,
          result.history.empty() ? 0.0 : result.history.back().change);
    }
  } catch (const Interrupted& e) {
    // What this revolution computed up to the stop is kept, as for a failure (a second
    // signal ends the process at once: the handler is reset by the first).
    result.status = RunStatus::kInterrupted;
    result.failure = e.what();
    try {
      evaluate_samples();
    } catch (const std::exception&) {
    }
  } catch (const std::exception& e) {
    result.status = RunStatus::kFailed;
    result.failure = e.what();
    // Keep what this revolution computed before the failure: the samples whose film
    // evaluation succeeds, up to the first that does not.
    try {
      evaluate_samples();
    } catch (const std::exception&) {
      // result.samples holds the samples evaluated before the one that failed.
    }
  }
  result.integrator = map.integrator().stats();
  result.film_solves = workspace_->film_solves();
  result.film_factorizations = workspace_->film_factorizations();
  result.wall_time_s = elapsed();
  return result;
}

}  // namespace pg::sim
