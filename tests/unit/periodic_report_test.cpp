// The diagnosis of runs that are not periodic (sim/periodic_report, docs/theory.md "Periodic
// orbits") on synthetic last revolutions whose answer is known: a non-periodic part
// z(t) = A g^t e^{2πi f t} (t in revolutions) at the inner edge on top of a periodic motion,
// and a change history that follows it.
#include "sim/periodic_report.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <numbers>
#include <vector>

namespace {

constexpr int kSamples = 72;  // per revolution (5°)

struct Synthetic {
  std::vector<pg::sim::TailSample> tail;
  std::vector<double> changes;
};

// Eight revolutions of z = A g^t e^{2πi f t}, and changes |z(k) − z(k−1)| / c at φ = 0.
Synthetic make(double growth, double freq, int revolutions = 12) {
  const double a = 1e-6, c = 15e-6;
  Synthetic s;
  auto z = [&](double t) {
    return a * std::pow(growth, t) * std::polar(1.0, 2 * std::numbers::pi * freq * t);
  };
  for (int k = 1; k <= revolutions; ++k) {
    s.changes.push_back(std::abs(z(k) - z(k - 1)) / c);
    if (k <= revolutions - pg::sim::kTailRevolutions) continue;
    for (int j = 0; j < kSamples; ++j) {
      const double phi = 2 * std::numbers::pi * j / kSamples;
      const double t = (k - 1) + static_cast<double>(j) / kSamples;
      pg::sim::TailSample ts;
      ts.revolution = k;
      ts.shaft_angle = phi;
      // The periodic part: a stroke-like motion of both edges.
      const std::complex<double> periodic(2e-6 * std::cos(phi), 3e-6 * std::sin(phi));
      const auto inner = periodic + z(t);
      const auto outer = periodic + 0.3 * z(t);
      ts.edges = {outer.real(), outer.imag(), inner.real(), inner.imag()};
      s.tail.push_back(ts);
    }
  }
  return s;
}

pg::io::Case tolerance_case() {
  pg::io::Case c;
  c.periodic.tolerance = 0.01;
  return c;
}

}  // namespace

TEST(PeriodicDiagnosis, OneRevolutionIsTooFewForATrend) {
  // periodic.max_revolutions = 1: one change, one kept revolution. Before, this read
  // "irregular: the change per revolution goes 0.000× a revolution".
  auto s = make(0.8, 0.0);
  s.changes.resize(1);
  std::vector<pg::sim::TailSample> one;
  for (const auto& t : s.tail) {
    if (t.revolution == s.tail.front().revolution) one.push_back(t);
  }
  const auto d = pg::sim::diagnose(tolerance_case(), s.changes, {}, one);
  EXPECT_EQ(d.kind, "too few revolutions") << d.text;
  EXPECT_NE(d.text.find("1 revolution(s) give no trend"), std::string::npos) << d.text;
  EXPECT_NE(d.text.find("periodic.max_revolutions"), std::string::npos) << d.text;
  // Two changes are a trend again.
  auto two = make(0.8, 0.0);
  two.changes.resize(2);
  EXPECT_NE(pg::sim::diagnose(tolerance_case(), two.changes, {}, one).kind, "too few revolutions");
}

TEST(PeriodicDiagnosis, GeometricDecayWithoutWhirlIsSlowConvergenceWithRevolutionsNeeded) {
  const auto s = make(0.8, 0.0);
  const auto d = pg::sim::diagnose(tolerance_case(), s.changes, {}, s.tail);
  EXPECT_EQ(d.kind, "slow convergence") << d.text;
  // The changes are exactly geometric: ρ = 0.8 to round-off.
  EXPECT_NEAR(d.contraction, 0.8, 1e-9);
  const int need = static_cast<int>(std::ceil(std::log(0.01 / s.changes.back()) / std::log(0.8)));
  EXPECT_EQ(d.revolutions_needed, need);
  EXPECT_EQ(d.end, "inner");
}

TEST(PeriodicDiagnosis, GrowingWhirlNamesFrequencyGrowthAndEnd) {
  const auto s = make(1.1, 0.3);
  const auto d = pg::sim::diagnose(tolerance_case(), s.changes, {}, s.tail);
  EXPECT_EQ(d.kind, "growing whirl") << d.text;
  // Frequency: the DFT scan's step is 0.005 of shaft speed; the window of 8 revolutions
  // resolves 1/8, and the peak of a growing sinusoid sits within a step of its frequency.
  EXPECT_NEAR(d.frequency_ratio, 0.3, 0.01);
  // Growth from the amplitudes of the last four revolutions, each the maximum over a
  // revolution of a growing signal after the mean's removal: within 2 %.
  EXPECT_NEAR(d.growth, 1.1, 0.02 * 1.1);
  EXPECT_EQ(d.end, "inner");
}

TEST(PeriodicDiagnosis, UndampedHalfSpeedAlternationIsPeriodDoubling) {
  const auto s = make(1.0, 0.5);
  const auto d = pg::sim::diagnose(tolerance_case(), s.changes, {}, s.tail);
  EXPECT_EQ(d.kind, "period doubling") << d.text;
}

TEST(PeriodicDiagnosis, ConstantAmplitudeWhirlIsSustained) {
  const auto s = make(1.0, 0.37);
  const auto d = pg::sim::diagnose(tolerance_case(), s.changes, {}, s.tail);
  EXPECT_EQ(d.kind, "sustained whirl") << d.text;
  EXPECT_NEAR(d.frequency_ratio, 0.37, 0.01);
  EXPECT_NEAR(d.growth, 1.0, 0.02);
}

TEST(PeriodicDiagnosis, DecayingHalfSpeedAlternationIsADecayingWhirl) {
  // A real negative multiplier −0.9: the motion alternates and decays (c = 10 µm's case).
  const auto s = make(0.9, 0.5);
  const auto d = pg::sim::diagnose(tolerance_case(), s.changes, {}, s.tail);
  EXPECT_EQ(d.kind, "decaying whirl") << d.text;
  EXPECT_NEAR(d.contraction, 0.9, 1e-9);
  EXPECT_GT(d.revolutions_needed, 0);
}
