// docs/model.md §5: Greenwood–Tripp contact.
#include "tribology/contact.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

namespace t = pg::tribology;

namespace {

// Independent reference for F_n: composite Simpson in s on [H, H + 12] after s = H + u²,
// with 200 000 intervals. Its error (< 1e-12) is far below the tolerances asserted.
double reference_fn(double n, double H) {
  const int N = 200000;
  const double U = std::sqrt(12.0 + std::max(0.0, -H));
  const double du = U / N;
  auto g = [&](double u) {
    const double s = H + u * u;
    return 2.0 * std::pow(u, 2.0 * n + 1.0) * std::exp(-0.5 * s * s);
  };
  double sum = g(0.0) + g(U);
  for (int i = 1; i < N; ++i) sum += (i % 2 ? 4.0 : 2.0) * g(i * du);
  return sum * du / 3.0 / std::sqrt(2.0 * std::numbers::pi);
}

}  // namespace

TEST(GreenwoodTripp, FitIsThePapersFormula) {
  EXPECT_DOUBLE_EQ(t::f52_fit(1.0), 4.4086e-5 * std::pow(3.0, 6.804));
  EXPECT_EQ(t::f52_fit(4.0), 0.0);
  EXPECT_EQ(t::f52_fit(5.0), 0.0);
  // Continuous at H = 4: (4 − H)^6.804 → 0.
  EXPECT_LT(t::f52_fit(4.0 - 1e-6), 1e-30);
}

TEST(GreenwoodTripp, IntegralMatchesClosedForms) {
  // Quadrature error is ~1e-13; 1e-10 relative is the bound asserted.
  constexpr double kQuadTol = 1e-10;
  // F_n(0) = 2^((n−1)/2) Γ((n+1)/2) / √(2π).
  for (double n : {0.0, 0.5, 1.0, 1.5, 2.5}) {
    const double exact =
        std::pow(2.0, (n - 1.0) / 2.0) * std::tgamma((n + 1.0) / 2.0) / std::sqrt(2.0 * M_PI);
    EXPECT_NEAR(t::greenwood_tripp_integral(n, 0.0), exact, kQuadTol * exact) << n;
  }
  // F_0(H) = Q(H) (normal tail), F_1(H) = ϕ(H) − H Q(H).
  for (double H : {-1.0, 0.0, 0.5, 1.0, 2.0, 3.0, 4.0}) {
    const double Q = 0.5 * std::erfc(H / std::numbers::sqrt2);
    const double phi = std::exp(-0.5 * H * H) / std::sqrt(2.0 * M_PI);
    EXPECT_NEAR(t::greenwood_tripp_integral(0.0, H), Q, kQuadTol * Q) << H;
    EXPECT_NEAR(t::greenwood_tripp_integral(1.0, H), phi - H * Q, kQuadTol * (phi - H * Q)) << H;
  }
}

TEST(GreenwoodTripp, ExactF52AgainstIndependentQuadrature) {
  // The issue asks for 0.1 %; the cubic-Hermite table of log F is built for 1e-6, and this
  // asserts 1e-5 so that a degraded table fails long before the requirement is at risk.
  constexpr double kExactTol = 1e-5;
  for (double H = 0.0; H <= 4.0 + 1e-12; H += 0.037) {
    const double ref = reference_fn(2.5, H);
    EXPECT_NEAR(t::f52_exact(H), ref, kExactTol * ref) << H;
  }
  for (double H : {-0.8, 5.0, 6.5, 7.9}) {
    const double ref = reference_fn(2.5, H);
    EXPECT_NEAR(t::f52_exact(H), ref, kExactTol * ref) << H;
  }
  EXPECT_EQ(t::f52_exact(8.5), 0.0);
}

TEST(GreenwoodTripp, FitIsLowAgainstTheExactIntegral) {
  // docs/model.md §5: the fit is 35–100 % low for H > 2.5. Check the documented property.
  for (double H : {2.6, 3.0, 3.5, 3.9}) {
    const double ratio = t::f52_fit(H) / t::f52_exact(H);
    EXPECT_LT(ratio, 0.65) << H;
    EXPECT_GE(ratio, 0.0) << H;
  }
}

TEST(GreenwoodTripp, CompositeModulusAndContactPressure) {
  // Steel on brass (docs/model.md §5): E' = 151.78 GPa, K E' ≈ 18.2 MPa.
  const double e_prime = t::composite_modulus(210e9, 0.3, 100e9, 0.34);
  EXPECT_NEAR(e_prime, 1.5178e11, 1e7);
  const double ke = 1.198e-4 * e_prime;
  EXPECT_NEAR(ke, 18.18e6, 0.01e6);
  const double sigma = 0.83153e-6;
  EXPECT_DOUBLE_EQ(t::asperity_pressure(2.0 * sigma, sigma, ke, t::F52Form::kFit),
                   ke * t::f52_fit(2.0));
  EXPECT_EQ(t::asperity_pressure(4.0 * sigma, sigma, ke, t::F52Form::kFit), 0.0);
  EXPECT_EQ(t::asperity_pressure(-1e-6, 0.0, ke, t::F52Form::kFit), 0.0);  // smooth: none
  // Penetration (h < 0) keeps the fit's growth: at H = −1, F_5/2 = 4.4086e-5 · 5^6.804 ≈ 2.5.
  EXPECT_DOUBLE_EQ(t::asperity_pressure(-sigma, sigma, ke, t::F52Form::kFit),
                   ke * 4.4086e-5 * std::pow(5.0, 6.804));
  EXPECT_GT(t::asperity_pressure(-sigma, sigma, ke, t::F52Form::kFit), 2.0 * ke);
}
