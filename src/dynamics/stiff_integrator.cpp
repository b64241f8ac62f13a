#include "dynamics/stiff_integrator.hpp"

#include <cvodes/cvodes.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <exception>
#include <limits>
#include <stdexcept>
#include <vector>

#include <fmt/format.h>

#include "core/error.hpp"

namespace pg::dynamics {

namespace {
// A CVodeGet* call that fails (a null or uninitialised solver) is a programming error; it is
// reported instead of leaving a counter at whatever it held.
void check_get(int flag, const char* call) {
  if (flag != CV_SUCCESS) {
    throw SolverError(fmt::format("integrator statistics: {} failed (flag {})", call, flag));
  }
}
}  // namespace

struct StiffIntegrator::Impl {
  int n = 0;
  Rhs rhs;
  Jacobian jacobian;
  SUNContext ctx = nullptr;
  N_Vector y = nullptr;
  N_Vector atol = nullptr;
  SUNMatrix a = nullptr;
  SUNLinearSolver ls = nullptr;
  void* cvode = nullptr;
  std::exception_ptr pending;  // exception thrown inside a callback
  std::string last_message;    // CVODE's last error message
  long user_jacobians = 0;
  bool non_finite = false;
  std::string recoverable_message;  // the last recoverable failure of a callback
  int max_restarts = 0;
  double max_step = 0.0;  // the options' [s]; 0: unbounded
  long max_steps = 0;     // per CVode call
  long creep_steps = 0;   // per CVode call while restarts remain; 0: no creep limit
  int creep_restarts = 0;
  int failure_restarts = 0;
  // Counters up to the last reinitialisation (CVodeReInit zeroes CVODE's), and the restarts.
  IntegratorStats accumulated;

  // Forward sensitivities to the initial state (reset_with_sensitivities).
  N_Vector* ys = nullptr;     // n vectors: column j is ∂y/∂y0_j
  N_Vector* atols = nullptr;  // their absolute tolerances
  double relative_tolerance = 0.0;
  bool sensitivity_error_control = true;
  bool sens_initialised = false;
  bool sens_on = false;
  std::vector<double> scales;      // typical state sizes (difference steps, error weights)
  std::vector<double> sens_jac;    // J at (sens_t, sens_y), column-major
  std::vector<double> sens_y;      // the state J was evaluated at
  std::vector<double> fd_y, fd_f;  // forward-difference scratch (no Jacobian callback)
  double sens_t = 0.0;
  bool sens_jac_valid = false;
  long sensitivity_jacobians = 0;

  // J(t, y) for the variational equations: the cached one where (t, y) is where it was last
  // evaluated (the staggered corrector asks several times at one state).
  void sensitivity_jacobian(double t, const double* state, const double* fy) {
    if (sens_jac_valid && t == sens_t && std::equal(state, state + n, sens_y.begin())) return;
    if (jacobian) {
      jacobian(t, state, fy, sens_jac.data());
    } else {
      const double root_eps = std::sqrt(std::numeric_limits<double>::epsilon());
      std::copy(state, state + n, fd_y.begin());
      const auto un = static_cast<std::size_t>(n);
      for (int j = 0; j < n; ++j) {
        const auto uj = static_cast<std::size_t>(j);
        const double h = root_eps * std::max(std::abs(state[j]), scales[uj]);
        fd_y[uj] = state[j] + h;
        rhs(t, fd_y.data(), fd_f.data());
        fd_y[uj] = state[j];
        for (int i = 0; i < n; ++i) {
          sens_jac[static_cast<std::size_t>(i) + un * uj] =
              (fd_f[static_cast<std::size_t>(i)] - fy[i]) / h;
        }
      }
    }
    std::copy(state, state + n, sens_y.begin());
    sens_t = t;
    sens_jac_valid = true;
    ++sensitivity_jacobians;
  }

  static int sensitivity_callback(int ns, sunrealtype t, N_Vector state, N_Vector ydot,
                                  N_Vector* sens, N_Vector* ysdot, void* data, N_Vector, N_Vector) {
    auto* self = static_cast<Impl*>(data);
    try {
      self->sensitivity_jacobian(t, N_VGetArrayPointer(state), N_VGetArrayPointer(ydot));
      const int n = self->n;
      for (int k = 0; k < ns; ++k) {
        const double* s = N_VGetArrayPointer(sens[k]);
        double* d = N_VGetArrayPointer(ysdot[k]);
        for (int i = 0; i < n; ++i) d[i] = 0.0;
        for (int j = 0; j < n; ++j) {
          const double sj = s[j];
          if (sj == 0.0) continue;
          const double* col = self->sens_jac.data() + static_cast<std::ptrdiff_t>(n) * j;
          for (int i = 0; i < n; ++i) d[i] += col[i] * sj;
        }
        for (int i = 0; i < n; ++i) {
          if (!std::isfinite(d[i])) {
            self->non_finite = true;
            return 1;
          }
        }
      }
      return 0;
    } catch (const RecoverableSolverError& e) {
      self->recoverable_message = e.what();
      return 1;
    } catch (...) {
      self->pending = std::current_exception();
      return -1;
    }
  }

  // CVODE's counters since the last (re)initialisation.
  IntegratorStats counters() const {
    IntegratorStats s;
    long v = 0;
    check_get(CVodeGetNumSteps(cvode, &s.steps), "CVodeGetNumSteps");
    check_get(CVodeGetNumRhsEvals(cvode, &s.rhs_evaluations), "CVodeGetNumRhsEvals");
    check_get(CVodeGetNumJacEvals(cvode, &v), "CVodeGetNumJacEvals");
    s.jacobian_evaluations = v;
    check_get(CVodeGetNumLinRhsEvals(cvode, &s.rhs_for_jacobian), "CVodeGetNumLinRhsEvals");
    check_get(CVodeGetNumLinSolvSetups(cvode, &s.linear_setups), "CVodeGetNumLinSolvSetups");
    check_get(CVodeGetNumErrTestFails(cvode, &s.error_test_failures), "CVodeGetNumErrTestFails");
    check_get(CVodeGetNumNonlinSolvIters(cvode, &s.nonlinear_iterations),
              "CVodeGetNumNonlinSolvIters");
    check_get(CVodeGetNumNonlinSolvConvFails(cvode, &s.nonlinear_failures),
              "CVodeGetNumNonlinSolvConvFails");
    check_get(CVodeGetLastOrder(cvode, &s.last_order), "CVodeGetLastOrder");
    check_get(CVodeGetLastStep(cvode, &s.last_step), "CVodeGetLastStep");
    return s;
  }
  // Adds CVODE's counters since the last (re)initialisation to `to`; the last order and
  // step are the current ones.
  void add_counters(IntegratorStats& to) const {
    const IntegratorStats c = counters();
    to.steps += c.steps;
    to.rhs_evaluations += c.rhs_evaluations;
    to.jacobian_evaluations += c.jacobian_evaluations;
    to.rhs_for_jacobian += c.rhs_for_jacobian;
    to.linear_setups += c.linear_setups;
    to.error_test_failures += c.error_test_failures;
    to.nonlinear_iterations += c.nonlinear_iterations;
    to.nonlinear_failures += c.nonlinear_failures;
    to.last_order = c.last_order;
    to.last_step = c.last_step;
  }

  ~Impl() {
    if (ys) N_VDestroyVectorArray(ys, n);
    if (atols) N_VDestroyVectorArray(atols, n);
    if (cvode) CVodeFree(&cvode);
    if (ls) SUNLinSolFree(ls);
    if (a) SUNMatDestroy(a);
    if (atol) N_VDestroy(atol);
    if (y) N_VDestroy(y);
    if (ctx) SUNContext_Free(&ctx);
  }

  static int rhs_callback(sunrealtype t, N_Vector y, N_Vector ydot, void* data) {
    auto* self = static_cast<Impl*>(data);
    try {
      self->rhs(t, N_VGetArrayPointer(y), N_VGetArrayPointer(ydot));
      const double* d = N_VGetArrayPointer(ydot);
      for (int i = 0; i < self->n; ++i) {
        if (!std::isfinite(d[i])) {
          self->non_finite = true;
          return 1;  // recoverable: CVODE retries with a smaller step
        }
      }
      return 0;
    } catch (const RecoverableSolverError& e) {
      self->recoverable_message = e.what();
      return 1;  // recoverable: CVODE retries with a smaller step
    } catch (...) {
      self->pending = std::current_exception();
      return -1;
    }
  }

  static int jac_callback(sunrealtype t, N_Vector y, N_Vector fy, SUNMatrix jac, void* data,
                          N_Vector, N_Vector, N_Vector) {
    auto* self = static_cast<Impl*>(data);
    try {
      self->jacobian(t, N_VGetArrayPointer(y), N_VGetArrayPointer(fy), SUNDenseMatrix_Data(jac));
      ++self->user_jacobians;
      return 0;
    } catch (const RecoverableSolverError& e) {
      self->recoverable_message = e.what();
      return 1;
    } catch (...) {
      self->pending = std::current_exception();
      return -1;
    }
  }

  static void error_handler(int, const char* module, const char* function, char* msg, void* data) {
    auto* self = static_cast<Impl*>(data);
    self->last_message = fmt::format("{} ({}: {})", msg, module, function);
  }
};

namespace {
// CVodeGetReturnFlagName returns a malloc'd string that the caller frees.
std::string flag_name(int flag) {
  char* name = CVodeGetReturnFlagName(flag);
  std::string out = name ? name : fmt::format("flag {}", flag);
  std::free(name);
  return out;
}

void check(int flag, const char* call) {
  if (flag < 0) {
    throw SolverError(fmt::format("integrator set-up: {} failed with {}", call, flag_name(flag)));
  }
}
}  // namespace

StiffIntegrator::StiffIntegrator(int size, Rhs rhs, Jacobian jacobian,
                                 const IntegratorOptions& options)
    : impl_(std::make_unique<Impl>()) {
  describe_time = [](double t) { return fmt::format("t = {:.6e} s", t); };
  Impl& m = *impl_;
  m.n = size;
  m.rhs = std::move(rhs);
  m.jacobian = std::move(jacobian);
  if (static_cast<int>(options.absolute_tolerance.size()) != size) {
    throw SolverError(fmt::format("integrator set-up: {} absolute tolerances for {} states",
                                  options.absolute_tolerance.size(), size));
  }
  check(SUNContext_Create(nullptr, &m.ctx), "SUNContext_Create");
  m.y = N_VNew_Serial(size, m.ctx);
  m.atol = N_VNew_Serial(size, m.ctx);
  if (!m.y || !m.atol) throw SolverError("integrator set-up: cannot allocate vectors");
  for (int i = 0; i < size; ++i) {
    N_VGetArrayPointer(m.atol)[i] = options.absolute_tolerance[static_cast<std::size_t>(i)];
    N_VGetArrayPointer(m.y)[i] = 0.0;
  }
  m.cvode = CVodeCreate(CV_BDF, m.ctx);
  if (!m.cvode) throw SolverError("integrator set-up: CVodeCreate failed");
  check(CVodeSetErrHandlerFn(m.cvode, &Impl::error_handler, &m), "CVodeSetErrHandlerFn");
  check(CVodeInit(m.cvode, &Impl::rhs_callback, 0.0, m.y), "CVodeInit");
  check(CVodeSetUserData(m.cvode, &m), "CVodeSetUserData");
  check(CVodeSVtolerances(m.cvode, options.relative_tolerance, m.atol), "CVodeSVtolerances");
  m.a = SUNDenseMatrix(size, size, m.ctx);
  m.ls = SUNLinSol_Dense(m.y, m.a, m.ctx);
  if (!m.a || !m.ls) throw SolverError("integrator set-up: cannot create the dense linear solver");
  check(CVodeSetLinearSolver(m.cvode, m.ls, m.a), "CVodeSetLinearSolver");
  if (m.jacobian) check(CVodeSetJacFn(m.cvode, &Impl::jac_callback), "CVodeSetJacFn");
  check(CVodeSetMaxOrd(m.cvode, options.max_order), "CVodeSetMaxOrd");
  m.max_steps = options.max_steps;
  m.creep_steps =
      options.creep_steps > 0 && options.creep_steps < options.max_steps ? options.creep_steps : 0;
  check(CVodeSetMaxNumSteps(m.cvode, m.creep_steps > 0 ? m.creep_steps : m.max_steps),
        "CVodeSetMaxNumSteps");
  if (options.min_step > 0) check(CVodeSetMinStep(m.cvode, options.min_step), "CVodeSetMinStep");
  if (options.max_step > 0) check(CVodeSetMaxStep(m.cvode, options.max_step), "CVodeSetMaxStep");
  m.max_restarts = options.max_restarts;
  m.max_step = options.max_step;
  m.relative_tolerance = options.relative_tolerance;
  m.sensitivity_error_control = options.sensitivity_error_control;
}

StiffIntegrator::~StiffIntegrator() = default;

void StiffIntegrator::reset(double t0, const double* y0) {
  Impl& m = *impl_;
  for (int i = 0; i < m.n; ++i) N_VGetArrayPointer(m.y)[i] = y0[i];
  m.add_counters(m.accumulated);  // CVodeReInit zeroes CVODE's counters
  check(CVodeReInit(m.cvode, t0, m.y), "CVodeReInit");
  if (m.sens_on) check(CVodeSensToggleOff(m.cvode), "CVodeSensToggleOff");
  m.sens_on = false;
  t_ = t0;
}

void StiffIntegrator::roll_back(double t0, const double* y0, double max_step,
                                const std::string& reason) {
  Impl& m = *impl_;
  if (m.sens_on) throw std::logic_error("StiffIntegrator::roll_back: not with the sensitivities");
  if (!(max_step > 0.0)) throw std::logic_error("StiffIntegrator::roll_back: max_step <= 0");
  reset(t0, y0);
  const double cap = m.max_step > 0.0 ? std::min(m.max_step, max_step) : max_step;
  check(CVodeSetMaxStep(m.cvode, cap), "CVodeSetMaxStep");
  m.accumulated.restarts.push_back({t0, reason});
  m.last_message.clear();
  m.non_finite = false;
  m.recoverable_message.clear();
}

void StiffIntegrator::release_step_limit() {
  // CVODE's "unbounded" is a maximum step of 0.
  check(CVodeSetMaxStep(impl_->cvode, impl_->max_step), "CVodeSetMaxStep");
}

void StiffIntegrator::reset_with_sensitivities(double t0, const double* y0, const double* scales) {
  reset(t0, y0);
  Impl& m = *impl_;
  const int n = m.n;
  const auto un = static_cast<std::size_t>(n);
  if (!m.ys) {
    m.ys = N_VCloneVectorArray(n, m.y);
    m.atols = N_VCloneVectorArray(n, m.y);
    if (!m.ys || !m.atols) throw SolverError("integrator set-up: cannot allocate sensitivities");
    m.scales.assign(un, 1.0);
    m.sens_jac.assign(un * un, 0.0);
    m.sens_y.assign(un, 0.0);
    m.fd_y.assign(un, 0.0);
    m.fd_f.assign(un, 0.0);
  }
  for (int j = 0; j < n; ++j) {
    if (!(scales[j] > 0.0) || !std::isfinite(scales[j])) {
      throw SolverError(
          fmt::format("integrator set-up: sensitivity scale {} of state {} is not "
                      "positive",
                      scales[j], j));
    }
    m.scales[static_cast<std::size_t>(j)] = scales[j];
  }
  const double* atol = N_VGetArrayPointer(m.atol);
  for (int j = 0; j < n; ++j) {
    double* s = N_VGetArrayPointer(m.ys[j]);
    double* a = N_VGetArrayPointer(m.atols[j]);
    for (int i = 0; i < n; ++i) {
      s[i] = i == j ? 1.0 : 0.0;
      a[i] = atol[i] / scales[j];
    }
  }
  m.sens_jac_valid = false;
  if (!m.sens_initialised) {
    check(CVodeSensInit(m.cvode, n, CV_STAGGERED, &Impl::sensitivity_callback, m.ys),
          "CVodeSensInit");
    m.sens_initialised = true;
  } else {
    check(CVodeSensReInit(m.cvode, CV_STAGGERED, m.ys), "CVodeSensReInit");
  }
  check(CVodeSensSVtolerances(m.cvode, m.relative_tolerance, m.atols), "CVodeSensSVtolerances");
  check(CVodeSetSensErrCon(m.cvode, m.sensitivity_error_control ? SUNTRUE : SUNFALSE),
        "CVodeSetSensErrCon");
  m.sens_on = true;
}

bool StiffIntegrator::sensitivities_on() const { return impl_->sens_on; }

void StiffIntegrator::sensitivities(double* s) const {
  const Impl& m = *impl_;
  if (!m.sens_on) throw std::logic_error("StiffIntegrator::sensitivities: they are off");
  for (int j = 0; j < m.n; ++j) {
    const double* col = N_VGetArrayPointer(m.ys[j]);
    std::copy(col, col + m.n, s + static_cast<std::ptrdiff_t>(m.n) * j);
  }
}

void StiffIntegrator::advance_to(double t_out, double* y) {
  Impl& m = *impl_;
  m.pending = nullptr;
  m.non_finite = false;
  m.recoverable_message.clear();
  sunrealtype t_reached = t_;
  // With on_step: CVODE's steps one by one up to the one that passes t_out, then y(t_out)
  // by its interpolation (what CV_NORMAL does inside CVode). Returns CVODE's flag, or
  // CV_TOO_MUCH_WORK after the step limit of one call.
  const auto by_steps = [&]() -> int {
    sunrealtype t_cur = 0.0;
    check_get(CVodeGetCurrentTime(m.cvode, &t_cur), "CVodeGetCurrentTime");
    const long limit = m.creep_steps > 0 ? m.creep_steps : m.max_steps;
    long taken = 0;
    while (t_cur < t_out) {
      if (taken >= limit) {
        m.last_message = fmt::format("{} steps taken before reaching t_out", limit);
        return CV_TOO_MUCH_WORK;
      }
      const int flag = CVode(m.cvode, t_out, m.y, &t_cur, CV_ONE_STEP);
      if (flag < 0 || m.pending) return flag;
      ++taken;
      try {
        on_step(t_cur, N_VGetArrayPointer(m.y));
      } catch (const SolverError& e) {  // pg::Interrupted is not one: it passes as it is
        throw SolverError(fmt::format("integration failed at {}: at the accepted step: {}",
                                      describe_time(t_cur), e.what()));
      }
    }
    check(CVodeGetDky(m.cvode, t_out, 0, m.y), "CVodeGetDky");
    t_reached = t_out;
    return CV_SUCCESS;
  };
  for (;;) {
    const int flag = on_step ? by_steps() : CVode(m.cvode, t_out, m.y, &t_reached, CV_NORMAL);
    if (m.pending) std::rethrow_exception(m.pending);
    if (flag >= 0) break;
    sunrealtype t_fail = t_reached;
    check_get(CVodeGetCurrentTime(m.cvode, &t_fail), "CVodeGetCurrentTime");
    std::string reason = flag_name(flag);
    if (!m.last_message.empty()) reason += ": " + m.last_message;
    if (m.non_finite) reason += " (the right-hand side was not finite)";
    if (flag == CV_FIRST_RHSFUNC_ERR && !m.accumulated.restarts.empty() &&
        m.accumulated.restarts.back().time == t_fail) {
      // CVODE can shorten a step after a failed evaluation, not its first one after a
      // restart (here, not after a reset()): the state there is the last reached one itself.
      reason +=
          " (the first evaluation after the restart at the last reached state, which no "
          "shorter step avoids)";
    }
    if (!m.recoverable_message.empty()) {
      reason += "; last failed evaluation: " + m.recoverable_message;
    }
    // Creep restarts and failure restarts have a budget of max_restarts each, so that
    // creeping early in a run cannot use up the restarts a later failed step needs.
    const bool creeping = flag == CV_TOO_MUCH_WORK && m.creep_steps > 0;
    const int restarts = creeping ? m.creep_restarts : m.failure_restarts;
    if (creeping && restarts >= m.max_restarts) {
      // No restart left: from here on the step limit is max_steps per call, as without a
      // creep limit.
      check(CVodeSetMaxNumSteps(m.cvode, m.max_steps), "CVodeSetMaxNumSteps");
      m.creep_steps = 0;
      m.last_message.clear();
      continue;
    }
    const bool restartable = flag == CV_CONV_FAILURE || flag == CV_ERR_FAILURE ||
                             flag == CV_REPTD_RHSFUNC_ERR || creeping;
    if (!restartable || restarts >= m.max_restarts) {
      if (restartable && m.max_restarts > 0) {
        reason += fmt::format(" (after {} restart(s), the allowed maximum)", restarts);
      }
      throw SolverError(fmt::format("integration failed at {}: {}", describe_time(t_fail), reason));
    }
    // Restart from the last reached state: CVODE keeps y(t_cur) in its history array.
    check(CVodeGetDky(m.cvode, t_fail, 0, m.y), "CVodeGetDky");
    if (m.sens_on) check(CVodeGetSensDky(m.cvode, t_fail, 0, m.ys), "CVodeGetSensDky");
    m.add_counters(m.accumulated);
    check(CVodeReInit(m.cvode, t_fail, m.y), "CVodeReInit");
    if (m.sens_on) {
      check(CVodeSensReInit(m.cvode, CV_STAGGERED, m.ys), "CVodeSensReInit");
      m.sens_jac_valid = false;
    }
    ++(creeping ? m.creep_restarts : m.failure_restarts);
    m.accumulated.restarts.push_back(
        {t_fail, creeping
                     ? fmt::format("creeping ({} steps within one output interval)", m.creep_steps)
                     : flag_name(flag)});
    m.last_message.clear();
    m.non_finite = false;
  }
  t_ = t_reached;
  for (int i = 0; i < m.n; ++i) y[i] = N_VGetArrayPointer(m.y)[i];
  if (m.sens_on) {
    if (on_step) {
      check(CVodeGetSensDky(m.cvode, t_out, 0, m.ys), "CVodeGetSensDky");
    } else {
      sunrealtype t_sens = t_reached;
      check(CVodeGetSens(m.cvode, &t_sens, m.ys), "CVodeGetSens");
    }
  }
}

long StiffIntegrator::steps() const {
  long n = 0;
  check_get(CVodeGetNumSteps(impl_->cvode, &n), "CVodeGetNumSteps");
  return impl_->accumulated.steps + n;
}

IntegratorStats StiffIntegrator::stats() const {
  IntegratorStats s = impl_->accumulated;
  impl_->add_counters(s);
  s.sensitivity_jacobians = impl_->sensitivity_jacobians;
  return s;
}

}  // namespace pg::dynamics
