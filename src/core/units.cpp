#include "core/units.hpp"

#include <charconv>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <vector>

#include <fmt/format.h>

namespace pg::units {

Dimension operator*(Dimension a, Dimension b) {
  return {a.length + b.length, a.mass + b.mass, a.time + b.time, a.angle + b.angle};
}
Dimension inverse(Dimension a) { return {-a.length, -a.mass, -a.time, -a.angle}; }
Dimension power(Dimension a, int e) { return {a.length * e, a.mass * e, a.time * e, a.angle * e}; }

namespace {

struct Symbol {
  std::string_view name;
  double factor;
  Dimension dimension;
  bool prefixable;
};

constexpr double kPi = std::numbers::pi;

// Base symbols. Whole-token matches are tried before prefix + symbol, so "min", "h", "rpm"
// and "Pa" are never read as prefixed units.
const std::vector<Symbol>& symbols() {
  static const std::vector<Symbol> table = {
      {"m", 1.0, kLength, true},
      {"g", 1e-3, kMass, true},
      {"s", 1.0, kTime, true},
      {"min", 60.0, kTime, false},
      {"h", 3600.0, kTime, false},
      {"rad", 1.0, kAngle, true},
      {"deg", kPi / 180.0, kAngle, false},
      {"°", kPi / 180.0, kAngle, false},
      {"rev", 2.0 * kPi, kAngle, false},
      {"rpm", 2.0 * kPi / 60.0, kAngularVelocity, false},
      {"Hz", 1.0, kFrequency, true},
      {"Pa", 1.0, kPressure, true},
      {"bar", 1e5, kPressure, true},
      {"P", 0.1, kViscosity, true},  // poise; "cP" = centipoise
      {"N", 1.0, kForce, true},
      {"J", 1.0, kTorque, true},
      {"W", 1.0, kPower, true},
      {"L", 1e-3, {3, 0, 0, 0}, true},
  };
  return table;
}

struct Prefix {
  std::string_view name;
  double factor;
};

const std::vector<Prefix>& prefixes() {
  static const std::vector<Prefix> table = {
      {"G", 1e9},  {"M", 1e6},  {"k", 1e3},  {"c", 1e-2}, {"m", 1e-3},
      {"u", 1e-6}, {"µ", 1e-6}, {"μ", 1e-6}, {"n", 1e-9},
  };
  return table;
}

const Symbol* find_symbol(std::string_view name) {
  for (const auto& s : symbols()) {
    if (s.name == name) return &s;
  }
  return nullptr;
}

// Largest exponent magnitude of a unit factor ("m^3") and of a base dimension of the whole
// unit: far beyond any physical unit, and small enough that no sum or product of them can
// overflow an int.
constexpr int kMaxFactorExponent = 12;
constexpr int kMaxDimensionExponent = 64;

bool within_limits(const Dimension& d) {
  for (const int e : {d.length, d.mass, d.time, d.angle}) {
    if (e > kMaxDimensionExponent || e < -kMaxDimensionExponent) return false;
  }
  return true;
}

Unit parse_factor(std::string_view token) {
  int exponent = 1;
  if (auto caret = token.find('^'); caret != std::string_view::npos) {
    std::string_view exp_text = token.substr(caret + 1);
    auto [ptr, ec] = std::from_chars(exp_text.data(), exp_text.data() + exp_text.size(), exponent);
    if (ec != std::errc() || ptr != exp_text.data() + exp_text.size() || exp_text.empty()) {
      throw std::invalid_argument(fmt::format("bad exponent in unit factor \"{}\"", token));
    }
    if (exponent > kMaxFactorExponent || exponent < -kMaxFactorExponent) {
      throw std::invalid_argument(
          fmt::format("exponent in unit factor \"{}\" out of range (at most {} in magnitude)",
                      token, kMaxFactorExponent));
    }
    token = token.substr(0, caret);
  }
  if (token == "1") return {1.0, kDimensionless};
  const Symbol* symbol = find_symbol(token);
  double prefix_factor = 1.0;
  if (symbol == nullptr) {
    for (const auto& p : prefixes()) {
      if (token.size() > p.name.size() && token.substr(0, p.name.size()) == p.name) {
        const Symbol* s = find_symbol(token.substr(p.name.size()));
        if (s != nullptr && s->prefixable) {
          symbol = s;
          prefix_factor = p.factor;
          break;
        }
      }
    }
  }
  if (symbol == nullptr) {
    throw std::invalid_argument(fmt::format(
        "unknown unit \"{}\" (known: m, g, s, min, h, rad, deg, rev, rpm, Hz, Pa, bar, P, N, J, "
        "W, L with prefixes G M k c m u µ n, e.g. \"mm\", \"um\", \"MPa\", \"Pa s\", \"kg m^2\")",
        token));
  }
  return {std::pow(prefix_factor * symbol->factor, exponent), power(symbol->dimension, exponent)};
}

bool is_separator(char c) { return c == ' ' || c == '*' || c == '\t'; }

}  // namespace

Unit parse_unit(std::string_view text) {
  // Normalise the middle dot (U+00B7, two bytes in UTF-8) to a space.
  std::string normalised;
  normalised.reserve(text.size());
  for (std::size_t i = 0; i < text.size(); ++i) {
    if (static_cast<unsigned char>(text[i]) == 0xC2 && i + 1 < text.size() &&
        static_cast<unsigned char>(text[i + 1]) == 0xB7) {
      normalised.push_back(' ');
      ++i;
    } else {
      normalised.push_back(text[i]);
    }
  }
  Unit result;
  bool dividing = false;
  bool any = false;
  std::size_t i = 0;
  const std::string_view s = normalised;
  while (i < s.size()) {
    if (is_separator(s[i])) {
      ++i;
      continue;
    }
    if (s[i] == '/') {
      if (dividing) throw std::invalid_argument("a unit may contain at most one '/'");
      if (!any) throw std::invalid_argument("a unit may not start with '/' (write \"1/s\")");
      dividing = true;
      ++i;
      continue;
    }
    std::size_t j = i;
    while (j < s.size() && !is_separator(s[j]) && s[j] != '/') ++j;
    Unit factor = parse_factor(s.substr(i, j - i));
    if (dividing) {
      result.factor /= factor.factor;
      result.dimension = result.dimension * inverse(factor.dimension);
    } else {
      result.factor *= factor.factor;
      result.dimension = result.dimension * factor.dimension;
    }
    if (!within_limits(result.dimension)) {
      throw std::invalid_argument(fmt::format(
          "the unit's dimension exponents exceed {} in magnitude", kMaxDimensionExponent));
    }
    any = true;
    i = j;
  }
  if (!any) throw std::invalid_argument("empty unit");
  if (dividing && s.find_last_not_of(" \t") == s.rfind('/')) {
    throw std::invalid_argument("nothing follows '/' in the unit");
  }
  return result;
}

Quantity parse_quantity(std::string_view text) {
  std::size_t begin = text.find_first_not_of(" \t");
  if (begin == std::string_view::npos) throw std::invalid_argument("empty value");
  text = text.substr(begin);
  double value = 0.0;
  const char* first = text.data();
  const char* last = text.data() + text.size();
  if (!text.empty() && text[0] == '+') ++first;
  auto [ptr, ec] = std::from_chars(first, last, value);
  if (ec == std::errc::result_out_of_range) {
    throw std::invalid_argument(fmt::format("number out of range in \"{}\"", text));
  }
  if (ec != std::errc()) {
    throw std::invalid_argument(fmt::format("\"{}\" does not start with a number", text));
  }
  if (!std::isfinite(value)) {
    throw std::invalid_argument(fmt::format("\"{}\" is not a finite number", text));
  }
  std::string_view rest(ptr, static_cast<std::size_t>(last - ptr));
  std::size_t rest_begin = rest.find_first_not_of(" \t");
  if (rest_begin == std::string_view::npos) return {value, kDimensionless, false};
  std::size_t rest_end = rest.find_last_not_of(" \t");
  Unit unit = parse_unit(rest.substr(rest_begin, rest_end - rest_begin + 1));
  return {value * unit.factor, unit.dimension, true};
}

std::string describe(Dimension d) {
  struct Named {
    Dimension d;
    std::string_view name;
  };
  static const Named names[] = {
      {kDimensionless, "dimensionless number"},
      {kLength, "length"},
      {kMass, "mass"},
      {kTime, "time"},
      {kAngle, "angle"},
      {kVelocity, "velocity"},
      {kAcceleration, "acceleration"},
      {kAngularVelocity, "angular velocity"},
      {kFrequency, "rate (1/time)"},
      {kPressure, "pressure"},
      {kViscosity, "dynamic viscosity"},
      {kForce, "force"},
      {kMomentOfInertia, "moment of inertia"},
      {kArea, "area"},
      {kFlowRate, "volume flow rate"},
      {kPower, "power"},
      {kTorque, "energy or torque"},
  };
  for (const auto& n : names) {
    if (n.d == d) return std::string(n.name);
  }
  return fmt::format("quantity of dimension {}", si_symbol(d));
}

std::string si_symbol(Dimension d) {
  if (d == kPressure) return "Pa";
  if (d == kViscosity) return "Pa s";
  if (d == kForce) return "N";
  if (d == kPower) return "W";
  if (d == kTorque) return "N m";
  if (d == kDimensionless) return "1";
  std::string num;
  std::string den;
  auto add = [](std::string& out, std::string_view sym, int e) {
    if (e == 0) return;
    if (!out.empty()) out += ' ';
    out += sym;
    if (e != 1) out += fmt::format("^{}", e);
  };
  const std::pair<std::string_view, int> parts[] = {
      {"kg", d.mass}, {"m", d.length}, {"rad", d.angle}, {"s", d.time}};
  for (const auto& [sym, e] : parts) {
    if (e > 0) add(num, sym, e);
    if (e < 0) add(den, sym, -e);
  }
  if (num.empty()) num.push_back('1');
  if (!den.empty()) {
    num.push_back('/');
    num.append(den);
  }
  return num;
}

double from_si(double value_si, std::string_view unit, Dimension d) {
  if (unit.empty() || unit == "1") return value_si;
  Unit u = parse_unit(unit);
  if (!(u.dimension == d)) {
    throw std::invalid_argument(fmt::format("display unit \"{}\" is not a {}", unit, describe(d)));
  }
  return value_si / u.factor;
}

std::string format(double value_si, std::string_view unit, Dimension d) {
  double v = from_si(value_si, unit, d);
  if (unit.empty() || unit == "1") return fmt::format("{:.6g}", v);
  return fmt::format("{:.6g} {}", v, unit);
}

}  // namespace pg::units
