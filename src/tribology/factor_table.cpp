#include "tribology/factor_table.hpp"

#include <cmath>

namespace pg::tribology {

FactorTable::FactorTable(const FactorCoefficients& c)
    : coeffs_(&c), coeffs_y_(&coefficients(1.0 / c.gamma_s)) {
  cubic_.resize(static_cast<std::size_t>(kIntervals));
  const double step = 1.0 / kPerUnit;
  // Sample each branch strictly inside the interval at t = ε, 1/3, 2/3, 1 − ε; the tiny
  // inset keeps an endpoint sample on the interval's own side of a switch point.
  constexpr double kInset = 1e-9;
  const double ts[4] = {kInset, 1.0 / 3.0, 2.0 / 3.0, 1.0 - kInset};
  for (int k = 0; k < kIntervals; ++k) {
    std::array<std::array<double, 4>, kFunctions> samples{};
    for (int s = 0; s < 4; ++s) {
      const Factors f = exact((k + ts[s]) * step);
      const double v[kFunctions] = {f.phi_x, f.phi_y,  f.phi_c, f.dphi_s,
                                    f.phi_f, f.phi_fs, f.phi_fp};
      for (int fn = 0; fn < kFunctions; ++fn) {
        samples[static_cast<std::size_t>(fn)][static_cast<std::size_t>(s)] = v[fn];
      }
    }
    // Cubic through the four samples (Newton divided differences), expanded in t.
    for (int fn = 0; fn < kFunctions; ++fn) {
      const auto& y = samples[static_cast<std::size_t>(fn)];
      const double x0 = ts[0], x1 = ts[1], x2 = ts[2], x3 = ts[3];
      const double d01 = (y[1] - y[0]) / (x1 - x0);
      const double d12 = (y[2] - y[1]) / (x2 - x1);
      const double d23 = (y[3] - y[2]) / (x3 - x2);
      const double d012 = (d12 - d01) / (x2 - x0);
      const double d123 = (d23 - d12) / (x3 - x1);
      const double d0123 = (d123 - d012) / (x3 - x0);
      // p(t) = y0 + d01 (t−x0) + d012 (t−x0)(t−x1) + d0123 (t−x0)(t−x1)(t−x2)
      const double a3 = d0123;
      const double a2 = d012 - d0123 * (x0 + x1 + x2);
      const double a1 = d01 - d012 * (x0 + x1) + d0123 * (x0 * x1 + x0 * x2 + x1 * x2);
      const double a0 = y[0] - d01 * x0 + d012 * x0 * x1 - d0123 * x0 * x1 * x2;
      cubic_[static_cast<std::size_t>(k)][static_cast<std::size_t>(fn)] = {a0, a1, a2, a3};
    }
  }
}

Factors FactorTable::exact(double H) const {
  Factors f;
  f.phi_x = pressure_flow_x(H, *coeffs_);
  f.phi_y = pressure_flow_x(H, *coeffs_y_);
  f.phi_c = contact_factor(H);
  f.dphi_s = shear_flow_derivative(H, *coeffs_);
  f.phi_f = shear_stress_f(H);
  f.phi_fs = shear_stress_fs(H, *coeffs_);
  f.phi_fp = shear_stress_fp(H, *coeffs_);
  return f;
}

// The interval of H (clamped to 0 below H = 0) and t ∈ [0, 1) in it.
FactorTable::Cell FactorTable::cell(double H) const {
  const double x = H > 0.0 ? H * kPerUnit : 0.0;  // every factor is clamped below H = 0
  const int k = static_cast<int>(x);
  return {&cubic_[static_cast<std::size_t>(k)], x - k};
}

Factors FactorTable::values(const Cell& c) {
  const auto ev = [t = c.t](const std::array<double, 4>& a) {
    return a[0] + t * (a[1] + t * (a[2] + t * a[3]));
  };
  const auto& f = *c.cubics;
  return {ev(f[0]), ev(f[1]), ev(f[2]), ev(f[3]), ev(f[4]), ev(f[5]), ev(f[6])};
}

Factors FactorTable::at(double H) const {
  if (!(H < kMaxH)) return exact(H);
  return values(cell(H));
}

Factors FactorTable::at(double H, Factors& slope) const {
  if (!(H < kMaxH)) {
    constexpr double kDh = 1e-5;
    const Factors up = exact(H + kDh);
    const Factors dn = exact(H - kDh);
    const auto d = [](double a, double b) { return (a - b) / (2.0 * kDh); };
    slope = {d(up.phi_x, dn.phi_x),   d(up.phi_y, dn.phi_y), d(up.phi_c, dn.phi_c),
             d(up.dphi_s, dn.dphi_s), d(up.phi_f, dn.phi_f), d(up.phi_fs, dn.phi_fs),
             d(up.phi_fp, dn.phi_fp)};
    return exact(H);
  }
  const Cell c = cell(H);
  const double per_h = H > 0.0 ? kPerUnit : 0.0;  // dt/dH (0 where clamped)
  const auto dev = [t = c.t, per_h](const std::array<double, 4>& a) {
    return per_h * (a[1] + t * (2.0 * a[2] + 3.0 * t * a[3]));
  };
  const auto& f = *c.cubics;
  slope = {dev(f[0]), dev(f[1]), dev(f[2]), dev(f[3]), dev(f[4]), dev(f[5]), dev(f[6])};
  return values(c);
}

}  // namespace pg::tribology
