#include "elastic/lame.hpp"

namespace pg::elastic {

double Material::lame_lambda() const {
  return youngs_modulus * poisson_ratio / ((1.0 + poisson_ratio) * (1.0 - 2.0 * poisson_ratio));
}

double Material::shear_modulus() const { return youngs_modulus / (2.0 * (1.0 + poisson_ratio)); }

double lame_radial_displacement(const ThickCylinder& c, double pressure, double r) {
  const double a = c.inner_radius;
  const double b = c.outer_radius;
  const double lambda = c.material.lame_lambda();
  const double mu = c.material.shear_modulus();
  // σ_rr(a) = 2(λ + μ) A + 2 μ A b² / a² = −p
  const double A = -pressure / (2.0 * (lambda + mu) + 2.0 * mu * b * b / (a * a));
  const double B = -A * b * b;
  return A * r + B / r;
}

}  // namespace pg::elastic
