// The solid-mechanics kernel (elastic/cylinder_fe) against Lamé's closed form
// (docs/model.md §13, docs/verification.md): a thick-walled cylinder of the baseline's
// bushing size (a = 8 mm, b = 11 mm, brass) under a uniform internal pressure, outer surface
// fixed. The plane-strain slice is exact Lamé, so its error is the discretisation's alone and
// its observed order under refinement is asserted; the long cylinder with free ends is
// plane strain at mid-length, within 0.5 %.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "elastic/cylinder_fe.hpp"
#include "elastic/lame.hpp"

namespace {

using pg::elastic::CylinderEnds;
using pg::elastic::CylinderFeOptions;
using pg::elastic::ThickCylinder;

const ThickCylinder kBushing{8e-3, 11e-3, {100e9, 0.34}};
constexpr double kPressure = 100e6;  // 100 MPa: the order of the baseline's film peaks

// Q2 elements with a Q2 mapping of the curved surfaces: the displacement error falls as h³
// in L2; at the nodes it is superconvergent, and the worst nodal error of u_r on the inner
// surface was observed to fall at orders 3.7 and 3.9 (12 → 24 → 48 cells around). The
// bounds leave room for the first, pre-asymptotic step and catch a loss of one order.
constexpr double kQ2NodalOrderMin = 3.3;
constexpr double kQ2NodalOrderMax = 4.5;
// The acceptance bound for the long cylinder at mid-length.
constexpr double kLongCylinderTolerance = 0.005;

double worst_relative_error(const pg::elastic::CylinderFeResult& r) {
  const double exact = pg::elastic::lame_radial_displacement(kBushing, kPressure, r.radius);
  double worst = 0;
  for (double u : r.inner_radial_displacement) worst = std::max(worst, std::abs(u / exact - 1));
  return worst;
}

}  // namespace

TEST(ElasticLame, ClosedFormHoldsItsBoundaryConditions) {
  // u(b) = 0, and σ_rr(a) = −p from u = A r + B/r: a closed form that is itself right.
  const double b = kBushing.outer_radius;
  const double a = kBushing.inner_radius;
  const double h = 1e-9;
  const double u = pg::elastic::lame_radial_displacement(kBushing, kPressure, a);
  // u(b) = A b + B/b cancels to round-off of its two terms (each about |u(a)|): exactly 0
  // without fused multiply-adds, 1.8e-22 m with them (x86-64-v3, docs/performance.md).
  EXPECT_NEAR(pg::elastic::lame_radial_displacement(kBushing, kPressure, b), 0.0,
              1e-12 * std::abs(u));
  const double du = (pg::elastic::lame_radial_displacement(kBushing, kPressure, a + h) -
                     pg::elastic::lame_radial_displacement(kBushing, kPressure, a - h)) /
                    (2 * h);
  const double lambda = kBushing.material.lame_lambda();
  const double mu = kBushing.material.shear_modulus();
  const double sigma_rr = lambda * (du + u / a) + 2 * mu * du;
  EXPECT_NEAR(sigma_rr / -kPressure, 1.0, 1e-6);  // central difference with h = 1 nm
  EXPECT_GT(u, 0.0);                              // the bore grows under internal pressure
}

TEST(ElasticLame, PlaneStrainSliceConvergesAtTheObservedOrder) {
  std::vector<double> errors;
  for (unsigned level = 0; level < 3; ++level) {
    CylinderFeOptions o;
    o.length = kBushing.outer_radius - kBushing.inner_radius;
    o.axial_cells = 2;  // a vertex row of nodes at mid-length
    o.ends = CylinderEnds::kPlaneStrain;
    o.refinements = level;
    const auto r = pg::elastic::solve_pressurised_cylinder(kBushing, kPressure, o);
    errors.push_back(worst_relative_error(r));
    RecordProperty("error_level_" + std::to_string(level), std::to_string(errors.back()));
  }
  for (std::size_t k = 1; k < errors.size(); ++k) {
    const double order = std::log2(errors[k - 1] / errors[k]);
    EXPECT_GE(order, kQ2NodalOrderMin)
        << "refinement " << k << ": errors " << errors[k - 1] << " → " << errors[k];
    EXPECT_LE(order, kQ2NodalOrderMax) << "refinement " << k;
  }
  EXPECT_LT(errors.back(), 1e-5);  // 48 cells around, 44 064 unknowns: 2.2e-6 observed
}

TEST(ElasticLame, LongCylinderWithFreeEndsIsLameAtMidLength) {
  CylinderFeOptions o;
  o.length = 66e-3;  // the baseline's cylinder length, 22 wall thicknesses
  o.axial_cells = 22;
  o.ends = CylinderEnds::kFree;
  const auto r = pg::elastic::solve_pressurised_cylinder(kBushing, kPressure, o);
  EXPECT_LT(worst_relative_error(r), kLongCylinderTolerance);
}

TEST(ElasticLame, NoLoadNoDisplacementAndTheResponseIsLinear) {
  CylinderFeOptions o;
  o.length = kBushing.outer_radius - kBushing.inner_radius;
  o.axial_cells = 2;
  o.ends = CylinderEnds::kPlaneStrain;
  const auto zero = pg::elastic::solve_pressurised_cylinder(kBushing, 0.0, o);
  for (double u : zero.inner_radial_displacement) EXPECT_EQ(u, 0.0);
  const auto once = pg::elastic::solve_pressurised_cylinder(kBushing, kPressure, o);
  const auto twice = pg::elastic::solve_pressurised_cylinder(kBushing, 2 * kPressure, o);
  for (std::size_t k = 0; k < once.inner_radial_displacement.size(); ++k) {
    // Linear to round-off: one factorisation's solves of right-hand sides in ratio 2.
    EXPECT_NEAR(twice.inner_radial_displacement[k] / once.inner_radial_displacement[k], 2.0, 1e-12);
  }
}
