#include "tribology/viscosity.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace pg::tribology {

namespace {

// Roelands' constant 9.67 belongs to μ in Pa s: ln μ∞ = −9.67 (μ∞ = 6.31e−5 Pa s).
constexpr double kRoelandsLnMuInf = 9.67;

}  // namespace

double Viscosity::at(double p) const {
  const double q = std::max(p, 0.0);
  switch (law) {
    case ViscosityLaw::kConstant:
      return mu0;
    case ViscosityLaw::kBarus:
      return mu0 * std::exp(alpha * q);
    case ViscosityLaw::kRoelands:
      return mu0 *
             std::exp((std::log(mu0) + kRoelandsLnMuInf) * (std::pow(1.0 + q / p_r, z) - 1.0));
  }
  return mu0;
}

double Viscosity::derivative(double p) const {
  if (p < 0) return 0.0;
  switch (law) {
    case ViscosityLaw::kConstant:
      return 0.0;
    case ViscosityLaw::kBarus:
      return alpha * at(p);
    case ViscosityLaw::kRoelands:
      return at(p) * (std::log(mu0) + kRoelandsLnMuInf) * z * std::pow(1.0 + p / p_r, z - 1.0) /
             p_r;
  }
  return 0.0;
}

double Viscosity::initial_coefficient() const {
  switch (law) {
    case ViscosityLaw::kConstant:
      return 0.0;
    case ViscosityLaw::kBarus:
      return alpha;
    case ViscosityLaw::kRoelands:
      return (std::log(mu0) + kRoelandsLnMuInf) * z / p_r;
  }
  return 0.0;
}

double barus_concentric_leakage(double radius, double clearance, double length, double mu0,
                                double alpha, double p_dc) {
  const double c3 = clearance * clearance * clearance;
  // (1 − e^(−α p)) / α → p as α → 0; expm1 keeps the small-α limit exact.
  const double pressure_term = alpha > 0 ? -std::expm1(-alpha * p_dc) / alpha : p_dc;
  return 2.0 * std::numbers::pi * radius * c3 * pressure_term / (12.0 * mu0 * length);
}

}  // namespace pg::tribology
