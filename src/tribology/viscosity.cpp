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

ReducedPressure::ReducedPressure(const Viscosity& law, double cap) : cap_(cap) {
  if (law.law == ViscosityLaw::kConstant || (law.law == ViscosityLaw::kBarus && law.alpha == 0)) {
    return;  // the identity
  }
  if (law.law == ViscosityLaw::kBarus) {
    kind_ = Kind::kBarus;
    alpha_ = law.alpha;
    p_cap_ = std::log(cap) / alpha_;
    q_cap_ = -std::expm1(-alpha_ * p_cap_) / alpha_;
    return;
  }
  kind_ = Kind::kTable;
  // μ/μ0 = cap at (1 + p/p_r)^Z = 1 + ln(cap)/(ln μ0 + 9.67). With ln μ0 + 9.67 ≤ 0 (μ0 below
  // 6.3e−5 Pa s) Roelands' μ does not grow: the table then spans 10 GPa, linear beyond.
  const double a = std::log(law.mu0) + kRoelandsLnMuInf;
  p_cap_ = a > 0 ? law.p_r * (std::pow(1.0 + std::log(cap) / a, 1.0 / law.z) - 1.0) : 1e10;
  const int n = kRoelandsKnots;
  step_ = p_cap_ / n;
  q_knot_.assign(static_cast<std::size_t>(n) + 1, 0.0);
  s_knot_.assign(q_knot_.size(), 0.0);
  const auto inverse = [&](double p) { return law.mu0 / law.at(p); };
  // 5-point Gauss–Legendre on [0, 1].
  const double x[5] = {0.0469100770306680, 0.2307653449471585, 0.5, 0.7692346550528415,
                       0.9530899229693320};
  const double w[5] = {0.1184634425280945, 0.2393143352496832, 0.2844444444444444,
                       0.2393143352496832, 0.1184634425280945};
  for (int k = 0; k <= n; ++k) {
    const double p = k * step_;
    s_knot_[static_cast<std::size_t>(k)] = inverse(p);
    if (k == 0) continue;
    double sum = 0.0;
    for (int g = 0; g < 5; ++g) sum += w[g] * inverse(p - step_ + x[g] * step_);
    q_knot_[static_cast<std::size_t>(k)] = q_knot_[static_cast<std::size_t>(k) - 1] + step_ * sum;
  }
  q_cap_ = q_knot_.back();
  cap_ = 1.0 / s_knot_.back();  // the slope above the table continues the last knot's
}

double ReducedPressure::table_value(int k, double t) const {
  const auto i = static_cast<std::size_t>(k);
  const double t2 = t * t;
  const double t3 = t2 * t;
  return (2 * t3 - 3 * t2 + 1) * q_knot_[i] + (t3 - 2 * t2 + t) * step_ * s_knot_[i] +
         (-2 * t3 + 3 * t2) * q_knot_[i + 1] + (t3 - t2) * step_ * s_knot_[i + 1];
}

double ReducedPressure::table_derivative(int k, double t) const {
  const auto i = static_cast<std::size_t>(k);
  const double t2 = t * t;
  return ((6 * t2 - 6 * t) * q_knot_[i] + (-6 * t2 + 6 * t) * q_knot_[i + 1]) / step_ +
         (3 * t2 - 4 * t + 1) * s_knot_[i] + (3 * t2 - 2 * t) * s_knot_[i + 1];
}

double ReducedPressure::reduced(double p) const {
  if (kind_ == Kind::kIdentity || p <= 0) return p;
  if (p >= p_cap_) return q_cap_ + (p - p_cap_) / cap_;
  if (kind_ == Kind::kBarus) return -std::expm1(-alpha_ * p) / alpha_;
  const int n = static_cast<int>(q_knot_.size()) - 1;
  const int k = std::min(static_cast<int>(p / step_), n - 1);
  return table_value(k, p / step_ - k);
}

double ReducedPressure::pressure(double q) const {
  if (kind_ == Kind::kIdentity || q <= 0) return q;
  if (q >= q_cap_) return p_cap_ + (q - q_cap_) * cap_;
  if (kind_ == Kind::kBarus) return -std::log1p(-alpha_ * q) / alpha_;
  // The interval holding q, then Newton on its cubic (increasing: positive knot slopes on a
  // fine table), from the linear interpolant's t.
  const auto it = std::upper_bound(q_knot_.begin(), q_knot_.end(), q);
  const int n = static_cast<int>(q_knot_.size()) - 1;
  const int k = std::clamp(static_cast<int>(it - q_knot_.begin()) - 1, 0, n - 1);
  const auto i = static_cast<std::size_t>(k);
  double t = (q - q_knot_[i]) / (q_knot_[i + 1] - q_knot_[i]);
  for (int iter = 0; iter < 20; ++iter) {
    const double dt = (table_value(k, t) - q) / (step_ * table_derivative(k, t));
    t = std::clamp(t - dt, 0.0, 1.0);
    if (std::abs(dt) < 1e-15) break;
  }
  return (k + t) * step_;
}

double ReducedPressure::slope(double q) const {
  return slope_at(q, kind_ == Kind::kTable && q > 0 && q < q_cap_ ? pressure(q) : q);
}

double ReducedPressure::slope_at(double q, double p) const {
  if (kind_ == Kind::kIdentity || q <= 0) return 1.0;
  if (q >= q_cap_) return cap_;
  if (kind_ == Kind::kBarus) return 1.0 / (1.0 - alpha_ * q);
  const int n = static_cast<int>(q_knot_.size()) - 1;
  const int k = std::min(static_cast<int>(p / step_), n - 1);
  return 1.0 / table_derivative(k, p / step_ - k);
}

double ReducedPressure::step_fraction(double q, double p, double slope, double dq, double upper,
                                      double growth, double rise, double slack) const {
  const auto allows = [&](double f) {
    return pressure(q + f * dq) - p <= std::max(growth * slope * f * dq, rise * p) + slack;
  };
  if (allows(upper)) return upper;
  double lo = 0.0;
  double hi = upper;
  for (int k = 0; k < 12; ++k) {
    const double mid = 0.5 * (lo + hi);
    (allows(mid) ? lo : hi) = mid;
  }
  return lo;
}

double barus_concentric_leakage(double radius, double clearance, double length, double mu0,
                                double alpha, double p_dc) {
  const double c3 = clearance * clearance * clearance;
  // (1 − e^(−α p)) / α → p as α → 0; expm1 keeps the small-α limit exact.
  const double pressure_term = alpha > 0 ? -std::expm1(-alpha * p_dc) / alpha : p_dc;
  return 2.0 * std::numbers::pi * radius * c3 * pressure_term / (12.0 * mu0 * length);
}

LimitedShear limit_shear(const ShearLimit& limit, double tau_x, double tau_y, double p) {
  LimitedShear r;
  r.tau_x = tau_x;
  r.tau_y = tau_y;
  if (!limit.enabled) return r;
  const double lim = limit.at(p);
  const double mag = std::hypot(tau_x, tau_y);
  if (mag <= lim) return r;
  // |τ| > τ_L ≥ 0, so mag > 0: the unit vector is defined.
  const double ux = tau_x / mag;
  const double uy = tau_y / mag;
  const double f = lim / mag;
  r.limited = true;
  r.tau_x = lim * ux;
  r.tau_y = lim * uy;
  r.d_dtau[0] = f * (1.0 - ux * ux);
  r.d_dtau[1] = -f * ux * uy;
  r.d_dtau[2] = -f * uy * ux;
  r.d_dtau[3] = f * (1.0 - uy * uy);
  if (p > 0) {
    r.d_dp[0] = limit.slope * ux;
    r.d_dp[1] = limit.slope * uy;
  }
  return r;
}

}  // namespace pg::tribology
