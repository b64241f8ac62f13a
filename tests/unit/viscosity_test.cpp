// Pressure-dependent viscosity laws (tribology/viscosity, docs/model.md §13): values,
// derivatives against central differences, Roelands' initial coefficient, and the Barus
// closed form of the concentric leakage against a quadrature of the law itself.
#include "tribology/viscosity.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <utility>

namespace {

using pg::tribology::Viscosity;
using pg::tribology::ViscosityLaw;

constexpr double kMu0 = 0.03;  // Pa s, the baseline's oil

Viscosity law(ViscosityLaw l) {
  Viscosity v;
  v.law = l;
  v.mu0 = kMu0;
  v.alpha = 2e-8;
  return v;
}

// ∫_0^p dq / μ(q) by composite Simpson with n (even) intervals.
double inverse_viscosity_integral(const Viscosity& v, double p, int n) {
  const double h = p / n;
  double sum = 1.0 / v.at(0) + 1.0 / v.at(p);
  for (int i = 1; i < n; ++i) sum += (i % 2 == 1 ? 4.0 : 2.0) / v.at(i * h);
  return sum * h / 3.0;
}

}  // namespace

TEST(Viscosity, LawsAtZeroAndAtPressure) {
  for (const auto l : {ViscosityLaw::kConstant, ViscosityLaw::kBarus, ViscosityLaw::kRoelands}) {
    EXPECT_DOUBLE_EQ(law(l).at(0.0), kMu0);
    EXPECT_DOUBLE_EQ(law(l).at(-5e6), kMu0);  // a negative gauge pressure counts as 0
  }
  EXPECT_DOUBLE_EQ(law(ViscosityLaw::kConstant).at(300e6), kMu0);
  EXPECT_NEAR(law(ViscosityLaw::kBarus).at(100e6) / (kMu0 * std::exp(2.0)), 1.0, 1e-14);
  // Roelands at p = p_r: μ0 exp[(ln μ0 + 9.67)(2^Z − 1)].
  const Viscosity r = law(ViscosityLaw::kRoelands);
  EXPECT_NEAR(r.at(r.p_r) / (kMu0 * std::exp((std::log(kMu0) + 9.67) * (std::pow(2.0, 0.6) - 1))),
              1.0, 1e-14);
  // Roelands grows more slowly than Barus with the same initial slope at high pressure.
  Viscosity b = law(ViscosityLaw::kBarus);
  b.alpha = r.initial_coefficient();
  EXPECT_LT(r.at(500e6), b.at(500e6));
}

TEST(Viscosity, DerivativesMatchCentralDifferences) {
  // Central differences with h = 1 kPa: truncation (h² μ''' / 6) and round-off both below
  // 1e-7 of the derivative at these pressures.
  for (const auto l : {ViscosityLaw::kBarus, ViscosityLaw::kRoelands}) {
    const Viscosity v = law(l);
    for (const double p : {1e6, 50e6, 200e6, 600e6}) {
      const double h = 1e3;
      const double fd = (v.at(p + h) - v.at(p - h)) / (2 * h);
      EXPECT_NEAR(v.derivative(p) / fd, 1.0, 1e-7) << static_cast<int>(l) << " at " << p;
    }
  }
  EXPECT_EQ(law(ViscosityLaw::kConstant).derivative(1e8), 0.0);
}

TEST(Viscosity, RoelandsInitialCoefficientIsTheSlopeOfLnMuAtZero) {
  const Viscosity r = law(ViscosityLaw::kRoelands);
  const double expected = (std::log(kMu0) + 9.67) * 0.6 / 1.96e8;  // 1.887e-8 1/Pa
  EXPECT_NEAR(r.initial_coefficient() / expected, 1.0, 1e-15);
  EXPECT_NEAR(r.initial_coefficient(), 1.887e-8, 0.001e-8);  // mineral oil's order, α ≈ 2e-8
  const double h = 1.0;  // 1 Pa: one-sided, the curvature's error is α*² h / 2 ≈ 1e-16
  EXPECT_NEAR((std::log(r.at(h)) - std::log(r.at(0))) / h / expected, 1.0, 1e-6);
}

TEST(Viscosity, BarusLeakageClosedFormMatchesTheQuadratureOfTheLaw) {
  // Concentric, smooth, no sliding: the flux per unit circumference q = −c³/(12 μ(p)) dp/dz
  // is uniform, so ∫_0^p_DC dp / μ(p) = 12 q L / c³ and Q = 2π R c³ / (12 L) ∫ dp / μ.
  const double R = 8e-3;
  const double c = 15e-6;
  const double L = 40e-3;
  const double p_dc = 35e6;
  const Viscosity v = law(ViscosityLaw::kBarus);
  const double closed = pg::tribology::barus_concentric_leakage(R, c, L, kMu0, v.alpha, p_dc);
  auto quad = [&](int n) {
    return 2 * std::numbers::pi * R * c * c * c / (12 * L) * inverse_viscosity_integral(v, p_dc, n);
  };
  // Simpson's rule: fourth order; observed 4.0 between 8, 16 and 32 intervals.
  const double e8 = std::abs(quad(8) - closed);
  const double e16 = std::abs(quad(16) - closed);
  const double e32 = std::abs(quad(32) - closed);
  EXPECT_NEAR(std::log2(e8 / e16), 4.0, 0.1);
  EXPECT_NEAR(std::log2(e16 / e32), 4.0, 0.1);
  EXPECT_LT(e32 / closed, 1e-8);
  // α → 0: the constant-viscosity leakage 2π R c³ p_DC / (12 μ L), to round-off.
  const double constant = 2 * std::numbers::pi * R * c * c * c * p_dc / (12 * kMu0 * L);
  EXPECT_NEAR(pg::tribology::barus_concentric_leakage(R, c, L, kMu0, 1e-20, p_dc) / constant, 1.0,
              1e-12);
  EXPECT_DOUBLE_EQ(pg::tribology::barus_concentric_leakage(R, c, L, kMu0, 0.0, p_dc), constant);
  // A thicker oil leaks less.
  EXPECT_LT(closed, constant);
}

// The reduced pressure q = ∫_0^p μ0/μ̂ dp' (docs/theory.md, reduced pressure).
TEST(ReducedPressure, ConstantLawIsTheIdentityBitForBit) {
  const pg::tribology::ReducedPressure r(law(ViscosityLaw::kConstant), 1e4);
  EXPECT_TRUE(r.identity());
  for (const double p : {-3e6, 0.0, 1.234567e7, 9e8}) {
    EXPECT_EQ(r.reduced(p), p);
    EXPECT_EQ(r.pressure(p), p);
    EXPECT_EQ(r.slope(p), 1.0);
  }
}

TEST(ReducedPressure, BarusIsItsClosedFormUpToTheCapAndLinearAbove) {
  const Viscosity v = law(ViscosityLaw::kBarus);
  const double cap = 1e4;
  const pg::tribology::ReducedPressure r(v, cap);
  const double p_cap = std::log(cap) / v.alpha;  // 460.5 MPa
  for (const double p : {1e6, 50e6, 300e6}) {
    EXPECT_NEAR(r.reduced(p), -std::expm1(-v.alpha * p) / v.alpha, 1e-15 * p);
    EXPECT_NEAR(r.pressure(r.reduced(p)) / p, 1.0, 1e-12);  // log1p of a rounded q
  }
  // Above the cap μ̂ = cap μ0: the slope of q is 1/cap, and P' = cap.
  const double q_cap = r.reduced(p_cap);
  EXPECT_NEAR(r.reduced(p_cap + 1e8) - q_cap, 1e8 / cap, 1e-9 * 1e8 / cap);
  EXPECT_NEAR(r.slope(q_cap + 1.0), cap, 1e-12 * cap);
  EXPECT_NEAR(r.slope(r.reduced(100e6)), std::exp(v.alpha * 100e6), 1e-9 * std::exp(2.0));
  EXPECT_EQ(r.reduced(-2e6), -2e6);  // μ = μ0 below 0
}

TEST(ReducedPressure, RoelandsTableMatchesTheQuadratureOfTheLaw) {
  const Viscosity v = law(ViscosityLaw::kRoelands);
  const pg::tribology::ReducedPressure r(v, 1e4);
  EXPECT_FALSE(r.identity());
  // Against Simpson with 20000 intervals of μ0/μ (fourth order: its error is below 1e−12 of
  // q at these pressures); the table's Hermite error is ~(α h)⁴/(384 α) ≈ 1e−5 Pa.
  for (const double p : {0.5e6, 16e6, 120e6, 400e6, 690e6}) {
    const double quad = kMu0 * inverse_viscosity_integral(v, p, 20000);
    EXPECT_NEAR(r.reduced(p), quad, 1e-10 * quad) << p;
    // The inverse is the same cubic's: P(Q(p)) = p to round-off of the Newton solve.
    EXPECT_NEAR(r.pressure(r.reduced(p)), p, 1e-12 * p + 1e-6) << p;
    // P' = μ/μ0 (the law), to the table's derivative accuracy.
    EXPECT_NEAR(r.slope(r.reduced(p)) / (v.at(p) / kMu0), 1.0, 1e-7) << p;
  }
  // Strictly increasing across the cap (702 MPa for this oil) and beyond.
  double last = -1;
  for (double p = 0; p < 1.5e9; p += 7.3e6) {
    const double q = r.reduced(p);
    EXPECT_GT(q, last) << p;
    last = q;
  }
  EXPECT_NEAR(r.slope(r.reduced(1.2e9)), 1e4, 1e-6 * 1e4);
}

// slope_at(q, P(q)), the film's per-node call, is slope(q) bit for bit for every law, below,
// inside and above the table (the film's path must not change with it).
TEST(ReducedPressure, SlopeGivenThePressureIsTheSlopeBitForBit) {
  for (const ViscosityLaw l :
       {ViscosityLaw::kConstant, ViscosityLaw::kBarus, ViscosityLaw::kRoelands}) {
    const pg::tribology::ReducedPressure r(law(l), 1e4);
    for (double q = -1e6; q < 1.2 * std::min(r.cap_reduced(), 1e9); q += 0.37e6) {
      EXPECT_EQ(r.slope_at(q, r.pressure(q)), r.slope(q)) << static_cast<int>(l) << " " << q;
    }
  }
}

// The piezoviscous limit (docs/theory.md): the cap's pressure and reduced pressure. Barus in
// closed form: p_cap = ln(cap)/α, q_cap = (1 − 1/cap)/α, just below the law's q(∞) = 1/α.
// Roelands: μ(p_cap) = cap μ0 and q_cap = Q(p_cap); the law's q(∞) (Simpson to 20 GPa, whose
// tail beyond is below 1e−30 of it) exceeds q_cap by the little the oil admits above the cap.
// The identity has no cap.
TEST(ReducedPressure, TheCapSitsJustBelowTheLawsLimitOfTheReducedPressure) {
  const Viscosity b = law(ViscosityLaw::kBarus);
  const pg::tribology::ReducedPressure rb(b, 1e4);
  EXPECT_NEAR(rb.cap_pressure(), std::log(1e4) / b.alpha, 1e-12 * rb.cap_pressure());
  EXPECT_NEAR(rb.cap_reduced(), (1.0 - 1e-4) / b.alpha, 1e-12 / b.alpha);
  const Viscosity v = law(ViscosityLaw::kRoelands);
  const pg::tribology::ReducedPressure r(v, 1e4);
  EXPECT_NEAR(v.at(r.cap_pressure()) / kMu0, 1e4, 1e-9 * 1e4);
  EXPECT_NEAR(r.cap_reduced(), r.reduced(r.cap_pressure()), 1e-12 * r.cap_reduced());
  const double q_inf = kMu0 * inverse_viscosity_integral(v, 20e9, 400000);
  EXPECT_NEAR(q_inf, 58.4735e6, 1e-4 * 58.4735e6);  // scipy.integrate.quad: 58.47348 MPa
  EXPECT_GT(q_inf, r.cap_reduced());
  EXPECT_LT(q_inf - r.cap_reduced(), 1e-3 * q_inf);
  const pg::tribology::ReducedPressure identity(law(ViscosityLaw::kConstant), 1e4);
  EXPECT_TRUE(std::isinf(identity.cap_pressure()));
  EXPECT_TRUE(std::isinf(identity.cap_reduced()));
}

// The limiting shear stress (docs/model.md §13, shear limit): off, below and above the
// limit; the magnitude is τ_L0 + Λ p, the direction the viscous one, and the derivatives
// the velocity Jacobian takes agree with central differences (1e−7 relative: the map is
// smooth away from |τ| = τ_L, and steps of 1e−4 of the values give O(1e−8) truncation).
TEST(ShearLimit, LimitsTheMagnitudeAndKeepsTheDirection) {
  pg::tribology::ShearLimit off;
  auto r = pg::tribology::limit_shear(off, 3e6, -4e6, 1e8);
  EXPECT_FALSE(r.limited);
  EXPECT_EQ(r.tau_x, 3e6);
  EXPECT_EQ(r.tau_y, -4e6);
  const pg::tribology::ShearLimit on{true, 1e6, 0.05};
  EXPECT_DOUBLE_EQ(on.at(-5e6), 1e6);  // a negative gauge pressure counts as 0
  // |τ| = 5 MPa against τ_L = 1 + 0.05 × 20 = 2 MPa at 20 MPa; 6 MPa at 100 MPa.
  r = pg::tribology::limit_shear(on, 3e6, -4e6, 20e6);
  EXPECT_TRUE(r.limited);
  EXPECT_NEAR(std::hypot(r.tau_x, r.tau_y), 2e6, 1e-9 * 2e6);
  EXPECT_NEAR(r.tau_x / r.tau_y, 3.0 / -4.0, 1e-15);
  r = pg::tribology::limit_shear(on, 3e6, -4e6, 100e6);
  EXPECT_FALSE(r.limited);
  EXPECT_EQ(r.tau_x, 3e6);
  // Derivatives where the limit holds.
  const double tx = 3e6, ty = -4e6, p = 20e6;
  r = pg::tribology::limit_shear(on, tx, ty, p);
  const double h = 1e-4 * 5e6;
  auto at = [&](double a, double b, double q) { return pg::tribology::limit_shear(on, a, b, q); };
  const double fd[4] = {(at(tx + h, ty, p).tau_x - at(tx - h, ty, p).tau_x) / (2 * h),
                        (at(tx, ty + h, p).tau_x - at(tx, ty - h, p).tau_x) / (2 * h),
                        (at(tx + h, ty, p).tau_y - at(tx - h, ty, p).tau_y) / (2 * h),
                        (at(tx, ty + h, p).tau_y - at(tx, ty - h, p).tau_y) / (2 * h)};
  for (int i = 0; i < 4; ++i) EXPECT_NEAR(r.d_dtau[i], fd[i], 1e-7) << i;
  const double hp = 1e-4 * p;
  EXPECT_NEAR(r.d_dp[0], (at(tx, ty, p + hp).tau_x - at(tx, ty, p - hp).tau_x) / (2 * hp), 1e-9);
  EXPECT_NEAR(r.d_dp[1], (at(tx, ty, p + hp).tau_y - at(tx, ty, p - hp).tau_y) / (2 * hp), 1e-9);
}

// The coupled solver's piezoviscous step limit (docs/theory.md): the largest fraction f of
// dq along which P(q + f dq) − p ≤ max(2 f P'(q) dq, p). Barus in closed form: with u = α q,
// d = α dq and r = f d/(1 − u), α(P(q + f dq) − p) = −ln(1 − r) and α f P' dq = r, so the
// bound holds for r ≤ max(r₂, u), r₂ = 0.796812 the root of −ln(1 − r) = 2r; f* = max(r₂,
// u)(1 − u)/d. The bisection's 12 halvings of [0, 1] leave f within 2⁻¹² below f* (the
// bound must hold at the result). A change within the bound returns the upper end itself,
// and Roelands' table (no closed form) meets its bound at the result and fails it 2⁻¹¹ above.
TEST(ReducedPressure, StepFractionIsTheLargestWithinThePiezoviscousBound) {
  const Viscosity b = law(ViscosityLaw::kBarus);
  const pg::tribology::ReducedPressure rb(b, 1e4);
  double r2 = 0.8;  // −ln(1 − r) = 2r by Newton
  for (int k = 0; k < 50; ++k) {
    r2 -= (-std::log1p(-r2) - 2.0 * r2) / (1.0 / (1.0 - r2) - 2.0);
  }
  EXPECT_NEAR(r2, 0.796812, 1e-6);
  for (const auto& [u, d] : {std::pair{0.5, 0.45}, std::pair{0.9, 0.099}, std::pair{0.2, 0.75}}) {
    const double q = u / b.alpha;
    const double dq = d / b.alpha;
    const double p = rb.pressure(q);
    const double f = rb.step_fraction(q, p, rb.slope(q), dq, 1.0, 2.0, 1.0, 0.0);
    const double expected = std::max(r2, u) * (1.0 - u) / d;
    ASSERT_LT(expected, 1.0);
    EXPECT_LE(f, expected) << u;
    EXPECT_GT(f, expected - std::ldexp(1.0, -12)) << u;
  }
  EXPECT_EQ(rb.step_fraction(0.5 / b.alpha, rb.pressure(0.5 / b.alpha), rb.slope(0.5 / b.alpha),
                             0.1 / b.alpha, 0.7, 2.0, 1.0, 0.0),
            0.7);
  const pg::tribology::ReducedPressure r(law(ViscosityLaw::kRoelands), 1e4);
  const double q = 0.97 * r.cap_reduced();
  const double p = r.pressure(q);
  const double dq = 0.1 * r.cap_reduced();
  const double f = r.step_fraction(q, p, r.slope(q), dq, 1.0, 2.0, 1.0, 0.0);
  const auto rise = [&](double g) { return r.pressure(q + g * dq) - p; };
  EXPECT_LT(f, 1.0);
  EXPECT_LE(rise(f), std::max(2.0 * r.slope(q) * f * dq, p));
  const double g = f + std::ldexp(1.0, -11);
  EXPECT_GT(rise(g), std::max(2.0 * r.slope(q) * g * dq, p));
}
