// Pressure-dependent viscosity laws μ(p) of the oil (docs/model.md §13): the paper's constant,
// Barus and Roelands. Plain functions of the gauge pressure; the elastohydrodynamic film
// (issue 17) evaluates them node by node. Negative pressures (none survive the cavitation
// condition) are treated as 0.
#pragma once

#include <limits>
#include <vector>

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

/// The reduced pressure q(p) = ∫_0^p μ0/μ̂(p') dp' of a pressure-only viscosity, μ̂ = min(μ,
/// cap μ0) (docs/theory.md, reduced pressure): μ0/μ̂(p) ∇p = ∇q, so the Reynolds equation in q
/// is the constant-viscosity one with μ0, and p = P(q) node by node. Strictly increasing and
/// unbounded (slope 1/cap above the cap), so P is defined for every q. q = p for p ≤ 0 (the
/// laws treat a negative gauge pressure as 0). Constant law: the identity, exactly.
/// Barus: q = (1 − e^(−αp))/α in closed form. Roelands: a cubic Hermite table in p on
/// kRoelandsKnots uniform intervals up to the cap (values by 5-point Gauss–Legendre of
/// μ0/μ per interval, slopes exact); P by Newton on the same cubic, so P(Q(p)) = p to
/// round-off and P' = 1/Q' of the one interpolant.
class ReducedPressure {
 public:
  static constexpr int kRoelandsKnots = 4096;
  ReducedPressure() = default;  // the identity
  ReducedPressure(const Viscosity& law, double cap);

  bool identity() const { return kind_ == Kind::kIdentity; }
  /// q = Q(p) [Pa].
  double reduced(double p) const;
  /// p = P(q) [Pa], the inverse of reduced().
  double pressure(double q) const;
  /// dP/dq = μ̂(P(q))/μ0 [1].
  double slope(double q) const;
  /// slope(q) given p = pressure(q) already (the film's nodes need both): the same value
  /// bit for bit, without inverting the table a second time.
  double slope_at(double q, double p) const;
  /// The largest fraction f of a change dq > 0 of q at a node (q, p = P(q), slope = P'(q)),
  /// at most `upper`, along which the pressure rises by no more than
  /// max(growth f slope dq, rise p) + slack [Pa]: `upper` when it rises no more there, else
  /// the bisection's lower end after 12 halvings of [0, upper] (so the bound holds at the
  /// result, within upper/4096 of the largest such f where the rise is monotone in f). The
  /// coupled solver's piezoviscous step limit (docs/theory.md).
  double step_fraction(double q, double p, double slope, double dq, double upper, double growth,
                       double rise, double slack) const;
  /// The pressure above which μ̂ is at its cap, and q there [Pa] (+∞ for the identity). The
  /// law's own q(∞) is finite (Barus 1/α, Roelands 58.47 MPa for the baseline's oil) and
  /// barely above cap_reduced(): a film whose q exceeds it has no finite pressure but for
  /// the cap (the piezoviscous limit, docs/theory.md).
  double cap_pressure() const {
    return identity() ? std::numeric_limits<double>::infinity() : p_cap_;
  }
  double cap_reduced() const {
    return identity() ? std::numeric_limits<double>::infinity() : q_cap_;
  }

 private:
  enum class Kind { kIdentity, kBarus, kTable };
  // One Hermite interval of the table: q and dq/dp at t = (p − p_k)/h ∈ [0, 1].
  double table_value(int k, double t) const;
  double table_derivative(int k, double t) const;  // dq/dp

  Kind kind_ = Kind::kIdentity;
  double alpha_ = 0;  // Barus α
  double p_cap_ = 0;  // μ̂ = cap μ0 above p_cap_
  double q_cap_ = 0;  // Q(p_cap_)
  double cap_ = 1;
  double step_ = 0;                      // table: p_{k+1} − p_k
  std::vector<double> q_knot_, s_knot_;  // table: q_k and dq/dp = μ0/μ(p_k)
};

/// The Poiseuille leakage of a concentric smooth gap of radius R, clearance c and length L
/// with p_DC at one end and 0 at the other, for a Barus oil (docs/model.md §13):
/// Q = 2π R c³ (1 − e^(−α p_DC)) / (12 μ0 α L), the constant-viscosity value when α = 0.
double barus_concentric_leakage(double radius, double clearance, double length, double mu0,
                                double alpha, double p_dc);

/// The oil's limiting shear stress (docs/model.md §13, shear limit: an addition to the source
/// model): the viscous shear stress on a surface cannot exceed τ_L(p) = τ_L0 + Λ max(p, 0) (Bair &
/// Winer 1979), the plastic-like limit a lubricant reaches in a thin, highly loaded film.
/// The limit is on the magnitude of the shear vector; its direction stays the viscous one.
/// Off (the paper's, and the default) when `enabled` is false.
struct ShearLimit {
  bool enabled = false;
  double stress = 0;  // τ_L0 [Pa]
  double slope = 0;   // Λ [1]

  /// τ_L(p) [Pa].
  double at(double p) const { return stress + slope * (p > 0 ? p : 0.0); }
};

/// A shear vector (τ_x, τ_y) [Pa] limited to τ_L(p) in magnitude, and the derivatives the
/// velocity Jacobian needs: ∂τ_lim/∂τ (the 2 × 2 matrix, row-major: the identity where the
/// limit is not reached, (τ_L/|τ|)(I − τ̂ τ̂ᵀ) where it is) and ∂τ_lim/∂p (0, or Λ τ̂ where
/// the limit is reached at a positive pressure).
struct LimitedShear {
  double tau_x = 0;
  double tau_y = 0;
  bool limited = false;
  double d_dtau[4] = {1.0, 0.0, 0.0, 1.0};
  double d_dp[2] = {0.0, 0.0};
};
LimitedShear limit_shear(const ShearLimit& limit, double tau_x, double tau_y, double p);

}  // namespace pg::tribology
