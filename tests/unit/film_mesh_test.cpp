// Row placement of the mapped mesh (film.edge_grading, docs/theory.md): the rows span the
// gap exactly, increase monotonically, are symmetric about its middle and clustered towards
// both edges by the stated formula.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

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
