// fem/: topology, element gradients, and failures that must be errors, never NaN.
#include "fem/strip_fem.hpp"

#include <gtest/gtest.h>

#include <numbers>
#include <set>

#include "core/error.hpp"

namespace fem = pg::fem;

TEST(StripFem, PeriodicTopology) {
  const fem::PeriodicStripFem m(8, 5, 1.0);
  EXPECT_EQ(m.num_nodes(), 40);
  EXPECT_EQ(m.num_triangles(), 2 * 8 * 4);
  EXPECT_EQ(m.node(8, 0), m.node(0, 0));  // θ wraps
  EXPECT_EQ(m.node(-1, 2), m.node(7, 2));
  // Every quad's two triangles cover its four corners; the last column wraps to column 0.
  const auto t0 = m.triangle_nodes(2 * 7);      // band 0, column 7, kind 0
  const auto t1 = m.triangle_nodes(2 * 7 + 1);  // kind 1
  std::set<int> corners(t0.begin(), t0.end());
  corners.insert(t1.begin(), t1.end());
  EXPECT_EQ(corners, (std::set<int>{m.node(7, 0), m.node(0, 0), m.node(0, 1), m.node(7, 1)}));
}

TEST(StripFem, GradientsOfBarycentricFunctions) {
  // Each set of gradients sums to zero (partition of unity) and reproduces ∇x = (1, 0),
  // ∇y = (0, 1) on the vertex coordinates of its triangle.
  const double dx = 0.3, dy = 0.7;
  const double vx[2][3] = {{0, dx, dx}, {0, dx, 0}};
  const double vy[2][3] = {{0, 0, dy}, {0, dy, dy}};
  for (int k = 0; k < 2; ++k) {
    const auto g = fem::PeriodicStripFem::gradients(k, dx, dy);
    double sx = 0, sy = 0, xx = 0, xy = 0, yx = 0, yy = 0;
    for (int a = 0; a < 3; ++a) {
      sx += g[0][a];
      sy += g[1][a];
      xx += g[0][a] * vx[k][a];
      xy += g[1][a] * vx[k][a];
      yx += g[0][a] * vy[k][a];
      yy += g[1][a] * vy[k][a];
    }
    EXPECT_NEAR(sx, 0.0, 1e-14);
    EXPECT_NEAR(sy, 0.0, 1e-14);
    EXPECT_NEAR(xx, 1.0, 1e-14);
    EXPECT_NEAR(xy, 0.0, 1e-14);
    EXPECT_NEAR(yx, 0.0, 1e-14);
    EXPECT_NEAR(yy, 1.0, 1e-14);
  }
}

namespace {
void fill(fem::PeriodicStripFem& m, double k, double source) {
  for (int j = 0; j < m.n_rows(); ++j) m.row_y()[static_cast<std::size_t>(j)] = j * 0.1;
  for (auto& in : m.inputs()) in = {k, k, {source, source, source}};
}
}  // namespace

TEST(StripFem, SingularSystemIsAnErrorNotNaN) {
  fem::PeriodicStripFem m(8, 6, 1.0);
  m.set_band(0, 5, 0.0, 1.0);
  fill(m, 0.0, 0.0);  // zero coefficients: the free block is singular
  m.assemble();
  EXPECT_THROW(m.solve_linear(), pg::SolverError);
  fill(m, -1.0, 0.0);  // negative coefficients: not positive definite
  m.assemble();
  EXPECT_THROW(m.solve_linear(), pg::SolverError);
}

TEST(StripFem, ActiveSetThatDoesNotSettleIsAnError) {
  fem::PeriodicStripFem m(8, 6, 1.0);
  m.set_band(0, 5, 0.0, 0.0);
  fill(m, 1.0, 1.0);  // f = −∫Nψ > 0 everywhere: p > 0, nothing cavitates
  m.assemble();
  EXPECT_NO_THROW(m.solve_complementarity(0.0, 1));
  fill(m, 1.0, -1.0);  // p < 0 everywhere: the whole interior cavitates after one step
  m.assemble();
  m.clear_cavitation();
  EXPECT_THROW(m.solve_complementarity(0.0, 1), pg::SolverError);  // needs a second pass
  m.clear_cavitation();
  EXPECT_NO_THROW(m.solve_complementarity(0.0, 10));
  EXPECT_EQ(m.stats().cavitated_nodes, 8 * 4);
}

TEST(StripFem, BandHeightsShareOneSymbolicFactorisation) {
  fem::PeriodicStripFem m(8, 12, 1.0);
  fill(m, 1.0, 0.0);
  for (int lo : {0, 1, 3}) {
    m.set_band(lo, lo + 6, 0.0, 1.0);
    m.assemble();
    m.solve_linear();
    // Linear in ζ between the Dirichlet rows.
    for (int j = lo; j <= lo + 6; ++j) {
      EXPECT_NEAR(m.pressure()[m.node(3, j)], (j - lo) / 6.0, 1e-12);
    }
  }
  EXPECT_EQ(m.symbolic_factorizations(), 1);  // three offsets, one height
  m.set_band(0, 8, 0.0, 1.0);
  EXPECT_EQ(m.symbolic_factorizations(), 2);
}
