// Nominal pump kinematics and the variable-length lubricated domain (docs/model.md §1, §2.1).
#pragma once

#include "io/case.hpp"

namespace pg::pump {

/// Lubrication edges in piston coordinates ζ (from the COM, positive toward the chamber).
struct GapEdges {
  double outer = 0;                  // ζ_OLE, case side [m]
  double inner = 0;                  // ζ_ILE, chamber side [m]
  double length = 0;                 // L_gap = ζ_ILE − ζ_OLE [m]; ≤ 0 means no overlap
  bool outer_is_piston_end = false;  // the head-side piston end lies inside the bore
  bool inner_is_piston_end = false;  // the chamber-side piston end lies inside the bore
};

/// How the gap length varies over a revolution (docs/model.md §2.1).
enum class Interface { kConstant, kPartlyVariable, kVariable };

/// The pump's immutable kinematic model, built once from a case.
class Kinematics {
 public:
  explicit Kinematics(const io::Case& c);

  double omega() const { return omega_; }
  double tan_tilt() const { return tan_tilt_; }

  /// Stroke L_stroke = 2 R_pitch tan γ (docs/model.md §1).
  double stroke() const { return 2.0 * pitch_radius_ * tan_tilt_; }

  /// Nominal COM axial position z_O(φ) = l_hc − R_pitch tan γ cos φ (docs/model.md §1).
  double nominal_z(double shaft_angle) const;

  /// Nominal axial velocity v_p(φ) = ω R_pitch tan γ sin φ (> 0 in the pumping stroke).
  double axial_velocity(double shaft_angle) const;

  /// Peak nominal axial velocity ω R_pitch tan γ.
  double peak_axial_velocity() const { return omega_ * pitch_radius_ * tan_tilt_; }

  /// Sliding velocity of the bore past the piston, u = ω R_p (docs/model.md §1).
  double sliding_velocity() const { return omega_ * piston_radius_; }

  /// Case-side bore edge z_case in the world frame (given, or from L_min, docs/model.md §10).
  double block_position() const { return z_case_; }

  /// L_min: overlap at ODC measured with the piston end inside the bore (docs/model.md §2.1).
  double min_overlap() const;

  /// Cylinder-length ratio α_L = (L_cyl − L_min)/L_stroke (docs/model.md §2.1).
  double cylinder_length_ratio() const;

  Interface interface_type() const;

  /// Lubrication edges for a COM axial position z_O (docs/model.md §2.1).
  GapEdges edges_at_z(double z_com) const;

  /// Lubrication edges on the nominal motion at shaft angle φ.
  GapEdges edges(double shaft_angle) const { return edges_at_z(nominal_z(shaft_angle)); }

 private:
  double pitch_radius_;
  double tan_tilt_;
  double omega_;
  double piston_radius_;
  double piston_length_;
  double head_to_com_;
  double cylinder_length_;
  double z_case_;
};

/// z_case from L_min: z_case = l_hc − R_pitch tan γ + (L_p − l_hc) − L_min (docs/model.md §10).
double block_position_from_min_overlap(const io::Case& c, double min_overlap);

/// Gap-geometry rules over a full revolution: the piston must overlap the bore at every
/// shaft angle, and its head must stay outside the bore. Throws pg::InputError naming the
/// keys that set the geometry and the shaft angle where the rule fails.
void validate_geometry(const io::Case& c);

}  // namespace pg::pump
