// Closed forms of linear elasticity for the solid bodies' verification (docs/model.md §13).
#pragma once

namespace pg::elastic {

/// An isotropic linear-elastic material.
struct Material {
  double youngs_modulus = 0;     // [Pa]
  double poisson_ratio = 0;      // [1]
  double lame_lambda() const;    // λ = E ν / ((1 + ν)(1 − 2ν)) [Pa]
  double shear_modulus() const;  // μ = E / (2 (1 + ν)) [Pa]
};

/// A thick-walled cylinder: inner radius a, outer radius b (a < b).
struct ThickCylinder {
  double inner_radius = 0;  // a [m]
  double outer_radius = 0;  // b [m]
  Material material;
};

/// Lamé (docs/model.md §13): the radial displacement u_r(r) [m] (positive outward) of a
/// thick-walled cylinder in plane strain under a uniform internal pressure p [Pa], its outer
/// surface fixed (u(b) = 0): u = A r + B / r with B = −A b² and
/// σ_rr(a) = 2(λ + μ) A − 2 μ B / a² = −p.
double lame_radial_displacement(const ThickCylinder& c, double pressure, double r);

}  // namespace pg::elastic
