#include "pump/chamber_pressure.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace pg::pump {

namespace {
constexpr double kTwoPi = 2.0 * std::numbers::pi;

// Half-cosine blend from 0 at s = 0 to 1 at s = 1.
double half_cosine(double s) { return 0.5 * (1.0 - std::cos(std::numbers::pi * s)); }
}  // namespace

ChamberPressure::ChamberPressure(const io::ChamberSpec& spec) : spec_(spec) {}

double ChamberPressure::operator()(double shaft_angle) const {
  if (spec_.model == io::ChamberModel::kProfile) {
    // Map φ into [rise_start, rise_start + 2π).
    double phi = std::fmod(shaft_angle - spec_.rise_start, kTwoPi);
    if (phi < 0) phi += kTwoPi;
    phi += spec_.rise_start;
    const double lo = spec_.low_pressure;
    const double hi = spec_.high_pressure;
    if (phi < spec_.rise_end) {
      return lo + (hi - lo) *
                      half_cosine((phi - spec_.rise_start) / (spec_.rise_end - spec_.rise_start));
    }
    if (phi <= spec_.fall_start) return hi;
    if (phi < spec_.fall_end) {
      return hi + (lo - hi) *
                      half_cosine((phi - spec_.fall_start) / (spec_.fall_end - spec_.fall_start));
    }
    return lo;
  }
  const auto& a = spec_.table.shaft_angle;
  const auto& p = spec_.table.pressure;
  const double first = a.front();
  double phi = std::fmod(shaft_angle - first, kTwoPi);
  if (phi < 0) phi += kTwoPi;
  phi += first;
  // Periodic linear interpolation; between the last row and the first row + 2π too.
  const auto it = std::upper_bound(a.begin(), a.end(), phi);
  if (it == a.end()) {
    const double a0 = a.back();
    const double a1 = first + kTwoPi;
    return p.back() + (p.front() - p.back()) * (phi - a0) / (a1 - a0);
  }
  const auto i = static_cast<std::size_t>(it - a.begin());
  const double a0 = a[i - 1];
  const double a1 = a[i];
  return p[i - 1] + (p[i] - p[i - 1]) * (phi - a0) / (a1 - a0);
}

}  // namespace pg::pump
