// Periodic orbits and Floquet multipliers on systems with known answers (docs/verification.md
// "Periodic orbits"): a periodically forced damped oscillator (multipliers exp(λT), orbit in
// closed form), a damped Mathieu equation inside and outside its first instability tongue,
// and the van der Pol limit cycle (one multiplier 1, the other exp ∮ div f). The references
// of the last two are a fixed-step RK4 integration of the state and of the trace of the
// Jacobian, independent of CVODES and of the sensitivity machinery.
#include "dynamics/periodic_orbit.hpp"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <complex>
#include <cstdio>
#include <functional>
#include <numbers>
#include <vector>

#include "dynamics/stiff_integrator.hpp"

namespace dyn = pg::dynamics;
using pg::io::PeriodicMethod;

namespace {

constexpr double kPi = std::numbers::pi;

// Tolerances. The issue asks for multipliers to 1e-6 and the orbit to the integrator
// tolerance: CVODES runs at rtol 1e-10, atol 1e-12 × scale; over one period the global
// error stays below ~1e-8 of the state, which is the orbit tolerance below.
constexpr double kMultiplierTolerance = 1e-6;
constexpr double kOrbitTolerance = 1e-7;
// The fixed-point test of the solvers themselves (max relative change over a period): ten
// times the integration error of a period (~1e-9 at rtol 1e-10), which restarting at a new
// state (Anderson, Newton) does not average out.
constexpr double kPeriodicTolerance = 1e-8;

using Rhs = std::function<void(double, const double*, double*)>;
using Jac = std::function<void(double, const double*, double*)>;

// A T-periodic ODE as a period map over the project's integrator.
class OdeMap : public dyn::PeriodMap {
 public:
  OdeMap(int n, Rhs f, Jac j, double period, std::vector<double> scales)
      : n_(n), period_(period), scales_(std::move(scales)), f_(std::move(f)), j_(std::move(j)) {
    dyn::IntegratorOptions o;
    o.relative_tolerance = 1e-10;
    o.sensitivity_error_control = true;  // x ≡ 0 orbits: the state alone would not limit steps
    for (double s : scales_) o.absolute_tolerance.push_back(1e-12 * s);
    integ_ = std::make_unique<dyn::StiffIntegrator>(
        n_, [this](double t, const double* y, double* yd) { f_(t, y, yd); },
        j_ ? dyn::StiffIntegrator::Jacobian(
                 [this](double t, const double* y, const double*, double* jac) { j_(t, y, jac); })
           : dyn::StiffIntegrator::Jacobian(),
        o);
  }
  int size() const override { return n_; }
  void map(int k, std::vector<double>& y, bool restart, double* monodromy) override {
    const double t0 = (k - 1) * period_;
    if (monodromy) {
      integ_->reset_with_sensitivities(t0, y.data(), scales_.data());
    } else if (restart) {
      integ_->reset(t0, y.data());
    }
    integ_->advance_to(k * period_, y.data());
    if (monodromy) integ_->sensitivities(monodromy);
  }
  double change(int, const std::vector<double>& a, const std::vector<double>& b) const override {
    double c = 0;
    for (int i = 0; i < n_; ++i) {
      const auto u = static_cast<std::size_t>(i);
      c = std::max(c, std::abs(b[u] - a[u]) / scales_[u]);
    }
    return c;
  }
  const std::vector<double>& scales() const override { return scales_; }

 private:
  int n_;
  double period_;
  std::vector<double> scales_;
  Rhs f_;
  Jac j_;
  std::unique_ptr<dyn::StiffIntegrator> integ_;
};

// RK4 of y' = f(t, y) and of ∫ tr J dt with `steps` steps per period: the reference.
struct Rk4Result {
  std::vector<double> y;
  double trace_integral = 0;
};
Rk4Result rk4(const Rhs& f, const std::function<double(double, const double*)>& trace,
              std::vector<double> y, double t0, double t1, int steps) {
  const std::size_t n = y.size();
  const double h = (t1 - t0) / steps;
  std::vector<double> k1(n), k2(n), k3(n), k4(n), tmp(n);
  double integral = 0;
  for (int s = 0; s < steps; ++s) {
    const double t = t0 + s * h;
    const double tr1 = trace(t, y.data());
    f(t, y.data(), k1.data());
    for (std::size_t i = 0; i < n; ++i) tmp[i] = y[i] + 0.5 * h * k1[i];
    const double tr2 = trace(t + 0.5 * h, tmp.data());
    f(t + 0.5 * h, tmp.data(), k2.data());
    for (std::size_t i = 0; i < n; ++i) tmp[i] = y[i] + 0.5 * h * k2[i];
    const double tr3 = trace(t + 0.5 * h, tmp.data());
    f(t + 0.5 * h, tmp.data(), k3.data());
    for (std::size_t i = 0; i < n; ++i) tmp[i] = y[i] + h * k3[i];
    const double tr4 = trace(t + h, tmp.data());
    f(t + h, tmp.data(), k4.data());
    for (std::size_t i = 0; i < n; ++i) y[i] += h / 6.0 * (k1[i] + 2 * k2[i] + 2 * k3[i] + k4[i]);
    integral += h / 6.0 * (tr1 + 2 * tr2 + 2 * tr3 + tr4);
  }
  return {y, integral};
}

// The RK4 monodromy of a linear system y' = A(t) y: its columns are the images of e_j.
Eigen::Matrix2d rk4_monodromy(const Rhs& f, double period, int steps) {
  Eigen::Matrix2d m;
  for (int j = 0; j < 2; ++j) {
    std::vector<double> e = {j == 0 ? 1.0 : 0.0, j == 1 ? 1.0 : 0.0};
    const auto r = rk4(
        f, [](double, const double*) { return 0.0; }, e, 0.0, period, steps);
    m(0, j) = r.y[0];
    m(1, j) = r.y[1];
  }
  return m;
}

// Both multipliers of a 2 × 2 problem, compared as a set (sorted by modulus, then by argument).
void expect_multipliers(const std::vector<dyn::FloquetMultiplier>& got,
                        std::vector<std::complex<double>> want, double tol) {
  ASSERT_EQ(got.size(), want.size());
  std::sort(want.begin(), want.end(), [](auto a, auto b) {
    return std::abs(a) != std::abs(b) ? std::abs(a) > std::abs(b) : a.imag() > b.imag();
  });
  std::vector<std::complex<double>> g;
  for (const auto& m : got) g.push_back(m.value);
  std::sort(g.begin(), g.end(), [](auto a, auto b) {
    return std::abs(a) != std::abs(b) ? std::abs(a) > std::abs(b) : a.imag() > b.imag();
  });
  double worst = 0;
  for (std::size_t i = 0; i < g.size(); ++i) {
    EXPECT_NEAR(g[i].real(), want[i].real(), tol) << "multiplier " << i;
    EXPECT_NEAR(g[i].imag(), want[i].imag(), tol) << "multiplier " << i;
    worst = std::max(worst, std::abs(g[i] - want[i]));
  }
  std::printf("[ VERIFY ] multipliers: max |μ − μ_ref| = %.2e (tolerance %.0e)\n", worst, tol);
}

// x'' + 2ζω0 x' + ω0² x = F cos Ωt.
struct ForcedOscillator {
  double omega0 = 2.0, zeta = 0.1, force = 1.5, omega = 1.3;
  double period() const { return 2 * kPi / omega; }
  Rhs rhs() const {
    return [*this](double t, const double* y, double* yd) {
      yd[0] = y[1];
      yd[1] = -2 * zeta * omega0 * y[1] - omega0 * omega0 * y[0] + force * std::cos(omega * t);
    };
  }
  Jac jac() const {
    return [*this](double, const double*, double* j) {
      j[0] = 0;
      j[1] = -omega0 * omega0;
      j[2] = 1;
      j[3] = -2 * zeta * omega0;
    };
  }
  // The periodic orbit at t = 0: x = Re(X e^{iΩt}), X = F / (ω0² − Ω² + 2iζω0Ω).
  std::vector<double> orbit_start() const {
    const std::complex<double> x =
        force / std::complex<double>(omega0 * omega0 - omega * omega, 2 * zeta * omega0 * omega);
    return {x.real(), (std::complex<double>(0, omega) * x).real()};
  }
  std::vector<std::complex<double>> multipliers() const {
    const double wd = omega0 * std::sqrt(1 - zeta * zeta);
    const std::complex<double> lambda(-zeta * omega0, wd);
    return {std::exp(lambda * period()), std::exp(std::conj(lambda) * period())};
  }
};

}  // namespace

TEST(PeriodicOrbit, ForcedDampedOscillatorEveryMethodFindsTheClosedFormOrbitAndMultipliers) {
  const ForcedOscillator osc;
  const auto exact = osc.orbit_start();
  for (const auto method :
       {PeriodicMethod::kIterate, PeriodicMethod::kAnderson, PeriodicMethod::kShooting}) {
    SCOPED_TRACE(static_cast<int>(method));
    OdeMap map(2, osc.rhs(), osc.jac(), osc.period(), {1.0, 1.0});
    dyn::PeriodicOptions o;
    o.method = method;
    o.tolerance = kPeriodicTolerance;
    o.max_periods = 60;
    const auto sol = dyn::solve_periodic(map, {0.0, 0.0}, o);
    ASSERT_TRUE(sol.converged) << sol.periods << " periods";
    EXPECT_NEAR(sol.start[0], exact[0], kOrbitTolerance);
    EXPECT_NEAR(sol.start[1], exact[1], kOrbitTolerance);
    ASSERT_EQ(sol.monodromy.size(), 4u);
    const auto a = dyn::analyse_monodromy(2, sol.monodromy);
    expect_multipliers(a.multipliers, osc.multipliers(), kMultiplierTolerance);
    EXPECT_EQ(a.verdict, dyn::FloquetVerdict::kStable);
    if (method == PeriodicMethod::kShooting) {
      // A linear map: one Newton step lands on the orbit; one more period confirms it.
      EXPECT_EQ(sol.newton_iterations, 1);
      EXPECT_EQ(sol.periods, 2);
    }
  }
}

TEST(PeriodicOrbit, AndersonNeedsFewerPeriodsThanIterationOnASlowlyContractingMap) {
  // Light damping: the multipliers' modulus exp(−ζω0T) = 0.86, so iteration needs ~130
  // periods to 1e-8 where Anderson on a 2-D linear map needs a handful.
  ForcedOscillator osc;
  osc.zeta = 0.005;
  dyn::PeriodicOptions o;
  o.tolerance = kPeriodicTolerance;
  o.max_periods = 400;
  o.floquet = false;
  OdeMap a_map(2, osc.rhs(), osc.jac(), osc.period(), {1.0, 1.0});
  o.method = PeriodicMethod::kAnderson;
  const auto a = dyn::solve_periodic(a_map, {0.0, 0.0}, o);
  OdeMap i_map(2, osc.rhs(), osc.jac(), osc.period(), {1.0, 1.0});
  o.method = PeriodicMethod::kIterate;
  const auto i = dyn::solve_periodic(i_map, {0.0, 0.0}, o);
  ASSERT_TRUE(a.converged);
  ASSERT_TRUE(i.converged);
  EXPECT_LE(a.periods, 10);
  EXPECT_GE(i.periods, 50);
  EXPECT_NEAR(a.start[0], i.start[0], 1e-7);
}

TEST(PeriodicOrbit, DampedMathieuInsideAndOutsideItsFirstTongue) {
  // x'' + 2c x' + (a − 2q cos 2t) x = 0, T = π. First tongue near a = 1 (|a − 1| < q for
  // small q): with q = 0.2 and c = 0.02, a = 1 is unstable (parametric resonance beats the
  // damping), a = 2 is stable. Reference: RK4 with 20 000 steps (error ~1e-13).
  const double c = 0.02, q = 0.2, period = kPi;
  for (const double a : {1.0, 2.0}) {
    SCOPED_TRACE(a);
    const Rhs f = [=](double t, const double* y, double* yd) {
      yd[0] = y[1];
      yd[1] = -2 * c * y[1] - (a - 2 * q * std::cos(2 * t)) * y[0];
    };
    const Jac j = [=](double t, const double*, double* m) {
      m[0] = 0;
      m[1] = -(a - 2 * q * std::cos(2 * t));
      m[2] = 1;
      m[3] = -2 * c;
    };
    const Eigen::Matrix2d ref = rk4_monodromy(f, period, 20000);
    Eigen::EigenSolver<Eigen::Matrix2d> es(ref);
    std::vector<std::complex<double>> want = {es.eigenvalues()(0), es.eigenvalues()(1)};
    // Liouville: det M = exp(−2c T) exactly.
    EXPECT_NEAR(ref.determinant(), std::exp(-2 * c * period), 1e-10);
    OdeMap map(2, f, j, period, {1.0, 1.0});
    dyn::PeriodicOptions o;
    o.method = PeriodicMethod::kShooting;
    o.tolerance = kPeriodicTolerance;
    const auto sol = dyn::solve_periodic(map, {0.3, -0.1}, o);
    ASSERT_TRUE(sol.converged);
    // The orbit is x ≡ 0, unstable or not: Newton finds it either way.
    EXPECT_NEAR(sol.start[0], 0.0, kOrbitTolerance);
    EXPECT_NEAR(sol.start[1], 0.0, kOrbitTolerance);
    const auto an = dyn::analyse_monodromy(2, sol.monodromy);
    expect_multipliers(an.multipliers, want, kMultiplierTolerance);
    if (a == 1.0) {
      EXPECT_EQ(an.verdict, dyn::FloquetVerdict::kUnstable);
      EXPECT_GT(an.multipliers[0].modulus, 1.1);
      // In the tongue the multipliers are real (the mode locks to half the forcing).
      EXPECT_NEAR(an.multipliers[0].value.imag(), 0.0, kMultiplierTolerance);
    } else {
      EXPECT_EQ(an.verdict, dyn::FloquetVerdict::kStable);
      EXPECT_NEAR(an.multipliers[0].modulus, std::exp(-c * period), kMultiplierTolerance);
    }
  }
}

TEST(PeriodicOrbit, VanDerPolLimitCycleHasMultiplierOneAndTheTraceIntegral) {
  // x'' − μ(1 − x²)x' + x = 0, μ = 1: an autonomous limit cycle, mapped over its own period
  // T = 6.663286859323130 (the classical value). One multiplier is 1 (the phase), the other
  // exp ∮ μ(1 − x²) dt, which RK4 integrates along the cycle.
  const double mu = 1.0, period = 6.663286859323130;
  const Rhs f = [=](double, const double* y, double* yd) {
    yd[0] = y[1];
    yd[1] = mu * (1 - y[0] * y[0]) * y[1] - y[0];
  };
  const Jac j = [=](double, const double* y, double* m) {
    m[0] = 0;
    m[1] = -2 * mu * y[0] * y[1] - 1;
    m[2] = 1;
    m[3] = mu * (1 - y[0] * y[0]);
  };
  const auto trace = [=](double, const double* y) { return mu * (1 - y[0] * y[0]); };
  // Onto the cycle first: 40 periods of RK4 from (2, 0) (the other multiplier is ~2e-2).
  const auto settle = rk4(f, trace, {2.0, 0.0}, 0.0, 40 * period, 40 * 4000);
  const auto ref = rk4(f, trace, settle.y, 0.0, period, 40000);
  EXPECT_NEAR(ref.y[0], settle.y[0], 1e-9) << "the period is not the cycle's";
  const double second = std::exp(ref.trace_integral);
  for (const auto method : {PeriodicMethod::kIterate, PeriodicMethod::kShooting}) {
    SCOPED_TRACE(static_cast<int>(method));
    OdeMap map(2, f, j, period, {2.0, 2.0});
    dyn::PeriodicOptions o;
    o.method = method;
    o.tolerance = kPeriodicTolerance;
    const auto sol = dyn::solve_periodic(map, {2.0, 0.0}, o);
    ASSERT_TRUE(sol.converged);
    // On the cycle: one period of RK4 from the solution returns to it.
    const auto back = rk4(f, trace, sol.start, 0.0, period, 40000);
    EXPECT_NEAR(back.y[0], sol.start[0], kOrbitTolerance);
    EXPECT_NEAR(back.y[1], sol.start[1], kOrbitTolerance);
    const auto an = dyn::analyse_monodromy(2, sol.monodromy);
    expect_multipliers(an.multipliers, {1.0, second}, kMultiplierTolerance);
    EXPECT_EQ(an.verdict, dyn::FloquetVerdict::kMarginal);
  }
}

TEST(PeriodicOrbit, SecantEstimateFromAnIterationOrAndersonRecoversTheMultipliers) {
  // The forced oscillator's solve without sensitivities, then the estimate from its secant
  // pairs against the exact pair: the differences of a linear map span its modes exactly.
  const ForcedOscillator osc;
  for (const auto method : {PeriodicMethod::kIterate, PeriodicMethod::kAnderson}) {
    SCOPED_TRACE(static_cast<int>(method));
    OdeMap map(2, osc.rhs(), osc.jac(), osc.period(), {1.0, 1.0});
    dyn::PeriodicOptions o;
    o.method = method;
    o.tolerance = 1e-3;  // stop while the differences are far above the integration error
    o.floquet = false;
    const auto sol = dyn::solve_periodic(map, {0.0, 0.0}, o);
    ASSERT_TRUE(sol.converged);
    const auto est = dyn::estimate_floquet(sol.starts, sol.ends, {1.0, 1.0}, 2);
    // Differences of 1e-3 and more against an integration error of ~1e-9: the Ritz values
    // are exact to ~1e-6 relative; 1e-5 leaves room for the conditioning of ΔX.
    expect_multipliers(est.multipliers, osc.multipliers(), 1e-5);
    EXPECT_EQ(est.verdict, dyn::FloquetVerdict::kStable);
  }
}

TEST(PeriodicOrbit, MonodromyFromSensitivitiesWithoutAJacobianMatchesTheClosedForm) {
  // The forced oscillator again, with the Jacobian left to forward differences.
  const ForcedOscillator osc;
  OdeMap map(2, osc.rhs(), {}, osc.period(), {1.0, 1.0});
  std::vector<double> y = osc.orbit_start();
  std::vector<double> m(4);
  map.map(1, y, true, m.data());
  const auto an = dyn::analyse_monodromy(2, m);
  // Forward differences of step √ε: J to ~1e-8, the multipliers to better than 1e-6.
  expect_multipliers(an.multipliers, osc.multipliers(), kMultiplierTolerance);
}
