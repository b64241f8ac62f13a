// The one wrapper around SUNDIALS CVODES (variable-order BDF, Newton with a dense direct
// linear solver, optionally the forward sensitivities to the initial state), docs/model.md §8.
// Every return flag is checked; failures become pg::SolverError naming the time (or what the caller
// maps it to) and CVODE's reason.
#pragma once

#include <functional>
#include <memory>
#include <string>
#include <vector>

namespace pg::dynamics {

struct IntegratorOptions {
  double relative_tolerance = 1e-6;
  std::vector<double> absolute_tolerance;  // one per state component
  double min_step = 0.0;                   // [s]; 0: CVODE's default
  double max_step = 0.0;                   // [s]; 0: unbounded
  int max_order = 5;                       // BDF order ≤ 5
  long max_steps = 100000;                 // between two output times
  // Restarts allowed over the integrator's life after a failed step (CV_CONV_FAILURE,
  // CV_ERR_FAILURE): the method is reinitialised at the last reached state (order 1, new
  // Jacobian, new step size) and continues. 0: the first failure is final.
  int max_restarts = 0;
  // Steps within one advance_to() after which the method counts as creeping (tiny steps at
  // a kink of the right-hand side) and is restarted as after a failed step. Creep restarts
  // have their own budget of max_restarts; once it is used up the step limit is max_steps
  // again. 0: never.
  long creep_steps = 0;
  // Whether the sensitivities (reset_with_sensitivities) take part in the local error test
  // (CVodeSetSensErrCon): more accurate monodromy matrices, more steps.
  bool sensitivity_error_control = true;
};

/// A restart after a failed step: when, and CVODE's flag (CV_CONV_FAILURE, CV_ERR_FAILURE).
struct IntegratorRestart {
  double time = 0.0;  // [s]
  std::string reason;
};

/// Counters since construction (CVODE's, plus the wrapper's Jacobian calls).
struct IntegratorStats {
  long steps = 0;
  long rhs_evaluations = 0;       // by the integrator itself
  long jacobian_evaluations = 0;  // user or difference-quotient Jacobians
  long rhs_for_jacobian = 0;      // RHS calls of difference-quotient Jacobians
  long linear_setups = 0;
  long error_test_failures = 0;
  long nonlinear_iterations = 0;
  long nonlinear_failures = 0;
  long sensitivity_jacobians = 0;  // Jacobians for the variational equations (one per state)
  int last_order = 0;
  double last_step = 0.0;
  std::vector<IntegratorRestart> restarts;
};

class StiffIntegrator {
 public:
  /// ẏ = f(t, y). Throwing from `rhs` aborts the step; the exception is rethrown.
  using Rhs = std::function<void(double t, const double* y, double* ydot)>;
  /// J = ∂f/∂y, column-major n × n (J[i + n j] = ∂f_i/∂y_j). `fy` is f(t, y).
  using Jacobian = std::function<void(double t, const double* y, const double* fy, double* jac)>;

  /// `jacobian` may be empty: CVODE then builds it by difference quotients.
  StiffIntegrator(int size, Rhs rhs, Jacobian jacobian, const IntegratorOptions& options);
  ~StiffIntegrator();
  StiffIntegrator(const StiffIntegrator&) = delete;
  StiffIntegrator& operator=(const StiffIntegrator&) = delete;

  /// Sets the state at t0 and restarts the method (order 1, new step size).
  void reset(double t0, const double* y0);
  /// A rollback after a failed advance_to(): as reset() at an earlier state (t0, y0), with
  /// the step at most max_step (> 0; and the options' max_step) until release_step_limit(),
  /// and a restart record at t0
  /// with `reason` (stats().restarts). The caller restores whatever else the right-hand
  /// side keeps (sim::RevolutionMap: the deformation's clock). Not with the sensitivities on.
  void roll_back(double t0, const double* y0, double max_step, const std::string& reason);
  /// Back to the options' max_step after roll_back().
  void release_step_limit();

  /// As reset(), and integrates the sensitivities S(t) = ∂y(t)/∂y(t0) alongside, from
  /// S(t0) = I: the variational equations Ṡ = J(t, y) S with J from the Jacobian callback (or
  /// forward differences of the right-hand side where there is none), evaluated once per
  /// state CVODES asks at. `scales` (n, > 0): the typical size of each state, which weighs
  /// the sensitivities' error (∂y/∂y0_j to the state tolerances over scale_j). reset()
  /// switches the sensitivities off again.
  void reset_with_sensitivities(double t0, const double* y0, const double* scales);
  bool sensitivities_on() const;
  /// S at the time of the last advance_to: column-major n × n, S[i + n j] = ∂y_i/∂y0_j.
  /// Throws std::logic_error when the sensitivities are off.
  void sensitivities(double* s) const;

  /// Integrates to t_out (CV_NORMAL: interpolated at t_out) and writes y(t_out).
  /// Throws pg::SolverError with `describe(t)` of the failure time and CVODE's reason.
  void advance_to(double t_out, double* y);

  /// Current internal time (after advance_to: t_out).
  double time() const { return t_; }

  IntegratorStats stats() const;
  /// Steps taken so far (across restarts), without copying the restart list: allocation-free
  /// for the time loop.
  long steps() const;

  /// Called after every accepted internal step with its time and state (empty: none). With
  /// it set, advance_to() takes CVODE's steps one at a time (CV_ONE_STEP) and interpolates
  /// y(t_out) after the step that passes t_out; the step limits (max_steps, creep_steps) are
  /// counted the same way. A pg::SolverError it throws ends the integration, naming the
  /// step's time. The transient deformation's clock (docs/theory.md) advances here.
  std::function<void(double t, const double* y)> on_step;

  /// How failure times are named in messages ("t = 1.2e-3 s" by default; the pump
  /// simulation names the shaft angle).
  std::function<std::string(double t)> describe_time;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  double t_ = 0.0;
};

}  // namespace pg::dynamics
