// Pose files for `pistongap film`: one piston pose and its velocities (docs/model.md §1).
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <string_view>

namespace pg::io {

struct Pose {
  double shaft_angle = 0;                   // [rad]: sets edges, v_p, u and p_DC from the case
  double ecc_x = 0, ecc_y = 0;              // COM eccentricity relative to the bore axis [m]
  double tilt_x = 0, tilt_y = 0;            // [rad]
  double ecc_x_rate = 0, ecc_y_rate = 0;    // [m/s]
  double tilt_x_rate = 0, tilt_y_rate = 0;  // [rad/s]
  // Optional overrides of what the shaft angle implies.
  std::optional<double> outer_edge, inner_edge;            // ζ_OLE, ζ_ILE [m]
  std::optional<double> axial_velocity, sliding_velocity;  // [m/s]
  std::optional<double> chamber_pressure;                  // [Pa]
};

/// Reads `[pose]` from a TOML file; every value with its unit. Throws pg::InputError naming
/// the key (pose.KEY), the reason and, for unknown keys, the nearest valid one.
Pose read_pose(const std::filesystem::path& file);
Pose read_pose_text(std::string_view toml_text, std::string_view source_name);

/// The pose as TOML (display units), for the result folder.
std::string pose_toml(const Pose& pose);

}  // namespace pg::io
