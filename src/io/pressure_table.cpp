#include <charconv>
#include <cmath>
#include <fstream>
#include <numbers>
#include <sstream>

#include <fmt/format.h>

#include "core/error.hpp"
#include "core/units.hpp"
#include "io/fields.hpp"
#include "io/loader.hpp"

namespace pg::io {

namespace {
constexpr double kMinTablePressure = -1e5;                   // Pa, gauge
constexpr double kMaxTablePressure = 1e9;                    // Pa
constexpr double kMaxTableAngle = 200.0 * std::numbers::pi;  // rad
}  // namespace

namespace {

std::string trim(std::string_view s) {
  const auto b = s.find_first_not_of(" \t\r");
  if (b == std::string_view::npos) return "";
  const auto e = s.find_last_not_of(" \t\r");
  return std::string(s.substr(b, e - b + 1));
}

std::vector<std::string> split_csv(const std::string& line) {
  std::vector<std::string> cells;
  std::stringstream ss(line);
  std::string cell;
  while (std::getline(ss, cell, ',')) cells.push_back(trim(cell));
  if (!line.empty() && line.back() == ',') cells.emplace_back();
  return cells;
}

// "shaft_angle [deg]" → unit "deg"; "(MPa)" accepted too.
units::Unit header_unit(const std::string& cell, units::Dimension expected,
                        const std::string& where) {
  const auto open = cell.find_first_of("[(");
  const auto close = cell.find_last_of("])");
  if (open == std::string::npos || close == std::string::npos || close < open) {
    throw InputError(fmt::format(
        "{}: header column \"{}\" has no unit; write it as \"name [unit]\"", where, cell));
  }
  const std::string unit_text = trim(cell.substr(open + 1, close - open - 1));
  units::Unit unit;
  try {
    unit = units::parse_unit(unit_text);
  } catch (const std::invalid_argument& e) {
    throw InputError(fmt::format("{}: header column \"{}\": {}", where, cell, e.what()));
  }
  if (!(unit.dimension == expected)) {
    throw InputError(fmt::format("{}: header column \"{}\": unit \"{}\" is a {}, expected a {}",
                                 where, cell, unit_text, units::describe(unit.dimension),
                                 units::describe(expected)));
  }
  return unit;
}

}  // namespace

PressureTable read_pressure_table(const std::filesystem::path& file, std::string_view key) {
  std::string text;
  try {
    text = read_text_file(file, "chamber-pressure table");
  } catch (const InputError& e) {
    throw InputError(fmt::format("{}: {}", key, e.what()));
  }
  return read_pressure_table_text(text, file, key);
}

PressureTable read_pressure_table_text(std::string_view text, const std::filesystem::path& file,
                                       std::string_view key) {
  std::istringstream in{std::string(text)};
  PressureTable table;
  std::string line;
  int line_no = 0;
  bool have_header = false;
  units::Unit angle_unit;
  units::Unit pressure_unit;
  while (std::getline(in, line)) {
    ++line_no;
    const std::string t = trim(line);
    if (t.empty() || t[0] == '#') continue;
    const std::string where = fmt::format("{}: {}:{}", key, file.string(), line_no);
    const auto cells = split_csv(t);
    if (cells.size() != 2) {
      throw InputError(
          fmt::format("{}: expected 2 comma-separated columns (shaft angle, pressure), "
                      "found {}",
                      where, cells.size()));
    }
    if (!have_header) {
      angle_unit = header_unit(cells[0], units::kAngle, where);
      pressure_unit = header_unit(cells[1], units::kPressure, where);
      have_header = true;
      continue;
    }
    double values[2];
    for (int i = 0; i < 2; ++i) {
      // Decimal numbers only (std::from_chars, general format): no hexadecimal, no inf/nan.
      const std::string& cell = cells[static_cast<std::size_t>(i)];
      const char* first = cell.data();
      const char* last = cell.data() + cell.size();
      if (first != last && *first == '+') ++first;
      const auto [ptr, ec] = std::from_chars(first, last, values[i]);
      if (ec != std::errc() || ptr != last || first == last || !std::isfinite(values[i])) {
        throw InputError(fmt::format("{}: \"{}\" is not a number", where, cell));
      }
    }
    const double angle = values[0] * angle_unit.factor;
    const double pressure = values[1] * pressure_unit.factor;
    // The same bounds as chamber.low_pressure and chamber.high_pressure (gauge: no lower than
    // vacuum, no higher than 1 GPa); angles within ±100 revolutions.
    if (!std::isfinite(pressure) || pressure < kMinTablePressure || pressure > kMaxTablePressure) {
      throw InputError(fmt::format(
          "{}: pressure {} (in the header's unit) is outside -0.1 MPa to 1000 MPa (gauge)", where,
          cells[1]));
    }
    if (!std::isfinite(angle) || std::abs(angle) > kMaxTableAngle) {
      throw InputError(
          fmt::format("{}: shaft angle {} is outside ±100 revolutions", where, cells[0]));
    }
    if (!table.shaft_angle.empty() && !(angle > table.shaft_angle.back())) {
      throw InputError(fmt::format("{}: shaft angles must increase strictly (row {:g} after {:g})",
                                   where, values[0], table.shaft_angle.back() / angle_unit.factor));
    }
    if (!table.shaft_angle.empty() && angle - table.shaft_angle.front() >= 2.0 * std::numbers::pi) {
      throw InputError(
          fmt::format("{}: the table spans a full revolution or more; give each shaft "
                      "angle once within one revolution (it is periodic)",
                      where));
    }
    table.shaft_angle.push_back(angle);
    table.pressure.push_back(pressure);
  }
  if (!have_header) {
    throw InputError(
        fmt::format("{}: {} is empty (expected a header such as "
                    "\"shaft_angle [deg], pressure [MPa]\" and at least 2 rows)",
                    key, file.string()));
  }
  if (table.shaft_angle.size() < 2) {
    throw InputError(fmt::format("{}: {} has {} data row(s); at least 2 are needed", key,
                                 file.string(), table.shaft_angle.size()));
  }
  return table;
}

}  // namespace pg::io
