#include "tribology/contact.hpp"

#include <array>
#include <cmath>
#include <numbers>

namespace pg::tribology {

double f52_fit(double H) {
  if (H >= 4.0) return 0.0;
  return 4.4086e-5 * std::pow(4.0 - H, 6.804);
}

namespace {

// 20-point Gauss–Legendre nodes and weights on [−1, 1] (positive half; symmetric).
constexpr std::array<double, 10> kGlNodes = {
    0.0765265211334973, 0.2277858511416451, 0.3737060887154195, 0.5108670019508271,
    0.6360536807265150, 0.7463319064601508, 0.8391169718222188, 0.9122344282513259,
    0.9639719272779138, 0.9931285991850949};
constexpr std::array<double, 10> kGlWeights = {
    0.1527533871307258, 0.1491729864726037, 0.1420961093183820, 0.1316886384491766,
    0.1181945319615184, 0.1019301198172404, 0.0832767415767048, 0.0626720483341091,
    0.0406014298003869, 0.0176140071391521};

}  // namespace

double greenwood_tripp_integral(double n, double H) {
  // With s = H + u²: F_n = (2π)^(−1/2) ∫_0^∞ 2 u^(2n+1) exp(−(H+u²)²/2) du, a smooth integrand.
  // The exponent exceeds 40 (integrand < 4e−18 of its peak scale) once H + u² > 9, so the
  // upper limit is u_max = sqrt(max(9 − H, 0) + 1); beyond the peak the decay is Gaussian.
  const double u_max = std::sqrt(std::max(9.0 - H, 0.0) + 1.0);
  constexpr int kPanels = 64;
  const double width = u_max / kPanels;
  double sum = 0.0;
  for (int panel = 0; panel < kPanels; ++panel) {
    const double mid = (panel + 0.5) * width;
    for (std::size_t k = 0; k < kGlNodes.size(); ++k) {
      for (double sign : {-1.0, 1.0}) {
        const double u = mid + sign * 0.5 * width * kGlNodes[k];
        const double s = H + u * u;
        sum += kGlWeights[k] * 2.0 * std::pow(u, 2.0 * n + 1.0) * std::exp(-0.5 * s * s);
      }
    }
  }
  return sum * 0.5 * width / std::sqrt(2.0 * std::numbers::pi);
}

namespace {

constexpr double kTableMinH = -1.0;
constexpr double kTableMaxH = 8.0;
constexpr double kTableStep = 0.01;
constexpr int kTableSize = 901;  // (kTableMaxH − kTableMinH)/kTableStep + 1

struct F52Table {
  std::array<double, kTableSize> log_f{};
  std::array<double, kTableSize> dlog_f{};  // d(log F)/dH = −F_{3/2} · (5/2) / F_{5/2}
  F52Table() {
    for (int i = 0; i < kTableSize; ++i) {
      const double H = kTableMinH + i * kTableStep;
      const double f = greenwood_tripp_integral(2.5, H);
      // dF_n/dH = −n F_{n−1}, exact by differentiating under the integral.
      const double df = -2.5 * greenwood_tripp_integral(1.5, H);
      log_f[static_cast<std::size_t>(i)] = std::log(f);
      dlog_f[static_cast<std::size_t>(i)] = df / f;
    }
  }
};

const F52Table& f52_table() {
  static const F52Table table;
  return table;
}

}  // namespace

double f52_exact(double H) {
  if (H > kTableMaxH) return 0.0;
  if (H < kTableMinH) return greenwood_tripp_integral(2.5, H);
  const F52Table& t = f52_table();
  const double x = (H - kTableMinH) / kTableStep;
  int i = static_cast<int>(x);
  if (i >= kTableSize - 1) i = kTableSize - 2;
  const double s = x - i;
  const auto a = static_cast<std::size_t>(i);
  const double y0 = t.log_f[a];
  const double y1 = t.log_f[a + 1];
  const double m0 = t.dlog_f[a] * kTableStep;
  const double m1 = t.dlog_f[a + 1] * kTableStep;
  const double s2 = s * s;
  const double s3 = s2 * s;
  const double y = (2 * s3 - 3 * s2 + 1) * y0 + (s3 - 2 * s2 + s) * m0 + (-2 * s3 + 3 * s2) * y1 +
                   (s3 - s2) * m1;
  return std::exp(y);
}

double f52(double H, F52Form form) { return form == F52Form::kFit ? f52_fit(H) : f52_exact(H); }

double composite_modulus(double E1, double nu1, double E2, double nu2) {
  return 2.0 / ((1.0 - nu1 * nu1) / E1 + (1.0 - nu2 * nu2) / E2);
}

double asperity_pressure(double h, double sigma, double contact_modulus, F52Form form) {
  if (sigma <= 0.0) return 0.0;
  return contact_modulus * f52(h / sigma, form);
}

}  // namespace pg::tribology
