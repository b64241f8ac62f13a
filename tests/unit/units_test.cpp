#include "core/units.hpp"

#include <gtest/gtest.h>

#include <numbers>
#include <stdexcept>

namespace u = pg::units;

namespace {
// Unit factors are products of exact decimal powers; 1e-12 relative covers their rounding.
constexpr double kUnitTol = 1e-12;

void expect_quantity(const char* text, double si, u::Dimension d) {
  SCOPED_TRACE(text);
  const u::Quantity q = u::parse_quantity(text);
  EXPECT_NEAR(q.value_si, si, kUnitTol * std::abs(si));
  EXPECT_TRUE(q.dimension == d) << u::describe(q.dimension);
  EXPECT_TRUE(q.has_unit);
}
}  // namespace

TEST(Units, ParsesTheCaseFileUnits) {
  expect_quantity("8 mm", 8e-3, u::kLength);
  expect_quantity("0.015mm", 1.5e-5, u::kLength);
  expect_quantity("0.165 um", 1.65e-7, u::kLength);
  expect_quantity("0.165 µm", 1.65e-7, u::kLength);
  expect_quantity("7.05e-2 kg", 7.05e-2, u::kMass);
  expect_quantity("12 deg", 12.0 * std::numbers::pi / 180.0, u::kAngle);
  expect_quantity("1500 rpm", 1500.0 * 2.0 * std::numbers::pi / 60.0, u::kAngularVelocity);
  expect_quantity("157.08 rad/s", 157.08, u::kAngularVelocity);
  expect_quantity("0.03 Pa s", 0.03, u::kViscosity);
  expect_quantity("0.03 Pa*s", 0.03, u::kViscosity);
  expect_quantity("0.03 Pa·s", 0.03, u::kViscosity);
  expect_quantity("30 cP", 0.03, u::kViscosity);
  expect_quantity("30 mPa s", 0.03, u::kViscosity);
  expect_quantity("16 MPa", 16e6, u::kPressure);
  expect_quantity("160 bar", 16e6, u::kPressure);
  expect_quantity("210 GPa", 210e9, u::kPressure);
  expect_quantity("2.67e-5 kg m^2", 2.67e-5, u::kMomentOfInertia);
  expect_quantity("-9.81 m/s^2", -9.81, u::kAcceleration);
  expect_quantity("1500 1/s", 1500.0, u::kFrequency);
  expect_quantity("1e-7 s", 1e-7, u::kTime);
  expect_quantity("2 L/min", 2e-3 / 60.0, u::kFlowRate);
  expect_quantity("+1.3 m/s", 1.3, u::kVelocity);
}

TEST(Units, BareNumberHasNoUnit) {
  const u::Quantity q = u::parse_quantity("8");
  EXPECT_FALSE(q.has_unit);
  EXPECT_TRUE(q.dimension == u::kDimensionless);
  EXPECT_EQ(q.value_si, 8.0);
}

TEST(Units, RejectsMalformedText) {
  for (const char* bad :
       {"", "mm", "8 furlongs", "8 m//s", "8 /s", "8 m/", "8 m^x", "nan mm", "8 Gpa", "inf m"}) {
    SCOPED_TRACE(bad);
    EXPECT_THROW(u::parse_quantity(bad), std::invalid_argument);
  }
}

// Exponents are bounded before any arithmetic on them, so that no input can overflow the
// dimension's integers (undefined behaviour) or wrap round to a valid unit.
TEST(Units, HugeExponentsAreRejectedNotOverflowed) {
  for (const char* text :
       {"8 m^2147483647 m", "8 L^1000000000", "8 m^-2147483648", "8 m^2147483647 m^2147483647 m^3",
        "8 m^13", "8 m^12 m^12 m^12 m^12 m^12 m^12"}) {
    EXPECT_THROW(u::parse_quantity(text), std::invalid_argument) << text;
  }
  EXPECT_NO_THROW(u::parse_quantity("8 m^12"));
  EXPECT_EQ(u::parse_quantity("2 m^3").dimension.length, 3);
}

TEST(Units, HzIsNotAnAngularVelocity) {
  // rpm carries an angle, Hz does not: "1500 Hz" for a shaft speed is a dimension error.
  EXPECT_FALSE(u::parse_quantity("25 Hz").dimension == u::kAngularVelocity);
}

TEST(Units, FormatsInDisplayUnits) {
  EXPECT_EQ(u::format(8e-3, "mm", u::kLength), "8 mm");
  EXPECT_EQ(u::format(16e6, "MPa", u::kPressure), "16 MPa");
  EXPECT_EQ(u::format(1500.0 * 2.0 * std::numbers::pi / 60.0, "rpm", u::kAngularVelocity),
            "1500 rpm");
  EXPECT_THROW(u::format(1.0, "mm", u::kPressure), std::invalid_argument);
}

TEST(Units, DescribesDimensions) {
  EXPECT_EQ(u::describe(u::kLength), "length");
  EXPECT_EQ(u::describe(u::kPressure), "pressure");
  EXPECT_EQ(u::si_symbol(u::kMomentOfInertia), "kg m^2");
  EXPECT_EQ(u::si_symbol(u::kAcceleration), "m/s^2");
  EXPECT_EQ(u::si_symbol(u::kFrequency), "1/s");
}
