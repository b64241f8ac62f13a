// The influence operators of the solid bodies (elastic/solid_model, docs/verification.md):
// circulant against dense against a direct 3-D solve of a full non-uniform field
// (superposition), reciprocity (Maxwell–Betti), no load no displacement, Lamé through the
// operator, and convergence of the surface displacement with the solid mesh and the surface
// grid. Small bodies keep it fast; the baseline's sizes are in bench/ and `pistongap elastic`.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <random>
#include <string>
#include <vector>

#include "elastic/influence_operator.hpp"
#include "elastic/lame.hpp"
#include "elastic/solid_model.hpp"
#include "elastic/surface_transfer.hpp"

namespace {

using pg::elastic::BodyKind;
using pg::elastic::BodySpec;
using pg::elastic::InfluenceOperator;
using pg::elastic::OperatorData;
using pg::elastic::OperatorForm;
using pg::elastic::SolidModel;

// Round-off of a direct solve and of the FFT, relative to the largest coefficient: observed
// 1e-16 to 2e-14 (docs/verification.md); 1e-11 leaves three orders for other machines'
// BLAS and orderings and still catches any real asymmetry or a wrong column.
constexpr double kRoundOff = 1e-11;

BodySpec small_bushing() {
  BodySpec b;
  b.kind = BodyKind::kBushing;
  b.surface_radius = 8e-3;
  b.outer_radius = 11e-3;
  b.length = 16e-3;
  b.material = {100e9, 0.34};
  b.grid_theta = 8;
  b.grid_axial = 4;
  b.cells_per_patch_theta = 1;
  b.cells_per_patch_axial = 1;
  b.radial_cells = 1;
  return b;
}

BodySpec small_piston(double bore) {
  BodySpec b;
  b.kind = BodyKind::kPiston;
  b.surface_radius = 8e-3;
  b.inner_radius = bore;
  b.length = 16e-3;
  b.material = {210e9, 0.3};
  b.grid_theta = 8;
  b.grid_axial = 4;
  b.cells_per_patch_theta = 2;
  b.cells_per_patch_axial = 1;
  b.radial_cells = 1;
  return b;
}

std::string sci(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.2e", v);
  return b;
}

double max_abs(const std::vector<double>& v) {
  double m = 0;
  for (double x : v) m = std::max(m, std::abs(x));
  return m;
}

std::vector<double> random_field(int n, unsigned seed) {
  std::mt19937 gen(seed);
  std::uniform_real_distribution<double> u(0.0, 100e6);
  std::vector<double> p(n);
  for (double& x : p) x = u(gen);
  return p;
}

// The three forms of one body agree to round-off: circulant (applied by FFT) = dense (every
// column solved) = a direct solve of the whole field.
void expect_forms_agree(const BodySpec& spec) {
  SolidModel model(spec);
  const OperatorData circ = model.build_operator(false);
  const OperatorData dense = model.build_operator(true);
  ASSERT_EQ(circ.form, OperatorForm::kCirculant);
  ASSERT_EQ(dense.form, OperatorForm::kDense);
  const std::vector<double> c = circ.dense();
  double worst = 0;
  for (std::size_t i = 0; i < c.size(); ++i)
    worst = std::max(worst, std::abs(c[i] - dense.coefficients[i]));
  EXPECT_LT(worst / dense.largest_coefficient(), kRoundOff) << spec.name();
  ::testing::Test::RecordProperty("circulant_vs_dense", sci(worst / dense.largest_coefficient()));

  const int n = spec.grid().size();
  const std::vector<double> p = random_field(n, 7);
  const double p_dc = 35e6;
  const std::vector<double> direct = model.surface_displacement(p, p_dc);
  InfluenceOperator fft(circ);
  InfluenceOperator full(dense);
  std::vector<double> by_fft(n);
  std::vector<double> by_dense(n);
  fft.apply(p, p_dc, by_fft);
  full.apply(p, p_dc, by_dense);
  const double scale = max_abs(direct);
  ASSERT_GT(scale, 0.0);
  double worst_fft = 0;
  for (int i = 0; i < n; ++i)
    worst_fft = std::max(worst_fft, std::abs(by_fft[i] - direct[i]) / scale);
  ::testing::Test::RecordProperty("fft_vs_direct", sci(worst_fft));
  for (int i = 0; i < n; ++i) {
    EXPECT_NEAR(by_fft[i], direct[i], kRoundOff * scale) << spec.name() << " patch " << i;
    EXPECT_NEAR(by_dense[i], direct[i], kRoundOff * scale) << spec.name() << " patch " << i;
  }
}

}  // namespace

TEST(ElasticOperator, BushingCirculantEqualsDenseEqualsDirectSolve) {
  expect_forms_agree(small_bushing());
}

TEST(ElasticOperator, SolidPistonCirculantEqualsDenseEqualsDirectSolve) {
  // The kite core keeps the solid piston's mesh symmetric under a rotation by one patch, so
  // the circulant form is exact for it too; the end face's chamber load is in the direct solve.
  expect_forms_agree(small_piston(0.0));
}

TEST(ElasticOperator, HollowPistonCirculantEqualsDenseEqualsDirectSolve) {
  expect_forms_agree(small_piston(4e-3));
}

TEST(ElasticOperator, AreaWeightedOperatorIsSymmetric) {
  // Maxwell–Betti: δ_i is the patch mean of the normal displacement, so A_i C_ij = b_iᵀ K⁻¹ b_j,
  // symmetric to round-off; and positive on the diagonal (a pressure pushes its own patch away).
  for (const BodySpec& spec : {small_bushing(), small_piston(0.0)}) {
    SolidModel model(spec);
    const OperatorData d = model.build_operator(true);
    const int n = d.grid.size();
    double scale = 0;
    for (int i = 0; i < n; ++i) scale = std::max(scale, d.patch_area[i] * std::abs(d.at(i, i)));
    double worst = 0;
    for (int i = 0; i < n; ++i) {
      EXPECT_GT(d.at(i, i), 0.0) << spec.name();
      for (int j = 0; j < n; ++j) {
        worst =
            std::max(worst, std::abs(d.patch_area[i] * d.at(i, j) - d.patch_area[j] * d.at(j, i)));
      }
    }
    EXPECT_LT(worst / scale, kRoundOff) << spec.name();
    RecordProperty(std::string("asymmetry_") + spec.name(), sci(worst / scale));
  }
}

TEST(ElasticOperator, NoLoadGivesNoDisplacement) {
  // Held surfaces remove every rigid motion: zero pressure gives exactly zero, and a uniform
  // load on a body whose patches all carry it gives the same displacement on every patch of a
  // ring (axisymmetry).
  SolidModel model(small_bushing());
  const int n = model.spec().grid().size();
  const std::vector<double> zero(n, 0.0);
  const std::vector<double> d0 = model.surface_displacement(zero, 0.0);
  EXPECT_EQ(max_abs(d0), 0.0);
  const std::vector<double> d1 = model.surface_displacement(std::vector<double>(n, 1e6), 0.0);
  const int nt = model.spec().grid_theta;
  for (int i = 0; i < n; ++i) EXPECT_NEAR(d1[i], d1[(i / nt) * nt], 1e-12 * max_abs(d1));
}

TEST(ElasticOperator, UniformPressureMatchesLameAtMidLength) {
  // The baseline's bushing (66 mm long, free ends, outer surface held) under a uniform
  // pressure applied through the operator: the ring at mid-length is in plane strain, Lamé
  // within the 0.5 %.
  BodySpec b = small_bushing();
  b.length = 66e-3;
  b.grid_theta = 16;
  b.grid_axial = 33;  // odd: one ring centred at mid-length
  b.radial_cells = 2;
  SolidModel model(b);
  InfluenceOperator op(model.build_operator());
  const int n = b.grid().size();
  std::vector<double> delta(n);
  const double p = 100e6;
  op.apply(std::vector<double>(n, p), 0.0, delta);
  const double exact = pg::elastic::lame_radial_displacement(
      {b.surface_radius, b.outer_radius, b.material}, p, b.surface_radius);
  const int mid = b.grid_axial / 2;
  double worst = 0;
  for (int k = 0; k < b.grid_theta; ++k) {
    EXPECT_NEAR(delta[k + b.grid_theta * mid] / exact, 1.0, 0.005) << "patch " << k;
    worst = std::max(worst, std::abs(delta[k + b.grid_theta * mid] / exact - 1));
  }
  RecordProperty("lame_error", sci(worst));
}

namespace {

// The mid-length patch mean under a unit load on the mid-length patch of the bushing, and
// under a smooth load read at a fixed point, for a solid mesh of `cells` per patch.
double patch_self_response(int cells) {
  BodySpec b = small_bushing();
  b.grid_theta = 8;
  b.grid_axial = 5;
  b.length = 20e-3;
  b.cells_per_patch_theta = cells;
  b.cells_per_patch_axial = cells;
  b.radial_cells = cells;
  SolidModel model(b);
  std::vector<double> p(b.grid().size(), 0.0);
  const int mid = b.grid_theta * (b.grid_axial / 2);
  p[mid] = 1e6;
  return model.surface_displacement(p, 0.0)[mid];
}

}  // namespace

TEST(ElasticOperator, PatchResponseConvergesWithTheSolidMesh) {
  // 1, 2, 4 Q2 cells per patch edge (and through the wall). The load jumps at the patch
  // edges, where the displacement behaves as x log x (a step traction on an elastic
  // surface), so the energy error falls only as h^½; the patch mean of the normal
  // displacement is a functional of the solution and converges at least as h (twice the
  // energy rate). Observed order 1.39 (1 → 2 → 4); asserted above 1.0, the finest change
  // below 5 % of the value (observed 2.9 %).
  const double d1 = patch_self_response(1);
  const double d2 = patch_self_response(2);
  const double d4 = patch_self_response(4);
  const double order = std::log2(std::abs(d2 - d1) / std::abs(d4 - d2));
  RecordProperty("observed_order", std::to_string(order));
  EXPECT_GT(order, 1.0) << d1 << " " << d2 << " " << d4;
  EXPECT_LT(std::abs(d4 - d2) / std::abs(d4), 0.05);
}

namespace {

// The bore's displacement at one point (θ = 0.3, mid-length) under the smooth field
// p = p0 (1 + cos θ) sin(π s / L), on an n_theta × n_axial grid over one solid mesh (32 × 16
// Q2 cells on the surface): the grid's error alone (patch means, bilinear read-back).
double smooth_point_response(int n_theta, int n_axial) {
  BodySpec b = small_bushing();
  b.length = 16e-3;
  b.grid_theta = n_theta;
  b.grid_axial = n_axial;
  b.cells_per_patch_theta = 32 / n_theta;
  b.cells_per_patch_axial = 16 / n_axial;
  b.radial_cells = 2;
  SolidModel model(b);
  const pg::elastic::SurfaceGrid g = b.grid();
  // Patch means of the field, exact: (1 + mean cos) × mean sin.
  std::vector<double> p(g.size());
  const double p0 = 50e6;
  for (int l = 0; l < g.n_axial; ++l) {
    const double s0 = l * g.ds();
    const double ms = (std::cos(std::numbers::pi * s0 / b.length) -
                       std::cos(std::numbers::pi * (s0 + g.ds()) / b.length)) *
                      b.length / (std::numbers::pi * g.ds());
    for (int k = 0; k < g.n_theta; ++k) {
      const double t0 = k * g.dtheta();
      const double mc = (std::sin(t0 + g.dtheta()) - std::sin(t0)) / g.dtheta();
      p[k + g.n_theta * l] = p0 * (1 + mc) * ms;
    }
  }
  const std::vector<double> delta = model.surface_displacement(p, 0.0);
  pg::elastic::SurfaceTransfer t(g, 2, 2);
  const std::vector<double> theta{0.3, 3.0};
  const std::vector<double> s{0.5 * b.length, 0.6 * b.length};
  std::vector<double> film(4);
  t.to_film(delta, theta, s, film);
  return film[0];
}

}  // namespace

TEST(ElasticOperator, SurfaceDisplacementConvergesWithTheSurfaceGrid) {
  // 8 × 4 → 16 × 8 → 32 × 16 patches on one solid mesh. Patch means and bilinear
  // read-back are second order; the patch-constant load differs from the smooth one by a
  // zero-mean dipole on every patch, whose responses through the surface's 1/r Green
  // function sum to h² log(1/h). That predicts an observed order of 1.58 between these grids
  // (4 ln 8 / ln 16 = 3.0 per halving); observed 1.54 (the same with a twice finer solid
  // mesh, so it is the grid's); asserted above 1.4.
  const double d1 = smooth_point_response(8, 4);
  const double d2 = smooth_point_response(16, 8);
  const double d3 = smooth_point_response(32, 16);
  const double order = std::log2(std::abs(d2 - d1) / std::abs(d3 - d2));
  RecordProperty("observed_order", std::to_string(order));
  EXPECT_GT(order, 1.4) << d1 << " " << d2 << " " << d3;
}
