#include "pump/pump_model.hpp"

#include <cmath>
#include <numbers>

namespace pg::pump {

PumpModel::PumpModel(const io::Case& c)
    : kinematics_(c),
      chamber_(c.chamber),
      pitch_radius_(c.pump.pitch_radius),
      head_to_com_(c.piston.head_to_com),
      piston_radius_(c.piston.radius),
      piston_length_(c.piston.length),
      piston_area_(std::numbers::pi * c.piston.radius * c.piston.radius),
      clearance_(c.bore.clearance) {}

NominalMotion PumpModel::nominal_motion(double t) const {
  const double w = omega();
  const double r = pitch_radius_;
  const double tan_g = tan_tilt();
  const double phi = w * t;
  const double s = std::sin(phi);
  const double c = std::cos(phi);
  NominalMotion n;
  n.q = {r * s, r * c, head_to_com_ - r * tan_g * c, 0.0, 0.0, phi};
  n.qdot = {r * w * c, -r * w * s, r * tan_g * w * s, 0.0, 0.0, w};
  n.qddot = {-r * w * w * s, -r * w * w * c, r * tan_g * w * w * c, 0.0, 0.0, 0.0};
  return n;
}

std::shared_ptr<const PumpModel> make_pump_model(const io::Case& c) {
  return std::make_shared<const PumpModel>(c);
}

}  // namespace pg::pump
