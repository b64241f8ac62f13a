#include "sim/simulation.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <numbers>

#include <fmt/format.h>

#include "core/error.hpp"

namespace pg::sim {

namespace {
constexpr double kTwoPi = 2.0 * std::numbers::pi;
}

Simulation::Simulation(const io::Case& c)
    : case_(c),
      film_model_(std::make_shared<const film::FilmModel>(case_)),
      model_(dynamics::make_micro_motion_model(case_, film_model_)),
      workspace_(model_->make_workspace()) {}

void Simulation::initial_state(double* y, RunResult& result,
                               const std::function<void(const Progress&)>& on_progress) {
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
    r = coarse.run([&](const Progress& p) {
      if (!on_progress) return;
      Progress q = p;
      q.coarse_start = true;
      on_progress(q);
    });
  } catch (const std::exception& e) {
    r.status = RunStatus::kFailed;
    r.failure = e.what();
  }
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

RunResult Simulation::run(const std::function<void(const Progress&)>& on_progress) {
  RunResult result;
  const auto start = std::chrono::steady_clock::now();
  auto elapsed = [&] {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  };
  const int n = model_->state_size();
  const double omega = model_->omega();
  const double period = kTwoPi / omega;
  const int samples = static_cast<int>(std::lround(kTwoPi / case_.output.sample_interval));
  const double dt = period / samples;

  dynamics::IntegratorOptions opts;
  opts.relative_tolerance = case_.dynamics.relative_tolerance;
  opts.absolute_tolerance.resize(static_cast<std::size_t>(n));
  model_->absolute_tolerances(case_.dynamics.absolute_tolerance,
                              case_.dynamics.rate_absolute_tolerance,
                              opts.absolute_tolerance.data());
  opts.min_step = case_.dynamics.min_step;
  opts.max_order = case_.dynamics.max_order;
  opts.max_restarts = case_.dynamics.max_restarts;
  opts.creep_steps = case_.dynamics.creep_steps;
  // Samples come from CVODE's interpolation (CV_NORMAL), so the step is bounded only by
  // dynamics.max_step (shaft angle), which keeps it from stepping over a pressure ramp.
  opts.max_step = case_.dynamics.max_step / omega;
  dynamics::StiffIntegrator::Jacobian jac;
  if (model_->has_jacobian()) {
    jac = [this](double t, const double* y, const double*, double* j) {
      model_->jacobian(t, y, j, *workspace_);
    };
  }
  dynamics::StiffIntegrator integ(
      n, [this](double t, const double* y, double* ydot) { model_->rhs(t, y, ydot, *workspace_); },
      jac, opts);
  integ.describe_time = [omega](double t) {
    const double deg = std::fmod(omega * t, kTwoPi) * 180.0 / std::numbers::pi;
    return fmt::format("revolution {}, shaft angle {:.2f} deg (t = {:.6e} s)",
                       static_cast<int>(omega * t / kTwoPi) + 1, deg, t);
  };

  std::vector<double> y(static_cast<std::size_t>(n));
  std::vector<double> y_start(static_cast<std::size_t>(n));
  initial_state(y.data(), result, on_progress);
  integ.reset(0.0, y.data());
  // The states at the sample times of the current revolution. The film is evaluated at
  // them (one force balance or film solve each) only for the revolution that is kept:
  // the converged one, the last one, or the one that failed.
  std::vector<double> states(static_cast<std::size_t>(n) * static_cast<std::size_t>(samples));
  // BDF steps in the interval ending at each sample (the first one: since the previous
  // revolution's last sample), a diagnostic of where the integrator spends its steps.
  std::vector<long> interval_steps(static_cast<std::size_t>(samples), 0);
  long steps_so_far = 0;
  int stored = 0;
  double t_rev = 0.0;
  auto evaluate_samples = [&] {
    result.samples.clear();
    if (!evaluate_samples_) return;
    result.samples.reserve(static_cast<std::size_t>(stored));
    for (int k = 0; k < stored; ++k) {
      result.samples.push_back(model_->evaluate(
          t_rev + k * dt, states.data() + static_cast<std::size_t>(k * n), *workspace_));
      result.samples.back().shaft_angle = k * case_.output.sample_interval;
      result.samples.back().integrator_steps = interval_steps[static_cast<std::size_t>(k)];
    }
  };
  Progress progress;
  progress.max_revolutions = case_.periodic.max_revolutions;
  bool converged = false;
  try {
    for (int rev = 1; rev <= case_.periodic.max_revolutions; ++rev) {
      const double t0 = (rev - 1) * period;
      t_rev = t0;
      y_start = y;
      stored = 0;
      std::array<double, 4> vmax{};
      for (int k = 0; k < samples; ++k) {
        const double t = t0 + k * dt;
        if (k > 0) integ.advance_to(t, y.data());
        const long steps_now = integ.steps();
        interval_steps[static_cast<std::size_t>(k)] = steps_now - steps_so_far;
        steps_so_far = steps_now;
        std::copy(y.begin(), y.end(), states.begin() + static_cast<std::ptrdiff_t>(k) * n);
        stored = k + 1;
        if (const auto v = model_->micro_velocity(t, y.data())) {
          for (std::size_t i = 0; i < 4; ++i) vmax[i] = std::max(vmax[i], std::abs((*v)[i]));
        }
        if (on_progress) {
          progress.revolution = rev;
          progress.shaft_angle_deg = k * case_.output.sample_interval * 180.0 / std::numbers::pi;
          progress.elapsed_s = elapsed();
          on_progress(progress);
        }
      }
      integ.advance_to(rev * period, y.data());
      result.revolutions = rev;
      result.final_state = y;
      // Periodic convergence (docs/model.md §8): eccentricities relative to c, tilts relative to
      // c/L_gap, velocities relative to their revolution maximum.
      const double c = case_.bore.clearance;
      const double l_gap = model_->pump().kinematics().edges(0.0).length;
      const auto p0 = model_->micro_position(t0, y_start.data());
      const auto p1 = model_->micro_position(rev * period, y.data());
      double change = 0.0;
      for (int i = 0; i < 4; ++i) {
        const double s = i < 2 ? c : c / l_gap;
        change = std::max(
            change,
            std::abs(p1[static_cast<std::size_t>(i)] - p0[static_cast<std::size_t>(i)]) / s);
      }
      const auto v0 = model_->micro_velocity(t0, y_start.data());
      const auto v1 = model_->micro_velocity(rev * period, y.data());
      if (v0 && v1) {
        for (std::size_t i = 0; i < 4; ++i) {
          change = std::max(change, std::abs((*v1)[i] - (*v0)[i]) / std::max(vmax[i], 1e-30));
        }
      }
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
  result.integrator = integ.stats();
  result.film_solves = workspace_->film_solves();
  result.film_factorizations = workspace_->film_factorizations();
  result.wall_time_s = elapsed();
  return result;
}

}  // namespace pg::sim
