// The pump as one immutable description shared by the film and the dynamics: nominal
// kinematics, the variable gap edges and the chamber pressure (docs/model.md §1, §2.1, §7).
#pragma once

#include <array>
#include <memory>

#include "io/case.hpp"
#include "pump/chamber_pressure.hpp"
#include "pump/kinematics.hpp"

namespace pg::pump {

using Vec6 = std::array<double, 6>;

/// The nominal motion in the generalised coordinates q = (x_O, y_O, z_O, θ_x, θ_y, φ)
/// (docs/model.md §1, §8): q_nom = (R sin ωt, R cos ωt, l_hc − R tanγ cos ωt, 0, 0, ωt) and
/// its first two time derivatives.
struct NominalMotion {
  Vec6 q{}, qdot{}, qddot{};
};

class PumpModel {
 public:
  explicit PumpModel(const io::Case& c);

  const Kinematics& kinematics() const { return kinematics_; }

  /// p_DC(φ) [Pa] (docs/model.md §7).
  double chamber_pressure(double shaft_angle) const { return chamber_(shaft_angle); }

  NominalMotion nominal_motion(double t) const;

  double omega() const { return kinematics_.omega(); }
  double tan_tilt() const { return kinematics_.tan_tilt(); }
  double pitch_radius() const { return pitch_radius_; }
  double head_to_com() const { return head_to_com_; }
  double piston_radius() const { return piston_radius_; }
  double piston_length() const { return piston_length_; }
  double piston_area() const { return piston_area_; }  // A_p = π R_p²
  double clearance() const { return clearance_; }

 private:
  Kinematics kinematics_;
  ChamberPressure chamber_;
  double pitch_radius_, head_to_com_, piston_radius_, piston_length_, piston_area_, clearance_;
};

/// The pump model of a case, shared by everything built from that case.
std::shared_ptr<const PumpModel> make_pump_model(const io::Case& c);

}  // namespace pg::pump
