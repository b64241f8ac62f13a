// Manufactured solution for the periodic-strip P1 solver (fem/): observed order of the L2
// pressure error and of the consistent boundary flux.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <vector>

#include "fem/strip_fem.hpp"
#include "test_support.hpp"

namespace {

constexpr double kPi = std::numbers::pi;
constexpr double R = 1.0;  // x = R ξ, ξ ∈ [0, 2π)
constexpr double L = 2.0;  // y ∈ [0, L]
constexpr double P = 3.0;  // p(y = L)

// p = sin(πy/L) cos ξ + P y/L,  a_x = 1 + ½cos ξ,  a_y = 2 a_x.
double p_exact(double x, double y) { return std::sin(kPi * y / L) * std::cos(x / R) + P * y / L; }
double a_x(double x) { return 1.0 + 0.5 * std::cos(x / R); }
double a_y(double x) { return 2.0 * a_x(x); }
// ψ = ∂x(a_x ∂x p) + ∂y(a_y ∂y p).
double source(double x, double y) {
  const double s = std::sin(kPi * y / L);
  const double xi = x / R;
  return 0.5 / (R * R) * s * std::sin(xi) * std::sin(xi) - a_x(x) * s * std::cos(xi) / (R * R) -
         a_y(x) * (kPi / L) * (kPi / L) * s * std::cos(xi);
}
// ∫ a_y ∂y p dx at y = L: 2 (2πR P/L − ½ π² R / L).
double flux_exact() { return 2.0 * (2 * kPi * R * P / L - 0.5 * kPi * kPi * R / L); }

struct Result {
  double l2_error;
  double flux_error;
};

// grading b: node columns at x_i = R ξ(2πi/n), ξ(s) = s − b sin 2s (spacing (1 − 2b) to
// (1 + 2b) times uniform, as the film's circumferential grading makes them).
Result solve(int n, double grading = 0.0) {
  pg::fem::PeriodicStripFem fem(n, n + 1, 2 * kPi * R);
  for (int j = 0; j <= n; ++j) fem.row_y()[static_cast<std::size_t>(j)] = L * j / n;
  auto column_x = [&](int i) {
    const double s = 2 * kPi * i / n;
    return R * (s - grading * std::sin(2 * s));
  };
  std::vector<double> columns(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) columns[static_cast<std::size_t>(i)] = column_x(i);
  fem.set_columns(columns);
  fem.set_band(0, n, 0.0, P);
  const double dy = L / n;
  // Degree-4 rule would be overkill; the 3-point interior rule is what film/ uses.
  const double bary[3][3] = {
      {2.0 / 3, 1.0 / 6, 1.0 / 6}, {1.0 / 6, 2.0 / 3, 1.0 / 6}, {1.0 / 6, 1.0 / 6, 2.0 / 3}};
  auto vertex_xy = [&](int t, int a, double& x, double& y) {
    const int q = t / 2;
    const int i = q % n;
    const int j = q / n;
    static constexpr int dxk[2][3] = {{0, 1, 1}, {0, 1, 0}};
    static constexpr int dyk[2][3] = {{0, 0, 1}, {0, 1, 1}};
    x = column_x(i + dxk[t % 2][a]);
    y = (j + dyk[t % 2][a]) * dy;
  };
  for (int t = 0; t < fem.num_triangles(); ++t) {
    auto& in = fem.inputs()[static_cast<std::size_t>(t)];
    in = {};
    double vx[3], vy[3];
    for (int a = 0; a < 3; ++a) vertex_xy(t, a, vx[a], vy[a]);
    const double w = fem.dx((t / 2) % n) * dy / 6.0;
    for (const auto& b : bary) {
      const double x = b[0] * vx[0] + b[1] * vx[1] + b[2] * vx[2];
      const double y = b[0] * vy[0] + b[1] * vy[1] + b[2] * vy[2];
      in.kx += w * a_x(x);
      in.ky += w * a_y(x);
      for (int a = 0; a < 3; ++a) in.f[static_cast<std::size_t>(a)] -= w * b[a] * source(x, y);
    }
  }
  fem.assemble();
  fem.solve_linear();
  // Discrete L2 error at the nodes (superconvergent nodal values would hide nothing here:
  // the asserted order is the standard O(h²)).
  double err2 = 0.0;
  for (int j = 0; j <= n; ++j) {
    for (int i = 0; i < n; ++i) {
      const double e = fem.pressure()[fem.node(i, j)] - p_exact(column_x(i), j * dy);
      err2 += e * e * 0.5 * (fem.dx(i) + fem.dx((i + n - 1) % n)) * dy;
    }
  }
  return {std::sqrt(err2), std::abs(fem.row_reaction(n) - flux_exact())};
}

}  // namespace

TEST(FemManufactured, SecondOrderPressureAndFlux) {
  const int sizes[] = {10, 20, 40, 80};
  Result r[4];
  for (int k = 0; k < 4; ++k) r[k] = solve(sizes[k]);
  for (int k = 1; k < 4; ++k) {
    const double order_p = std::log2(r[k - 1].l2_error / r[k].l2_error);
    const double order_q = std::log2(r[k - 1].flux_error / r[k].flux_error);
    std::printf("MMS n=%d  L2 error %.3e (order %.2f)  flux error %.3e (order %.2f)\n", sizes[k],
                r[k].l2_error, order_p, r[k].flux_error, order_q);
    // P1 Galerkin: L2 error O(h²). The asserted band allows pre-asymptotic drift.
    EXPECT_GT(order_p, pg::testing::kSecondOrderMin);
    EXPECT_LT(order_p, pg::testing::kSecondOrderMax);
    // The consistent reaction flux converges at least at O(h²) (measured: O(h⁴)).
    EXPECT_GT(order_q, pg::testing::kSecondOrderMin);
  }
  // Error bounds at 40 × 40: measured L2 4.6e-3 and relative flux 1e-8; bounds with margin.
  EXPECT_LT(r[2].l2_error, 6e-3);
  EXPECT_LT(r[2].flux_error / flux_exact(), 1e-3);
}

// Non-uniform columns (the film's circumferential grading moves them per solve): still
// second order, and the flux still converges.
TEST(FemManufactured, SecondOrderOnGradedColumns) {
  const int sizes[] = {10, 20, 40, 80};
  Result r[4];
  for (int k = 0; k < 4; ++k) r[k] = solve(sizes[k], 0.3);
  for (int k = 1; k < 4; ++k) {
    const double order_p = std::log2(r[k - 1].l2_error / r[k].l2_error);
    const double order_q = std::log2(r[k - 1].flux_error / r[k].flux_error);
    std::printf("MMS graded n=%d  L2 error %.3e (order %.2f)  flux error %.3e (order %.2f)\n",
                sizes[k], r[k].l2_error, order_p, r[k].flux_error, order_q);
    EXPECT_GT(order_p, pg::testing::kSecondOrderMin);
    EXPECT_LT(order_p, pg::testing::kSecondOrderMax);
    EXPECT_GT(order_q, pg::testing::kSecondOrderMin);
  }
}
