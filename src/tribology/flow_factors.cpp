#include "tribology/flow_factors.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

#include <fmt/format.h>

namespace pg::tribology {

namespace {

// docs/model.md §4 table (Patir & Cheng 1978, 1979), one row per Peklenik number.
constexpr std::array<FactorCoefficients, 7> kTable = {{
    {1.0 / 9.0, 1.48, 0.42, 1.0, 2.046, 1.12, 0.78, 0.03, 1.856, 14.1, 2.45, 2.30, 0.10, 1.51,
     0.52},
    {1.0 / 6.0, 1.38, 0.42, 1.0, 1.962, 1.08, 0.77, 0.03, 1.754, 13.4, 2.42, 2.30, 0.10, 1.51,
     0.54},
    {1.0 / 3.0, 1.18, 0.42, 0.75, 1.858, 1.01, 0.76, 0.03, 1.561, 12.3, 2.32, 2.30, 0.10, 1.47,
     0.58},
    {1.0, 0.90, 0.56, 0.5, 1.899, 0.98, 0.92, 0.05, 1.126, 11.1, 2.31, 2.38, 0.11, 1.40, 0.66},
    {3.0, 0.225, 1.5, 0.5, 1.560, 0.85, 1.13, 0.08, 0.556, 9.8, 2.25, 2.80, 0.18, 0.98, 0.79},
    {6.0, 0.520, 1.5, 0.5, 1.290, 0.62, 1.09, 0.08, 0.388, 10.1, 2.25, 2.90, 0.18, 0.97, 0.91},
    {9.0, 0.870, 1.5, 0.5, 1.011, 0.54, 1.07, 0.08, 0.295, 8.7, 2.15, 2.97, 0.18, 0.73, 0.91},
}};

// φx for the row's own γ_s (docs/model.md §4): 1 − C e^(−rH) for γ_s ≤ 1, 1 + C H^(−r) above.
double flow_factor_row(double H, const FactorCoefficients& c) {
  const double h = std::max(H, c.h_min_flow);
  if (c.gamma_s <= 1.0) return 1.0 - c.C * std::exp(-c.r * h);
  return 1.0 + c.C * std::pow(h, -c.r);
}

}  // namespace

int peklenik_index(double gamma_s) {
  for (std::size_t i = 0; i < kPeklenikNumbers.size(); ++i) {
    if (std::abs(gamma_s - kPeklenikNumbers[i]) <= 1e-3 * kPeklenikNumbers[i]) {
      return static_cast<int>(i);
    }
  }
  return -1;
}

const FactorCoefficients& coefficients(double gamma_s) {
  const int i = peklenik_index(gamma_s);
  if (i < 0) {
    throw std::invalid_argument(fmt::format(
        "Peklenik number {} is not tabulated; use one of 1/9, 1/6, 1/3, 1, 3, 6, 9", gamma_s));
  }
  return kTable[static_cast<std::size_t>(i)];
}

double pressure_flow_x(double H, const FactorCoefficients& c) { return flow_factor_row(H, c); }

double pressure_flow_y(double H, const FactorCoefficients& c) {
  // φy(H, γ_s) = φx(H, 1/γ_s): the row of the reciprocal Peklenik number.
  return flow_factor_row(H, coefficients(1.0 / c.gamma_s));
}

double shear_flow(double H, const FactorCoefficients& c) {
  const double h = std::max(H, kShearFitMinH);
  if (h <= 5.0) return c.A1 * std::pow(h, c.a1) * std::exp(-c.a2 * h + c.a3 * h * h);
  return c.A2 * std::exp(-0.25 * h);
}

double shear_flow_derivative(double H, const FactorCoefficients& c) {
  if (H < kShearFitMinH) return 0.0;
  if (H <= 5.0) {
    return shear_flow(H, c) * (c.a1 / H - c.a2 + 2.0 * c.a3 * H);
  }
  return -0.25 * c.A2 * std::exp(-0.25 * H);
}

namespace {

// Φf for large H by its series in 1/z (z = H/3): the closed form for H > 3 subtracts terms
// of size z^5 to leave a value near 1, losing all precision for large z. Expanding
// ln((z+1)/(z−1)) = 2 Σ w^(2k+1)/(2k+1), w = 1/z, gives Φf = −(35/16) Σ_{k≥3} a_k z^(6−2k)
// with a_k = Σ_j c_j/(2(k−j)+1), c = (1, −3, 3, −1); a_3 = −16/35 makes the leading term 1,
// and the next is 1/(9 z²).
double shear_stress_f_series(double z) {
  constexpr double c[4] = {1.0, -3.0, 3.0, -1.0};
  const double w2 = 1.0 / (z * z);
  double sum = 0.0;
  double power = 1.0;  // z^(6−2k) for k = 3
  for (int k = 3; k < 24; ++k) {
    double a_k = 0.0;
    for (int j = 0; j < 4; ++j) a_k += c[j] / (2.0 * (k - j) + 1.0);
    sum += a_k * power;
    power *= w2;
  }
  return -35.0 / 16.0 * sum;
}

constexpr double kShearStressSeriesMinH = 12.0;  // z ≥ 4: 21 terms reach 1e−24

}  // namespace

double shear_stress_f(double H) {
  const double h = std::max(H, kShearFitMinH);
  const double z = h / 3.0;
  if (h > kShearStressSeriesMinH) return shear_stress_f_series(z);
  const double w = 1.0 - z * z;
  const double w3 = w * w * w;
  if (h <= 3.0) {
    const double poly =
        -55.0 + z * (132.0 + z * (345.0 + z * (-160.0 + z * (-405.0 + z * (60.0 + 147.0 * z)))));
    return 35.0 / 32.0 * z * (w3 * std::log(300.0 * (1.0 + z)) + poly / 60.0);
  }
  return 35.0 / 32.0 * z *
         (w3 * std::log((z + 1.0) / (z - 1.0)) + z / 15.0 * (66.0 + z * z * (30.0 * z * z - 80.0)));
}

double shear_stress_fs(double H, const FactorCoefficients& c) {
  if (H >= 7.0) return 0.0;
  const double h = std::max(H, kShearFitMinH);
  return c.A3 * std::pow(h, c.a4) * std::exp(-c.a5 * h + c.a6 * h * h);
}

double shear_stress_fp(double H, const FactorCoefficients& c) {
  const double h = std::max(H, kShearFitMinH);
  return 1.0 - c.D * std::exp(-c.s * h);
}

double contact_factor(double H) {
  if (H >= 3.0) return 1.0;
  const double h = std::max(H, 0.0);
  return std::exp(-0.6912 + h * (0.782 + h * (-0.304 + h * 0.0401)));
}

double mean_gap_ratio(double H) {
  const double cdf = 0.5 * std::erfc(-H / std::numbers::sqrt2);
  const double pdf = std::exp(-0.5 * H * H) / std::sqrt(2.0 * std::numbers::pi);
  return H * cdf + pdf;
}

double variance_ratio_difference(double sigma_piston, double sigma_bore) {
  const double var = sigma_piston * sigma_piston + sigma_bore * sigma_bore;
  if (var <= 0.0) return 0.0;
  return (sigma_piston * sigma_piston - sigma_bore * sigma_bore) / var;
}

double composite_roughness(double sigma_piston, double sigma_bore) {
  return std::hypot(sigma_piston, sigma_bore);
}

}  // namespace pg::tribology
