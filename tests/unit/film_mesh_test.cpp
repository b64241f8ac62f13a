// Row placement of the mapped mesh (film.edge_grading, docs/theory.md): the rows span the
// gap exactly, increase monotonically, are symmetric about its middle and clustered towards
// both edges by the stated formula.
#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <numbers>
#include <vector>

#include "film/film_solver.hpp"
#include "io/loader.hpp"
#include "test_support.hpp"

namespace {

std::vector<double> rows_at(double beta, int n_axial) {
  const auto c = pg::io::load_case(pg::testing::baseline_case(),
                                   {"film.edge_grading=" + std::to_string(beta),
                                    "film.elements_axial=" + std::to_string(n_axial),
                                    "film.elements_circumferential=8"})
                     .value;
  pg::film::FilmSolver solver(c);
  const auto s = solver.nominal_state(1.0);
  solver.solve(s);
  std::vector<double> y = solver.fem().row_y();
  const double lo = s.outer_edge;
  const double length = s.inner_edge - s.outer_edge;
  for (double& v : y) v = (v - lo) / length;  // fraction of the gap
  return y;
}

}  // namespace

TEST(FilmMesh, GradedRowsFollowTheMapping) {
  constexpr int kN = 20;
  for (double beta : {0.0, 0.5, 0.8}) {
    const auto y = rows_at(beta, kN);
    ASSERT_EQ(y.size(), static_cast<std::size_t>(kN + 1));
    // Round-off of (ζ − ζ_OLE)/L on a 30 mm gap.
    constexpr double kTol = 1e-12;
    EXPECT_NEAR(y.front(), 0.0, kTol);
    EXPECT_NEAR(y.back(), 1.0, kTol);
    for (int j = 0; j <= kN; ++j) {
      const double u = static_cast<double>(j) / kN;
      const double expected = (1 - beta) * u + beta * 0.5 * (1 - std::cos(std::numbers::pi * u));
      EXPECT_NEAR(y[static_cast<std::size_t>(j)], expected, kTol) << "row " << j;
      EXPECT_NEAR(y[static_cast<std::size_t>(j)] + y[static_cast<std::size_t>(kN - j)], 1.0, kTol);
      if (j > 0) {
        EXPECT_GT(y[static_cast<std::size_t>(j)], y[static_cast<std::size_t>(j - 1)]);
      }
    }
    // Edge rows are (1 − β) times the uniform spacing, plus N β (1 − cos π/N)/2 ≤ β π²/(4N).
    const double edge = y[1] - y[0];
    EXPECT_NEAR(edge * kN, 1 - beta, beta * std::pow(std::numbers::pi, 2) / (4.0 * kN) + 1e-12);
  }
}

namespace {
constexpr double kTwoPi = 2.0 * std::numbers::pi;
constexpr double kClearance = 15e-6;
std::vector<double> columns(double grading, std::complex<double> e_outer,
                            std::complex<double> e_inner, int n = 40) {
  std::vector<double> theta(static_cast<std::size_t>(n) + 1);
  pg::film::circumferential_columns(grading, kClearance, e_outer, e_inner, theta);
  return theta;
}
}  // namespace

// Circumferential grading (film.circumferential_grading): uniform when concentric or
// ungraded, increasing from 0 to 2π, densest along the thin-film axis of the two edges.
TEST(FilmMesh, GradedColumnsAreUniformWhenConcentric) {
  for (double g : {0.0, 0.7}) {
    const auto t = columns(g, 0.0, 0.0);
    for (std::size_t i = 0; i < t.size(); ++i) {
      EXPECT_NEAR(t[i], kTwoPi * static_cast<double>(i) / 40.0, 1e-15) << i;
    }
  }
  // Ungraded: uniform at any pose.
  const auto t = columns(0.0, {1e-5, 3e-6}, {-1e-5, 2e-6});
  EXPECT_NEAR(t[7], kTwoPi * 7 / 40.0, 1e-15);
}

TEST(FilmMesh, GradedColumnsClusterOnTheFlanksOfTheThinFilmAxis) {
  const double g = 0.5;
  for (double axis_deg : {0.0, 37.0, 100.0, 215.0}) {
    const double axis = axis_deg * std::numbers::pi / 180.0;
    // Tilted across the bore: the edges' thin films lie at the axis and opposite it.
    const auto e = std::polar(kClearance, axis);
    const auto t = columns(g, e, -e, 80);
    ASSERT_DOUBLE_EQ(t.front(), 0.0);
    ASSERT_DOUBLE_EQ(t.back(), kTwoPi);
    double smallest = 1e9;
    double largest = 0.0;
    double at_smallest = 0.0;
    double at_largest = 0.0;
    for (std::size_t i = 0; i + 1 < t.size(); ++i) {
      const double w = t[i + 1] - t[i];
      ASSERT_GT(w, 0.0) << "column " << i << " at axis " << axis_deg;
      const double mid = 0.5 * (t[i] + t[i + 1]);
      if (w < smallest) {
        smallest = w;
        at_smallest = mid;
      }
      if (w > largest) {
        largest = w;
        at_largest = mid;
      }
    }
    // θ′ = 1 − |Q| c + 0.8 (|Q|²/g)(2c² − 1), c = cos 2x, x = s − axis, with
    // |Q| = g · 2c²/√(4c⁴ + c⁴/16) for |E_O| = |E_I| = c (the clearance).
    const double q = g * 2.0 / std::sqrt(4.0 + 1.0 / 16.0);
    const double q4 = 0.8 * q * q / g;
    const double c_min = g / (3.2 * q);
    const double finest = 1.0 - q * c_min + q4 * (2.0 * c_min * c_min - 1.0);
    const double x_min = 0.5 * std::acos(c_min);
    // x is the map's parameter from the axis; the column there lies at θ − axis =
    // x − ½|Q| sin 2x + 0.2 (|Q|²/g) sin 4x (25.7° here).
    const double theta_min =
        x_min - 0.5 * q * std::sin(2 * x_min) + 0.25 * q4 * std::sin(4 * x_min);
    const double uniform = kTwoPi / 80;
    // Sampled at 80 columns the extreme widths lie within O(Δs²) of θ′ Δs.
    EXPECT_NEAR(smallest / uniform, finest, 0.01) << axis_deg;
    EXPECT_NEAR(largest / uniform, 1.0 + q + q4, 0.01) << axis_deg;
    // The narrowest column lies theta_min either side of the axis (or of the opposite
    // direction), the widest 90° from it, each to within a column width and a half.
    const double off = std::abs(std::remainder(at_smallest - axis, std::numbers::pi));
    EXPECT_NEAR(off, theta_min, 1.5 * uniform) << axis_deg;
    const double off_wide = std::abs(std::remainder(at_largest - axis, std::numbers::pi));
    EXPECT_NEAR(off_wide, 0.5 * std::numbers::pi, 1.5 * uniform) << axis_deg;
  }
}

TEST(FilmMesh, GradedColumnsMoveSmoothlyWithThePose) {
  // Lipschitz in the eccentricity, also through concentric: a 1 nm change of an edge's
  // eccentricity moves no column by more than a few 1e-4 rad (|∂θ/∂E| ≲ g/c²·|E| ≤ 1/c).
  const double step = 1e-9;
  for (double ex : {-2e-6, 0.0, 1e-6, 8e-6}) {
    const auto a = columns(0.6, {ex, 0.5 * ex}, {-ex, 3e-6});
    const auto b = columns(0.6, {ex + step, 0.5 * ex}, {-ex, 3e-6});
    for (std::size_t i = 0; i < a.size(); ++i) {
      EXPECT_LT(std::abs(a[i] - b[i]), step / kClearance) << ex << " column " << i;
    }
  }
}
