#include "pump/kinematics.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include <fmt/format.h>

#include "core/error.hpp"

namespace pg::pump {

double block_position_from_min_overlap(const io::Case& c, double min_overlap) {
  const double z_odc = c.piston.head_to_com - c.pump.pitch_radius * std::tan(c.pump.tilt);
  return z_odc + (c.piston.length - c.piston.head_to_com) - min_overlap;
}

Kinematics::Kinematics(const io::Case& c)
    : pitch_radius_(c.pump.pitch_radius),
      tan_tilt_(std::tan(c.pump.tilt)),
      omega_(c.pump.shaft_speed),
      piston_radius_(c.piston.radius),
      piston_length_(c.piston.length),
      head_to_com_(c.piston.head_to_com),
      cylinder_length_(c.bore.cylinder_length),
      z_case_(c.bore.block_position
                  ? *c.bore.block_position
                  : block_position_from_min_overlap(c, c.bore.min_overlap.value_or(0.0))) {}

double Kinematics::nominal_z(double shaft_angle) const {
  return head_to_com_ - pitch_radius_ * tan_tilt_ * std::cos(shaft_angle);
}

double Kinematics::axial_velocity(double shaft_angle) const {
  return omega_ * pitch_radius_ * tan_tilt_ * std::sin(shaft_angle);
}

double Kinematics::min_overlap() const {
  return (piston_length_ - head_to_com_) - (z_case_ - nominal_z(0.0));
}

double Kinematics::cylinder_length_ratio() const {
  return (cylinder_length_ - min_overlap()) / stroke();
}

Interface Kinematics::interface_type() const {
  const double a = cylinder_length_ratio();
  if (a <= 0.0) return Interface::kConstant;
  if (a >= 1.0) return Interface::kVariable;
  return Interface::kPartlyVariable;
}

GapEdges Kinematics::edges_at_z(double z_com) const {
  GapEdges e;
  const double piston_outer = -head_to_com_;
  const double piston_inner = piston_length_ - head_to_com_;
  const double bore_outer = z_case_ - z_com;
  const double bore_inner = z_case_ + cylinder_length_ - z_com;
  e.outer_is_piston_end = piston_outer > bore_outer;
  e.inner_is_piston_end = piston_inner < bore_inner;
  e.outer = std::max(piston_outer, bore_outer);
  e.inner = std::min(piston_inner, bore_inner);
  e.length = e.inner - e.outer;
  return e;
}

void validate_geometry(const io::Case& c) {
  const Kinematics k(c);
  // The overlap is extreme at ODC or IDC (z_O is monotone between them), but sample the
  // revolution to name the first failing angle.
  constexpr int kSamples = 720;
  std::vector<std::string> problems;
  const char* keys = "bore.block_position / bore.min_overlap, bore.cylinder_length, pump.tilt";
  // The Reynolds equation is the thin-film limit of the flow: the lubricated length must be
  // many clearances long (docs/model.md §3). 50 c is 0.75 mm at the baseline's 15 µm.
  constexpr double kMinGapOverClearance = 50.0;
  double shortest = 1e300;
  double shortest_deg = 0.0;
  for (int i = 0; i <= kSamples; ++i) {
    const double phi = 2.0 * std::numbers::pi * i / kSamples;
    const GapEdges e = k.edges(phi);
    const double deg = phi * 180.0 / std::numbers::pi;
    if (e.length <= 0.0) {
      problems.push_back(fmt::format(
          "{}: the piston leaves the bore at shaft angle {:.1f} deg (overlap {:.3f} mm); move the "
          "block or lengthen the bore",
          keys, deg, e.length * 1e3));
      break;
    }
    if (e.length < shortest) {
      shortest = e.length;
      shortest_deg = deg;
    }
    if (e.outer_is_piston_end) {
      problems.push_back(fmt::format(
          "{}: the whole piston, head included, enters the bore at shaft angle {:.1f} deg; the "
          "head must stay outside the bore",
          keys, deg));
      break;
    }
  }
  if (problems.empty() && shortest < kMinGapOverClearance * c.bore.clearance) {
    problems.push_back(fmt::format(
        "{}: the lubricated gap is only {:.4g} mm long at shaft angle {:.1f} deg, less than {} "
        "clearances ({:.4g} mm); the thin-film model needs a gap much longer than the clearance",
        keys, shortest * 1e3, shortest_deg, kMinGapOverClearance,
        kMinGapOverClearance * c.bore.clearance * 1e3));
  }
  if (!problems.empty()) {
    std::string msg = fmt::format("invalid case {}:", c.source_path);
    for (const auto& p : problems) msg += "\n  " + p;
    throw InputError(msg);
  }
}

}  // namespace pg::pump
