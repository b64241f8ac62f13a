#include "sim/revolution_map.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include <fmt/format.h>

#include "core/error.hpp"

namespace pg::sim {

namespace {
constexpr double kTwoPi = 2.0 * std::numbers::pi;
// A rollback's steps are at most this fraction of the sample interval (docs/theory.md,
// rollback to a sample): the BDF's trial states then lie closer to the films just solved.
constexpr int kRollbackSubsteps = 8;

dynamics::IntegratorOptions integrator_options(const io::Case& c,
                                               const dynamics::MicroMotionModel& model) {
  dynamics::IntegratorOptions opts;
  opts.relative_tolerance = c.dynamics.relative_tolerance;
  opts.absolute_tolerance.resize(static_cast<std::size_t>(model.state_size()));
  model.absolute_tolerances(c.dynamics.absolute_tolerance, c.dynamics.rate_absolute_tolerance,
                            opts.absolute_tolerance.data());
  opts.min_step = c.dynamics.min_step;
  opts.max_order = c.dynamics.max_order;
  opts.max_restarts = c.dynamics.max_restarts;
  opts.creep_steps = c.dynamics.creep_steps;
  // Samples come from CVODE's interpolation (CV_NORMAL), so the step is bounded only by
  // dynamics.max_step (shaft angle), which keeps it from stepping over a pressure ramp.
  opts.max_step = c.dynamics.max_step / model.omega();
  // The monodromy's columns follow the steps the state's error test chooses: with the
  // sensitivities in the error test the baseline took 15× the steps (the film's active
  // set switches make ∂f/∂y jump), and the columns agree with differences of whole
  // revolutions to the accuracy docs/verification.md states without it.
  opts.sensitivity_error_control = false;
  return opts;
}
}  // namespace

RevolutionMap::RevolutionMap(const io::Case& c, const dynamics::MicroMotionModel& model,
                             dynamics::MotionWorkspace& workspace)
    : case_(c),
      model_(model),
      workspace_(workspace),
      n_(model.state_size()),
      period_(kTwoPi / model.omega()),
      samples_(static_cast<int>(std::lround(kTwoPi / c.output.sample_interval))),
      dt_(period_ / samples_),
      integrator_(
          n_,
          [this](double t, const double* y, double* ydot) { model_.rhs(t, y, ydot, workspace_); },
          model.has_jacobian() ? dynamics::StiffIntegrator::Jacobian(
                                     [this](double t, const double* y, const double*, double* j) {
                                       model_.jacobian(t, y, j, workspace_);
                                     })
                               : dynamics::StiffIntegrator::Jacobian(),
          integrator_options(c, model)),
      states_(static_cast<std::size_t>(n_) * static_cast<std::size_t>(samples_)),
      interval_steps_(static_cast<std::size_t>(samples_), 0),
      scales_(static_cast<std::size_t>(n_)) {
  model.state_scales(scales_.data());
  if (model.film().transient_deformation()) {
    // The deformation's clock advances at every accepted step (docs/theory.md).
    integrator_.on_step = [this](double t, const double* y) {
      model_.accept_step(t, y, workspace_);
    };
    sample_refs_.assign(static_cast<std::size_t>(samples_),
                        workspace.film.make_deformation_reference());
    workspace.film.save_deformation_clock(clock_at_sample_);  // sizes it, once
  }
  const double omega = model.omega();
  integrator_.describe_time = [omega](double t) {
    const double deg = std::fmod(omega * t, kTwoPi) * 180.0 / std::numbers::pi;
    return fmt::format("revolution {}, shaft angle {:.2f} deg (t = {:.6e} s)",
                       static_cast<int>(omega * t / kTwoPi) + 1, deg, t);
  };
}

// A transient deformation's clock goes on across a restart at the time the last revolution
// ended (the periodic method's next start, docs/theory.md): the deformation is not a state
// of the periodic method, and the history up to that time is the nearest one it has; a
// clock that does not reach the time (a run's start) starts afresh, instant.
void RevolutionMap::restart(double t, const double* y) {
  if (!workspace_.film.continue_deformation_clock(t)) model_.start_clock(t, y, workspace_);
  integrator_.reset(t, y);
}

void RevolutionMap::restart_with_sensitivities(double t, const double* y) {
  if (!workspace_.film.continue_deformation_clock(t)) model_.start_clock(t, y, workspace_);
  integrator_.reset_with_sensitivities(t, y, scales_.data());
}

void RevolutionMap::advance(int rev, std::vector<double>& y,
                            const std::function<void(int k)>& on_sample) {
  const double t0 = (rev - 1) * period_;
  stored_ = 0;
  rate_max_ = {};
  for (int k = 0; k < samples_; ++k) {
    const double t = t0 + k * dt_;
    if (k > 0) advance_from_sample(t0, k - 1, t, y);
    if (!sample_refs_.empty()) workspace_.film.save_deformation_clock(clock_at_sample_);
    const long steps_now = integrator_.steps();
    interval_steps_[static_cast<std::size_t>(k)] = steps_now - steps_so_far_;
    steps_so_far_ = steps_now;
    std::copy(y.begin(), y.end(), states_.begin() + static_cast<std::ptrdiff_t>(k) * n_);
    if (!sample_refs_.empty()) {
      // A transient deformation: the film at a sample depends on the run's history there,
      // so the reference it steps from is kept now (no film solve) and the film solved from
      // it if this revolution is the one kept (evaluate_samples, docs/theory.md).
      model_.sample_reference(t, y.data(), workspace_, sample_refs_[static_cast<std::size_t>(k)]);
    }
    stored_ = k + 1;
    if (const auto v = model_.micro_velocity(t, y.data())) {
      for (std::size_t i = 0; i < 4; ++i) rate_max_[i] = std::max(rate_max_[i], std::abs((*v)[i]));
    }
    if (on_sample) on_sample(k);
  }
  advance_from_sample(t0, samples_ - 1, rev * period_, y);
}

// docs/theory.md, rollback to a sample: a failed interval is integrated once more from its
// first sample (its state, and the deformation's clock as it was there) in steps of at most
// 1/kRollbackSubsteps of the interval; a second failure is final and names both.
void RevolutionMap::advance_from_sample(double t0, int k, double t, std::vector<double>& y) {
  std::string first;
  try {
    integrator_.advance_to(t, y.data());
    return;
  } catch (const SolverError& e) {
    if (integrator_.sensitivities_on()) throw;  // the sensitivities at the sample are not kept
    first = e.what();
  }
  const double t_sample = t0 + k * dt_;
  std::copy_n(states_.begin() + static_cast<std::ptrdiff_t>(k) * n_, n_, y.begin());
  if (!sample_refs_.empty()) {
    workspace_.film.restore_deformation_clock(clock_at_sample_, t_sample);
  }
  const std::string where = integrator_.describe_time(t_sample);
  integrator_.roll_back(t_sample, y.data(), dt_ / kRollbackSubsteps,
                        fmt::format("{}{}: {}", kRollbackReason, where, first));
  try {
    integrator_.advance_to(t, y.data());
  } catch (const SolverError& e) {
    integrator_.release_step_limit();
    throw SolverError(fmt::format(
        "{}; this was the second attempt, after a rollback to the sample at {} with steps of "
        "at most 1/{} of the sample interval (the first: {})",
        e.what(), where, kRollbackSubsteps, first));
  }
  integrator_.release_step_limit();
}

void RevolutionMap::evaluate_samples(int rev, std::vector<dynamics::PistonSnapshot>& out) const {
  out.clear();
  out.reserve(static_cast<std::size_t>(stored_));
  const double t0 = (rev - 1) * period_;
  const bool transient = !sample_refs_.empty();
  // A transient deformation: each sample's film from its reference (pinned), the clock put
  // back afterwards, also when an evaluation throws.
  film::DeformationClock clock;
  if (transient) workspace_.film.save_deformation_clock(clock);
  struct PutBack {
    film::FilmWorkspace& film;
    const film::DeformationClock& clock;
    bool on;
    ~PutBack() {
      if (on) film.restore_deformation_clock(clock, std::numeric_limits<double>::infinity());
    }
  } put_back{workspace_.film, clock, transient};
  for (int k = 0; k < stored_; ++k) {
    if (transient) {
      workspace_.film.pin_deformation_reference(sample_refs_[static_cast<std::size_t>(k)]);
    }
    out.push_back(model_.evaluate(t0 + k * dt_, states_.data() + static_cast<std::size_t>(k * n_),
                                  workspace_));
    out.back().shaft_angle = k * case_.output.sample_interval;
    out.back().integrator_steps = interval_steps_[static_cast<std::size_t>(k)];
  }
}

int count_rollbacks(const std::vector<dynamics::IntegratorRestart>& restarts) {
  return static_cast<int>(std::count_if(restarts.begin(), restarts.end(), [](const auto& r) {
    return r.reason.starts_with(kRollbackReason);
  }));
}

double periodic_change(const io::Case& c, const dynamics::MicroMotionModel& model, double t0,
                       const double* y0, double t1, const double* y1,
                       const std::array<double, 4>& rate_max) {
  const double clearance = c.bore.clearance;
  const double l_gap = model.pump().kinematics().edges(0.0).length;
  const auto p0 = model.micro_position(t0, y0);
  const auto p1 = model.micro_position(t1, y1);
  double change = 0.0;
  for (std::size_t i = 0; i < 4; ++i) {
    const double s = i < 2 ? clearance : clearance / l_gap;
    change = std::max(change, std::abs(p1[i] - p0[i]) / s);
  }
  const auto v0 = model.micro_velocity(t0, y0);
  const auto v1 = model.micro_velocity(t1, y1);
  if (v0 && v1) {
    for (std::size_t i = 0; i < 4; ++i) {
      change = std::max(change, std::abs((*v1)[i] - (*v0)[i]) / std::max(rate_max[i], 1e-30));
    }
  }
  return change;
}

}  // namespace pg::sim
