// The CVODE wrapper on a stiff linear system with a known solution (docs/model.md §8).
#include "dynamics/stiff_integrator.hpp"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <limits>
#include <memory>

#include "core/error.hpp"

namespace dyn = pg::dynamics;

namespace {

// y' = A y, A = V Λ V⁻¹ with Λ = diag(−1, −1e4, −1e6) and a fixed orthogonal V: stiffness
// ratio 1e6, like the film's squeeze damping against the piston's stroke time scale.
struct StiffSystem {
  Eigen::Matrix3d a;
  Eigen::Matrix3d v;
  Eigen::Vector3d lambda{-1.0, -1e4, -1e6};
  StiffSystem() {
    const Eigen::Matrix3d m = (Eigen::Matrix3d() << 1, 2, 0, -1, 1, 1, 0.5, 0, 2).finished();
    v = Eigen::HouseholderQR<Eigen::Matrix3d>(m).householderQ();
    a = v * lambda.asDiagonal() * v.transpose();
  }
  Eigen::Vector3d exact(double t, const Eigen::Vector3d& y0) const {
    const Eigen::Vector3d e = (lambda * t).array().exp();
    return v * e.asDiagonal() * v.transpose() * y0;
  }
};

dyn::IntegratorOptions options(double rtol) {
  dyn::IntegratorOptions o;
  o.relative_tolerance = rtol;
  o.absolute_tolerance = {1e-12, 1e-12, 1e-12};
  return o;
}

}  // namespace

TEST(StiffIntegrator, StiffLinearSystemMatchesTheExactSolution) {
  const StiffSystem sys;
  const Eigen::Vector3d y0(1.0, -2.0, 0.5);
  for (bool analytic_jacobian : {true, false}) {
    SCOPED_TRACE(analytic_jacobian ? "analytic Jacobian" : "difference quotients");
    auto rhs = [&](double, const double* y, double* ydot) {
      Eigen::Map<Eigen::Vector3d> out(ydot);
      out = sys.a * Eigen::Map<const Eigen::Vector3d>(y);
    };
    dyn::StiffIntegrator::Jacobian jac;
    if (analytic_jacobian) {
      jac = [&](double, const double*, const double*, double* j) {
        Eigen::Map<Eigen::Matrix3d> out(j);
        out = sys.a;
      };
    }
    double err_coarse = 0, err_fine = 0;
    for (double rtol : {1e-6, 1e-9}) {
      dyn::StiffIntegrator integ(3, rhs, jac, options(rtol));
      integ.reset(0.0, y0.data());
      double worst = 0.0;
      Eigen::Vector3d y;
      for (double t : {1e-6, 1e-4, 1e-2, 0.5, 1.0, 3.0}) {
        integ.advance_to(t, y.data());
        const Eigen::Vector3d e = sys.exact(t, y0);
        worst = std::max(worst, (y - e).norm() / std::max(e.norm(), 1e-3));
      }
      (rtol > 1e-7 ? err_coarse : err_fine) = worst;
      const auto s = integ.stats();
      EXPECT_GT(s.steps, 0);
      EXPECT_GT(s.jacobian_evaluations, 0);
      // A stiff solver takes few steps: an explicit method would need ~1e6 · 3 / 2.
      EXPECT_LT(s.steps, 5000);
    }
    // Global error follows the tolerance: below 100 × rtol in this problem.
    EXPECT_LT(err_coarse, 1e-4);
    EXPECT_LT(err_fine, 1e-7);
    EXPECT_LT(err_fine, err_coarse);
  }
}

TEST(StiffIntegrator, FailuresAreErrorsThatNameTheTime) {
  auto bad = [](double t, const double*, double* ydot) { ydot[0] = t > 0.5 ? NAN : -1.0; };
  dyn::IntegratorOptions o;
  o.absolute_tolerance = {1e-10};
  dyn::StiffIntegrator integ(1, bad, {}, o);
  integ.describe_time = [](double t) { return "shaft angle " + std::to_string(t * 100) + " deg"; };
  const double y0 = 1.0;
  integ.reset(0.0, &y0);
  double y = 0;
  try {
    integ.advance_to(1.0, &y);
    FAIL() << "expected a SolverError";
  } catch (const pg::SolverError& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("integration failed at shaft angle 5"), std::string::npos) << msg;
    EXPECT_NE(msg.find("not finite"), std::string::npos) << msg;
  }
  // An exception thrown by the right-hand side reaches the caller unchanged.
  auto throwing = [](double, const double*, double*) {
    throw pg::InputError("film edge outside the piston");
  };
  dyn::StiffIntegrator integ2(1, throwing, {}, o);
  integ2.reset(0.0, &y0);
  EXPECT_THROW(integ2.advance_to(1.0, &y), pg::InputError);
  // Too few steps allowed: CVODE's CV_TOO_MUCH_WORK becomes a SolverError.
  o.max_steps = 3;
  auto stiff = [](double, const double* yy, double* ydot) { ydot[0] = -1e6 * (yy[0] - 1.0); };
  dyn::StiffIntegrator integ3(1, stiff, {}, o);
  const double zero = 0.0;
  integ3.reset(0.0, &zero);
  try {
    integ3.advance_to(10.0, &y);
    FAIL() << "expected a SolverError";
  } catch (const pg::SolverError& e) {
    EXPECT_NE(std::string(e.what()).find("CV_TOO_MUCH_WORK"), std::string::npos) << e.what();
  }
}

namespace {

// y' = −λ (y − sin t) + cos t − K sign(y − sin t) [the last term only for the first
// `bad_calls` evaluations at t ≥ 0.5], y(0) = 0: y = sin t either way. The sign term, like
// the kinks of the film loads in the pump model, leaves Newton's method nothing smooth to
// converge on, so CVODE's steps fail down to min_step (CV_CONV_FAILURE or CV_ERR_FAILURE).
struct KinkedProblem {
  static constexpr double kLambda = 1e3;
  static constexpr double kKink = 1e3;
  static constexpr int kBadCalls = 300;
  int bad_calls = kBadCalls;
  // The integrator at y(0) = 0, ready for advance_to.
  std::unique_ptr<dyn::StiffIntegrator> start(int max_restarts, long creep_steps = 0) {
    dyn::IntegratorOptions o;
    o.relative_tolerance = 1e-8;
    o.absolute_tolerance = {1e-10};
    o.min_step = 1e-6;
    o.max_restarts = max_restarts;
    o.creep_steps = creep_steps;
    auto integ = std::make_unique<dyn::StiffIntegrator>(
        1,
        [this](double t, const double* y, double* f) {
          const double d = y[0] - std::sin(t);
          f[0] = -kLambda * d + std::cos(t);
          if (t >= 0.5 && bad_calls > 0) {
            --bad_calls;
            f[0] -= kKink * (d > 0 ? 1.0 : (d < 0 ? -1.0 : 0.0));
          }
        },
        [](double, const double*, const double*, double* j) { j[0] = -kLambda; }, o);
    const double y0[1] = {0.0};
    integ->reset(0.0, y0);
    return integ;
  }
};

}  // namespace

TEST(StiffIntegrator, RestartsAfterAFailedStepAndKeepsTheSolutionAndCounters) {
  // Without restarts the failure is final and names CVODE's reason.
  {
    KinkedProblem p;
    auto integ = p.start(0);
    double y[1];
    try {
      integ->advance_to(1.0, y);
      FAIL() << "expected a failed step";
    } catch (const pg::SolverError& e) {
      const std::string what = e.what();
      EXPECT_TRUE(what.find("CV_CONV_FAILURE") != std::string::npos ||
                  what.find("CV_ERR_FAILURE") != std::string::npos)
          << what;
    }
  }
  // With restarts the integrator reinitialises at the last reached state and goes on; once
  // the kink is gone it reaches t = 1 on the exact solution.
  KinkedProblem p;
  auto integ = p.start(10000);
  double y[1];
  integ->advance_to(1.0, y);
  EXPECT_EQ(p.bad_calls, 0);
  const auto s = integ->stats();
  ASSERT_FALSE(s.restarts.empty());
  for (const auto& r : s.restarts) {
    EXPECT_GE(r.time, 0.5 - 1e-3);  // failures start where the kink does (to a step)
    EXPECT_LE(r.time, 1.0);
    EXPECT_TRUE(r.reason == "CV_CONV_FAILURE" || r.reason == "CV_ERR_FAILURE") << r.reason;
  }
  // rtol 1e-8 on a solution of size ~0.8, and the kink pulls towards it: 1e-6 absolute.
  EXPECT_NEAR(y[0], std::sin(1.0), 1e-6);
  // Counters accumulate across reinitialisations (CVodeReInit zeroes CVODE's own): every
  // restart follows at least one failed step.
  EXPECT_GE(s.nonlinear_failures + s.error_test_failures, static_cast<long>(s.restarts.size()));
  EXPECT_GT(s.steps, 10);
  std::printf("%zu restarts, %ld steps, %ld corrector and %ld error-test failures\n",
              s.restarts.size(), s.steps, s.nonlinear_failures, s.error_test_failures);
}

namespace {
// The message of the SolverError that advance_to(1.0) ends with; a test failure, and "", if
// it returns.
std::string failure_to_one(dyn::StiffIntegrator& integ) {
  double y[1];
  try {
    integ.advance_to(1.0, y);
  } catch (const pg::SolverError& e) {
    return e.what();
  }
  ADD_FAILURE() << "expected a failure";
  return "";
}
}  // namespace

// A right-hand side that fails recoverably (as a coupled film solve that does not converge
// at a trial state) at every evaluation beyond the last reached state once a step has
// crossed t = 0.5, so that no smaller step escapes it: CVODE retries at smaller steps and,
// after ten failures in a row, gives up with CV_REPTD_RHSFUNC_ERR (the EHD baseline's
// dynamic run at 57°, docs/results-ehd.md). Like a failed corrector, that is restarted
// from the last reached state (whose evaluation, the restart's first, ends the failures
// here); without restarts it is final and names the failed evaluation.
TEST(StiffIntegrator, RepeatedRecoverableFailuresAreRestartedFromTheLastReachedState) {
  for (const int max_restarts : {0, 10}) {
    double t_ok = 0.0;  // the latest time of a successful evaluation
    double barrier = std::numeric_limits<double>::infinity();
    bool done = false;  // the failures are over
    int failures = 0;
    dyn::IntegratorOptions o;
    o.relative_tolerance = 1e-8;
    o.absolute_tolerance = {1e-10};
    o.max_restarts = max_restarts;
    dyn::StiffIntegrator integ(
        1,
        [&](double t, const double* y, double* f) {
          if (!done && t > 0.5 && barrier > t_ok) barrier = t_ok;
          if (!done && t > barrier) {
            ++failures;
            throw pg::RecoverableSolverError("the film solve did not converge");
          }
          if (t <= barrier && failures > 0) done = true;  // the restart's first evaluation
          t_ok = std::max(t_ok, t);
          f[0] = -y[0];
        },
        [](double, const double*, const double*, double* j) { j[0] = -1.0; }, o);
    const double y0[1] = {1.0};
    integ.reset(0.0, y0);
    double y[1];
    if (max_restarts == 0) {
      const std::string what = failure_to_one(integ);
      EXPECT_NE(what.find("CV_REPTD_RHSFUNC_ERR"), std::string::npos) << what;
      EXPECT_NE(what.find("the film solve did not converge"), std::string::npos) << what;
      continue;
    }
    integ.advance_to(1.0, y);
    EXPECT_TRUE(done);
    const auto s = integ.stats();
    ASSERT_EQ(s.restarts.size(), 1u);
    EXPECT_EQ(s.restarts[0].reason, "CV_REPTD_RHSFUNC_ERR");
    EXPECT_EQ(s.restarts[0].time, barrier);  // the last reached state
    // rtol 1e-8 on e^−t, restarted once at order 1: 1e-7 absolute.
    EXPECT_NEAR(y[0], std::exp(-1.0), 1e-7);
  }
}

// As above, but every evaluation fails once one beyond t = 0.5 has, the last reached state's
// too (the EHD cylinder-length study's α_L = 0 and 0.25 designs, docs/results-ehd.md): the
// restart's first evaluation fails, which CVODE cannot retry (CV_FIRST_RHSFUNC_ERR), and
// the message says that it was the state the integrator restarted at.
TEST(StiffIntegrator, AFailedFirstEvaluationAfterARestartIsFinalAndSaysSo) {
  bool failing = false;
  dyn::IntegratorOptions o;
  o.relative_tolerance = 1e-8;
  o.absolute_tolerance = {1e-10};
  o.max_restarts = 10;
  dyn::StiffIntegrator integ(
      1,
      [&](double t, const double* y, double* f) {
        failing = failing || t > 0.5;
        if (failing) throw pg::RecoverableSolverError("the film solve stalled");
        f[0] = -y[0];
      },
      [](double, const double*, const double*, double* j) { j[0] = -1.0; }, o);
  const double y0[1] = {1.0};
  integ.reset(0.0, y0);
  const std::string what = failure_to_one(integ);
  EXPECT_NE(what.find("CV_FIRST_RHSFUNC_ERR"), std::string::npos) << what;
  EXPECT_NE(what.find("the first evaluation after the restart"), std::string::npos) << what;
  EXPECT_NE(what.find("the film solve stalled"), std::string::npos) << what;
  const auto s = integ.stats();
  ASSERT_EQ(s.restarts.size(), 1u);
  EXPECT_EQ(s.restarts[0].reason, "CV_REPTD_RHSFUNC_ERR");
  // A failed first evaluation after reset() (a periodic method's next revolution) is not the
  // restart's, though the run has restarted before.
  integ.reset(0.75, y0);
  const std::string after_reset = failure_to_one(integ);
  EXPECT_NE(after_reset.find("CV_FIRST_RHSFUNC_ERR"), std::string::npos) << after_reset;
  EXPECT_EQ(after_reset.find("after the restart"), std::string::npos) << after_reset;
}

namespace {
// y' = −λ (y − sin t) + cos t, y(0) = 0: y = sin t. At rtol 1e-10 one advance over [0, 1]
// takes far more than 20 steps, so with a creep limit of 20 every call "creeps".
constexpr double kCreepLambda = 1e3;
std::unique_ptr<dyn::StiffIntegrator> creeping_integrator() {
  dyn::IntegratorOptions o;
  o.relative_tolerance = 1e-10;
  o.absolute_tolerance = {1e-12};
  o.max_restarts = 3;
  o.creep_steps = 20;
  return std::make_unique<dyn::StiffIntegrator>(
      1,
      [](double t, const double* y, double* f) {
        f[0] = -kCreepLambda * (y[0] - std::sin(t)) + std::cos(t);
      },
      [](double, const double*, const double*, double* j) { j[0] = -kCreepLambda; }, o);
}
}  // namespace

TEST(StiffIntegrator, CreepingIsRestartedAndThenToleratedOnceRestartsAreUsedUp) {
  // The first three creeping calls are restarts (reason named), then the limit is dropped
  // and the integration finishes on the exact solution instead of failing.
  auto owned = creeping_integrator();
  dyn::StiffIntegrator& integ = *owned;
  const double y0[1] = {0.0};
  integ.reset(0.0, y0);
  double y[1];
  ASSERT_NO_THROW(integ.advance_to(1.0, y));
  const auto s = integ.stats();
  ASSERT_EQ(s.restarts.size(), 3u);
  for (const auto& r : s.restarts) {
    EXPECT_NE(r.reason.find("creeping (20 steps"), std::string::npos) << r.reason;
    EXPECT_GT(r.time, 0.0);
    EXPECT_LT(r.time, 1.0);
  }
  EXPECT_GT(s.steps, 60);             // more than the three creep limits: it went on after them
  EXPECT_EQ(integ.steps(), s.steps);  // the time loop's counter, accumulated over restarts
  // rtol 1e-10 on a solution of size ~0.8, restarted three times at order 1: 1e-8 absolute.
  EXPECT_NEAR(y[0], std::sin(1.0), 1e-8);
}

TEST(StiffIntegrator, CreepRestartsLeaveTheFailureRestartsTheirOwnBudget) {
  // The kinked problem with a creep limit so low that the restarts it causes exceed
  // max_restarts on their own: the failed steps at the kink must still be restarted.
  KinkedProblem p;
  auto integ = p.start(/*max_restarts=*/200, /*creep_steps=*/3);
  double y[1];
  ASSERT_NO_THROW(integ->advance_to(1.0, y));
  int creep = 0;
  int failed = 0;
  for (const auto& r : integ->stats().restarts) (r.reason.find("creeping") == 0 ? creep : failed)++;
  EXPECT_EQ(creep, 200);  // the creep budget, used up
  EXPECT_GT(failed, 0);   // failed steps were still restarted after it
  EXPECT_NEAR(y[0], std::sin(1.0), 1e-6);
  std::printf("%d creep and %d failure restarts\n", creep, failed);
}

// on_step (the transient deformation's clock, docs/theory.md): CVODE's steps one at a time.
// The solution at the output times is the one CV_NORMAL gives (the same steps, the same
// interpolation: to round-off, 1e−12 relative), the callback sees every accepted step once,
// in increasing time, with the state CVODE accepted (on the exact solution to the
// tolerance), and the steps it counts are the integrator's.
TEST(StiffIntegrator, OnStepSeesEveryAcceptedStepAndLeavesTheSolutionAsItIs) {
  const StiffSystem sys;
  const Eigen::Vector3d y0(1.0, -2.0, 0.5);
  auto rhs = [&](double, const double* y, double* ydot) {
    Eigen::Map<Eigen::Vector3d> out(ydot);
    out = sys.a * Eigen::Map<const Eigen::Vector3d>(y);
  };
  auto jac = [&](double, const double*, const double*, double* j) {
    Eigen::Map<Eigen::Matrix3d> out(j);
    out = sys.a;
  };
  dyn::StiffIntegrator plain(3, rhs, jac, options(1e-8));
  dyn::StiffIntegrator stepped(3, rhs, jac, options(1e-8));
  long calls = 0;
  double last_t = 0.0;
  double worst_step_error = 0.0;
  stepped.on_step = [&](double t, const double* y) {
    ++calls;
    EXPECT_GT(t, last_t);
    last_t = t;
    const Eigen::Vector3d e = sys.exact(t, y0);
    worst_step_error =
        std::max(worst_step_error,
                 (Eigen::Map<const Eigen::Vector3d>(y) - e).norm() / std::max(e.norm(), 1e-3));
  };
  plain.reset(0.0, y0.data());
  stepped.reset(0.0, y0.data());
  Eigen::Vector3d ya, yb;
  for (double t : {1e-6, 1e-4, 1e-2, 0.5, 1.0, 3.0}) {
    plain.advance_to(t, ya.data());
    stepped.advance_to(t, yb.data());
    EXPECT_LE((ya - yb).norm(), 1e-12 * std::max(ya.norm(), 1e-3)) << t;
  }
  EXPECT_EQ(calls, stepped.steps());
  EXPECT_EQ(plain.steps(), stepped.steps());
  EXPECT_GE(last_t, 3.0);  // the step that passed the last output time
  EXPECT_LT(worst_step_error, 1e-5);
}

TEST(StiffIntegrator, OnStepKeepsTheStepLimitsAndNamesAFailureAtTheAcceptedStep) {
  // The creeping problem with on_step: the step limit is counted per call as CVODE counts
  // it (three creep restarts, then the exact solution).
  {
    auto integ = creeping_integrator();
    integ->on_step = [](double, const double*) {};
    const double y0[1] = {0.0};
    integ->reset(0.0, y0);
    double y[1];
    ASSERT_NO_THROW(integ->advance_to(1.0, y));
    ASSERT_EQ(integ->stats().restarts.size(), 3u);
    EXPECT_NE(integ->stats().restarts[0].reason.find("creeping (20 steps"), std::string::npos);
    EXPECT_NEAR(y[0], std::sin(1.0), 1e-8);
  }
  {
    // A pg::SolverError from the callback ends the integration, naming the step's time.
    auto integ = creeping_integrator();
    integ->on_step = [](double t, const double*) {
      if (t > 0.25) throw pg::SolverError("film failed");
    };
    const double y0[1] = {0.0};
    integ->reset(0.0, y0);
    double y[1];
    try {
      integ->advance_to(1.0, y);
      FAIL() << "no error";
    } catch (const pg::SolverError& e) {
      const std::string what = e.what();
      EXPECT_NE(what.find("at the accepted step: film failed"), std::string::npos) << what;
      EXPECT_NE(what.find("t = 2."), std::string::npos) << what;  // t just past 0.25
    }
  }
}
