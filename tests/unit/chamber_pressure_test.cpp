// docs/model.md §7: chamber pressure profile and table.
#include "pump/chamber_pressure.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

namespace io = pg::io;
namespace pump = pg::pump;

namespace {
constexpr double kDeg = std::numbers::pi / 180.0;
constexpr double kPressureTol = 1e-6;  // Pa, on values of ~1e7 Pa: rounding only

io::ChamberSpec profile() {
  io::ChamberSpec s;
  s.model = io::ChamberModel::kProfile;
  s.low_pressure = 0.1e6;
  s.high_pressure = 16e6;
  s.rise_start = 0;
  s.rise_end = 10 * kDeg;
  s.fall_start = 175 * kDeg;
  s.fall_end = 185 * kDeg;
  return s;
}
}  // namespace

TEST(ChamberPressure, ProfileWithHalfCosineRamps) {
  const pump::ChamberPressure p(profile());
  EXPECT_NEAR(p(0.0), 0.1e6, kPressureTol);
  EXPECT_NEAR(p(5 * kDeg), 0.5 * (0.1e6 + 16e6), kPressureTol);  // ramp midpoint
  EXPECT_NEAR(p(10 * kDeg), 16e6, kPressureTol);
  EXPECT_NEAR(p(90 * kDeg), 16e6, kPressureTol);
  EXPECT_NEAR(p(180 * kDeg), 0.5 * (0.1e6 + 16e6), kPressureTol);
  EXPECT_NEAR(p(185 * kDeg), 0.1e6, kPressureTol);
  EXPECT_NEAR(p(300 * kDeg), 0.1e6, kPressureTol);
  // Periodic, and continuous with zero slope at the ramp ends.
  EXPECT_NEAR(p(2 * std::numbers::pi + 5 * kDeg), p(5 * kDeg), kPressureTol);
  EXPECT_NEAR(p(-355 * kDeg), p(5 * kDeg), kPressureTol);
  const double d = 1e-7;
  EXPECT_NEAR(p(10 * kDeg - d), p(10 * kDeg + d), 1.0);
  EXPECT_NEAR(p(175 * kDeg - d), p(175 * kDeg + d), 1.0);
}

TEST(ChamberPressure, ProfileRampMayStartBeforeODC) {
  io::ChamberSpec s = profile();
  s.rise_start = -10 * kDeg;
  s.rise_end = 10 * kDeg;
  const pump::ChamberPressure p(s);
  EXPECT_NEAR(p(0.0), 0.5 * (0.1e6 + 16e6), kPressureTol);
  EXPECT_NEAR(p(350 * kDeg), 0.1e6, kPressureTol);
}

TEST(ChamberPressure, TableInterpolatesPeriodically) {
  io::ChamberSpec s;
  s.model = io::ChamberModel::kTable;
  s.table.shaft_angle = {10 * kDeg, 100 * kDeg, 190 * kDeg};
  s.table.pressure = {1e6, 16e6, 1e6};
  const pump::ChamberPressure p(s);
  EXPECT_NEAR(p(10 * kDeg), 1e6, kPressureTol);
  EXPECT_NEAR(p(55 * kDeg), 8.5e6, kPressureTol);
  EXPECT_NEAR(p(190 * kDeg), 1e6, kPressureTol);
  EXPECT_NEAR(p(300 * kDeg), 1e6, kPressureTol);  // last row to first row + 360°: both 1 MPa
  s.table.pressure = {2e6, 16e6, 1e6};
  const pump::ChamberPressure q(s);
  // Between 190° (1 MPa) and 370° (2 MPa): linear across the wrap.
  EXPECT_NEAR(q(280 * kDeg), 1.5e6, kPressureTol);
  EXPECT_NEAR(q(0.0), 1e6 + 1e6 * (170.0 / 180.0), 1e-3);
}
