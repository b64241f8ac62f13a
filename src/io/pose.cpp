#include "io/pose.hpp"

#include <cmath>
#include <fstream>
#include <sstream>
#include <vector>

#include <fmt/format.h>

#include "core/error.hpp"
#include "io/fields.hpp"
#include "io/schema.hpp"
#include "io/toml_support.hpp"

namespace pg::io {

namespace {

struct PoseField {
  const char* name;
  units::Dimension dimension;
  const char* unit;
  const char* example;
  double Pose::*value;                  // plain member, or
  std::optional<double> Pose::*option;  // optional override
  double bound;                         // |value| ≤ bound [SI]: far beyond any real pose
  double lower = -1e300;                // and value ≥ lower [SI]
};

// Bounds of the pose values, in SI: beyond any piston pump, so that a value outside them is a
// slip of the unit or the exponent. How the pose fits the case's clearance and piston is
// checked where both are known (the `film` command).
constexpr double kAngleBound = 1e3;      // rad
constexpr double kLengthBound = 1.0;     // m
constexpr double kTiltBound = 1.0;       // rad
constexpr double kVelocityBound = 1e3;   // m/s
constexpr double kRateBound = 1e6;       // rad/s
constexpr double kPressureBound = 1e9;   // Pa, as chamber.high_pressure
constexpr double kPressureLower = -1e5;  // Pa, gauge: vacuum

const std::vector<PoseField>& pose_fields() {
  static const std::vector<PoseField> fields = {
      {"shaft_angle", units::kAngle, "deg", "\"37 deg\"", &Pose::shaft_angle, nullptr, kAngleBound},
      {"eccentricity_x", units::kLength, "um", "\"2 um\"", &Pose::ecc_x, nullptr, kLengthBound},
      {"eccentricity_y", units::kLength, "um", "\"-4 um\"", &Pose::ecc_y, nullptr, kLengthBound},
      {"tilt_x", units::kAngle, "rad", "\"1e-4 rad\"", &Pose::tilt_x, nullptr, kTiltBound},
      {"tilt_y", units::kAngle, "rad", "\"0 rad\"", &Pose::tilt_y, nullptr, kTiltBound},
      {"eccentricity_x_rate", units::kVelocity, "m/s", "\"0 m/s\"", &Pose::ecc_x_rate, nullptr,
       kVelocityBound},
      {"eccentricity_y_rate", units::kVelocity, "m/s", "\"0 m/s\"", &Pose::ecc_y_rate, nullptr,
       kVelocityBound},
      {"tilt_x_rate", units::kAngularVelocity, "rad/s", "\"0 rad/s\"", &Pose::tilt_x_rate, nullptr,
       kRateBound},
      {"tilt_y_rate", units::kAngularVelocity, "rad/s", "\"0 rad/s\"", &Pose::tilt_y_rate, nullptr,
       kRateBound},
      {"outer_edge", units::kLength, "mm", "\"-10 mm\"", nullptr, &Pose::outer_edge, kLengthBound},
      {"inner_edge", units::kLength, "mm", "\"33 mm\"", nullptr, &Pose::inner_edge, kLengthBound},
      {"axial_velocity", units::kVelocity, "m/s", "\"1.3 m/s\"", nullptr, &Pose::axial_velocity,
       kVelocityBound},
      {"sliding_velocity", units::kVelocity, "m/s", "\"1.2566 m/s\"", nullptr,
       &Pose::sliding_velocity, kVelocityBound},
      {"chamber_pressure", units::kPressure, "MPa", "\"16 MPa\"", nullptr, &Pose::chamber_pressure,
       kPressureBound, kPressureLower},
  };
  return fields;
}

}  // namespace

Pose read_pose_text(std::string_view toml_text, std::string_view source_name) {
  const toml::table root = parse_toml(toml_text, source_name, "pose");
  Problems problems{"pose"};
  std::vector<std::string> names;
  for (const auto& f : pose_fields()) names.push_back(std::string("pose.") + f.name);
  const toml::table* pose = root["pose"].as_table();
  for (auto&& [k, node] : root) {
    if (k.str() != "pose") {
      problems.add(line_of(source_name, node), k.str(),
                   "unknown key; a pose file holds one [pose] table");
    }
  }
  if (pose == nullptr) {
    problems.add(std::string(source_name), "pose", "missing [pose] table");
    problems.throw_if_any(source_name);
  }
  for (auto&& [k, node] : *pose) {
    const std::string key = "pose." + std::string(k.str());
    if (std::find(names.begin(), names.end(), key) == names.end()) {
      const std::string near = nearest_name(key, names);
      problems.add(
          line_of(source_name, node), key,
          near.empty() ? "unknown key" : fmt::format("unknown key; did you mean \"{}\"?", near));
    }
  }
  Pose out;
  for (const auto& f : pose_fields()) {
    const std::string key = std::string("pose.") + f.name;
    const toml::node* node = pose->get(f.name);
    if (node == nullptr) {
      if (f.value == &Pose::shaft_angle) {
        problems.add(std::string(source_name), key,
                     fmt::format("missing required key (angle, e.g. shaft_angle = {})", f.example));
      }
      continue;
    }
    const auto v = read_quantity_node(*node, f.dimension, f.unit, f.example,
                                      line_of(source_name, *node), key, problems);
    if (!v) continue;
    if (!std::isfinite(*v) || std::abs(*v) > f.bound || *v < f.lower) {
      problems.add(
          line_of(source_name, *node), key,
          fmt::format("value out of range (at most {:g} {} in magnitude{})",
                      units::from_si(f.bound, f.unit, f.dimension), f.unit,
                      f.lower > -1e300
                          ? fmt::format(", at least {:g} {}",
                                        units::from_si(f.lower, f.unit, f.dimension), f.unit)
                          : std::string()));
      continue;
    }
    if (f.value != nullptr) {
      out.*(f.value) = *v;
    } else {
      out.*(f.option) = *v;
    }
  }
  problems.throw_if_any(source_name);
  return out;
}

Pose read_pose(const std::filesystem::path& file) {
  return read_pose_text(read_text_file(file, "pose"), file.string());
}

std::string pose_toml(const Pose& pose) {
  std::string out = "[pose]\n";
  for (const auto& f : pose_fields()) {
    double v = 0;
    if (f.value != nullptr) {
      v = pose.*(f.value);
    } else if ((pose.*(f.option)).has_value()) {
      v = *(pose.*(f.option));
    } else {
      continue;
    }
    out += fmt::format("{} = \"{} {}\"\n", f.name, units::from_si(v, f.unit, f.dimension), f.unit);
  }
  return out;
}

}  // namespace pg::io
