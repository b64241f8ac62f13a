// Pressure-dependent viscosity laws μ(p) of the oil (docs/model.md §13): the paper's constant,
// Barus and Roelands. Plain functions of the gauge pressure; the elastohydrodynamic film
// (issue 17) evaluates them node by node. Negative pressures (none survive the cavitation
// condition) are treated as 0.
#pragma once

namespace pg::tribology {

enum class ViscosityLaw {
  kConstant,  // μ = μ0
  kBarus,     // μ = μ0 exp(α p)
  kRoelands,  // μ = μ0 exp[(ln μ0 + 9.67)((1 + p/p_r)^Z − 1)], μ0 in Pa s
};

struct Viscosity {
  ViscosityLaw law = ViscosityLaw::kConstant;
  double mu0 = 0;       // μ0 at p = 0 [Pa s]
  double alpha = 0;     // Barus pressure-viscosity coefficient α [1/Pa]
  double p_r = 1.96e8;  // Roelands reference pressure [Pa]
  double z = 0.6;       // Roelands index Z [1]

  /// μ(p) [Pa s].
  double at(double p) const;
  /// dμ/dp [Pa s / Pa].
  double derivative(double p) const;
  /// The initial pressure-viscosity coefficient α* = d ln μ / dp at p = 0 [1/Pa]: α for
  /// Barus, (ln μ0 + 9.67) Z / p_r for Roelands, 0 for a constant viscosity.
  double initial_coefficient() const;
};

/// The Poiseuille leakage of a concentric smooth gap of radius R, clearance c and length L
/// with p_DC at one end and 0 at the other, for a Barus oil (docs/model.md §13):
/// Q = 2π R c³ (1 − e^(−α p_DC)) / (12 μ0 α L), the constant-viscosity value when α = 0.
double barus_concentric_leakage(double radius, double clearance, double length, double mu0,
                                double alpha, double p_dc);

}  // namespace pg::tribology
