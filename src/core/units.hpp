// Units at the edge: parsing "8 mm"-style quantities into SI and formatting SI values back.
// Everything inside pistongap is SI (m, kg, s, rad, Pa); conversions happen only here.
#pragma once

#include <array>
#include <string>
#include <string_view>

namespace pg::units {

/// Physical dimension as integer exponents of length, mass, time and plane angle.
/// Angle is kept as its own dimension so that "12 deg" cannot be given where a length is
/// expected, and rpm (angle/time) differs from Hz (1/time).
struct Dimension {
  int length = 0;
  int mass = 0;
  int time = 0;
  int angle = 0;
  friend constexpr bool operator==(const Dimension&, const Dimension&) = default;
};

Dimension operator*(Dimension a, Dimension b);
Dimension inverse(Dimension a);
Dimension power(Dimension a, int exponent);

inline constexpr Dimension kDimensionless{};
inline constexpr Dimension kLength{1, 0, 0, 0};
inline constexpr Dimension kMass{0, 1, 0, 0};
inline constexpr Dimension kTime{0, 0, 1, 0};
inline constexpr Dimension kAngle{0, 0, 0, 1};
inline constexpr Dimension kVelocity{1, 0, -1, 0};
inline constexpr Dimension kAcceleration{1, 0, -2, 0};
inline constexpr Dimension kAngularVelocity{0, 0, -1, 1};
inline constexpr Dimension kFrequency{0, 0, -1, 0};
inline constexpr Dimension kPressure{-1, 1, -2, 0};
inline constexpr Dimension kViscosity{-1, 1, -1, 0};
inline constexpr Dimension kForce{1, 1, -2, 0};
inline constexpr Dimension kMomentOfInertia{2, 1, 0, 0};
inline constexpr Dimension kArea{2, 0, 0, 0};
inline constexpr Dimension kFlowRate{3, 0, -1, 0};
inline constexpr Dimension kPower{2, 1, -3, 0};
inline constexpr Dimension kTorque{2, 1, -2, 0};

/// A human name for a dimension ("length", "pressure", ...) or its SI exponent form.
std::string describe(Dimension d);

/// The SI unit symbol of a dimension, e.g. "m", "Pa", "kg m^2", "rad/s".
std::string si_symbol(Dimension d);

/// A parsed unit expression: the SI value of one unit and its dimension.
struct Unit {
  double factor = 1.0;  // SI value of 1 of this unit
  Dimension dimension;
};

/// Parses a unit expression such as "mm", "Pa s", "kg m^2", "m/s^2", "rpm", "1/s", "µm".
/// Grammar: factors separated by spaces, '*' or '·'; one '/' divides by all that follows;
/// a factor is a symbol with an optional SI prefix and an optional '^' integer exponent.
/// Throws std::invalid_argument with a readable reason.
Unit parse_unit(std::string_view text);

/// A number with its unit, converted to SI.
struct Quantity {
  double value_si = 0.0;
  Dimension dimension;
  bool has_unit = false;  // false when the text was a bare number
};

/// Parses "8 mm", "-9.81 m/s^2", "1.5e-3m", "16 MPa". Throws std::invalid_argument.
Quantity parse_quantity(std::string_view text);

/// Converts an SI value to the given display unit (which must have dimension `d`).
double from_si(double value_si, std::string_view unit, Dimension d);

/// Formats an SI value in a display unit: "8 mm", "0.015 mm" (up to 6 significant digits).
std::string format(double value_si, std::string_view unit, Dimension d);

}  // namespace pg::units
