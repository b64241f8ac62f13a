// The film's inputs and outputs for one pose (docs/model.md §1, §6): plain data, SI.
#pragma once

#include <array>
#include <vector>

namespace pg::film {

/// Everything the film needs at one instant, in SI. Eccentricities and tilts are those of
/// the piston axis relative to the bore axis at the COM (docs/model.md §1): e_x(ζ) = ecc_x + ζ θ_y,
/// e_y(ζ) = ecc_y − ζ θ_x, and likewise for the rates.
struct FilmState {
  // The instant t [s]: only a transient deformation (elastic.deformation_rate) reads it, as
  // the end of the backward-Euler step from the workspace's last accepted deformation.
  double time = 0;
  double outer_edge = 0;  // ζ_OLE [m]
  double inner_edge = 0;  // ζ_ILE [m]
  // ζ_OLE minus ζ of the bore's case-side end (0 unless the piston's head end is inside the
  // bore): the bore's own axial coordinate is s = ζ − ζ_OLE + bore_shift (docs/theory.md).
  double bore_shift = 0;
  double axial_velocity = 0;    // v_p [m/s], > 0 in the pumping stroke
  double sliding_velocity = 0;  // u = ω R_p [m/s]
  double case_pressure = 0;     // p at the OLE [Pa] (gauge, 0)
  double chamber_pressure = 0;  // p_DC at the ILE [Pa]
  double ecc_x = 0, ecc_y = 0, tilt_x = 0, tilt_y = 0;
  double ecc_x_rate = 0, ecc_y_rate = 0, tilt_x_rate = 0, tilt_y_rate = 0;

  /// Eccentricity of the piston axis at ζ (docs/model.md §1): e_x(ζ), e_y(ζ) [m].
  double ecc_x_at(double zeta) const { return ecc_x + zeta * tilt_y; }
  double ecc_y_at(double zeta) const { return ecc_y - zeta * tilt_x; }
  /// ė_x(ζ), ė_y(ζ) [m/s].
  double ecc_x_rate_at(double zeta) const { return ecc_x_rate + zeta * tilt_y_rate; }
  double ecc_y_rate_at(double zeta) const { return ecc_y_rate - zeta * tilt_x_rate; }
  /// Whether two states have the same geometry (edges, pose, boundary pressures): they then
  /// differ at most in their velocities, in which the film loads are affine (docs/model.md §8).
  bool same_geometry(const FilmState& o) const {
    return outer_edge == o.outer_edge && inner_edge == o.inner_edge && bore_shift == o.bore_shift &&
           ecc_x == o.ecc_x && ecc_y == o.ecc_y && tilt_x == o.tilt_x && tilt_y == o.tilt_y &&
           case_pressure == o.case_pressure && chamber_pressure == o.chamber_pressure;
  }
};

/// The state a fraction t of the way from a to b, every field on the straight line (a field
/// not listed here would take b's value, never a default): the coupled solve's continuation
/// and `film --from`'s path. The instant is b's: a continuation is in the pose at the time
/// asked for.
inline FilmState states_between(const FilmState& a, const FilmState& b, double t) {
  const auto mix = [t](double x, double y) { return x + t * (y - x); };
  FilmState r = b;
  r.outer_edge = mix(a.outer_edge, b.outer_edge);
  r.inner_edge = mix(a.inner_edge, b.inner_edge);
  r.bore_shift = mix(a.bore_shift, b.bore_shift);
  r.axial_velocity = mix(a.axial_velocity, b.axial_velocity);
  r.sliding_velocity = mix(a.sliding_velocity, b.sliding_velocity);
  r.case_pressure = mix(a.case_pressure, b.case_pressure);
  r.chamber_pressure = mix(a.chamber_pressure, b.chamber_pressure);
  r.ecc_x = mix(a.ecc_x, b.ecc_x);
  r.ecc_y = mix(a.ecc_y, b.ecc_y);
  r.tilt_x = mix(a.tilt_x, b.tilt_x);
  r.tilt_y = mix(a.tilt_y, b.tilt_y);
  r.ecc_x_rate = mix(a.ecc_x_rate, b.ecc_x_rate);
  r.ecc_y_rate = mix(a.ecc_y_rate, b.ecc_y_rate);
  r.tilt_x_rate = mix(a.tilt_x_rate, b.tilt_x_rate);
  r.tilt_y_rate = mix(a.tilt_y_rate, b.tilt_y_rate);
  return r;
}

/// A deformation a transient film steps from (elastic.deformation_rate = transient,
/// docs/theory.md): δ = δ_bore + δ_piston at the gap's nodes at one instant, with the node
/// columns and rows of that solve's mesh (the mesh moves with the pose and the stroke).
struct DeformationReference {
  bool valid = false;
  double time = 0;             // [s]
  int row_lo = 0, row_hi = 0;  // the gap's node rows
  std::vector<double> theta;   // node columns θ_i [rad], n_theta + 1 (θ_n = 2π)
  std::vector<double> zeta;    // node rows ζ_j [m] (piston coordinates), n_rows
  std::vector<double> delta;   // [m] at every node of the strip (0 outside the gap)
};

/// The deformation's history for a transient film (docs/theory.md, transient deformation):
/// the deformations of accepted integrator steps at least a quarter of the model's lag
/// (FilmModel::transient_lag()) apart, in a ring. A solve at time t steps from the history
/// at t − lag, interpolated in time between the two entries around it. `pinned`: one entry,
/// the reference itself of an earlier solve, used as it is (the output samples).
struct DeformationClock {
  static constexpr int kSize = 8;
  std::array<DeformationReference, kSize> refs;
  int newest = -1;  // index into refs; −1: none
  bool pinned = false;
};

/// Loads and diagnostics of one solve (docs/model.md §6), SI, signs as documented there.
/// A workspace's coupled solves (FilmModel::coupled()) since construction: solves, their
/// evaluations (Reynolds solves at an iterate, full-system residuals), the warm solves that
/// started from the secant predictor and those of them that had to start again from the last
/// converged deformation (docs/theory.md, coupled solver).
struct CoupledCounts {
  long solves = 0;
  long evaluations = 0;
  long predicted = 0;
  long predictions_failed = 0;
  CoupledCounts& operator+=(const CoupledCounts& o) {
    solves += o.solves;
    evaluations += o.evaluations;
    predicted += o.predicted;
    predictions_failed += o.predictions_failed;
    return *this;
  }
};

struct FilmLoads {
  // Normal forces and moments on the piston about the COM: film pressure plus contact.
  double force_x = 0, force_y = 0, moment_x = 0, moment_y = 0;
  // The asperity-contact part of the above.
  double contact_force_x = 0, contact_force_y = 0, contact_moment_x = 0, contact_moment_y = 0;
  // Friction on the piston (viscous + contact): along x, y (world) and axial (+ζ).
  double friction_force_x = 0, friction_force_y = 0, friction_force_axial = 0;
  double friction_axial_viscous = 0, friction_axial_contact = 0;
  double friction_moment_x = 0, friction_moment_y = 0;
  // Leakage, positive from the chamber into the case, at both edges.
  double leakage_outer_poiseuille = 0, leakage_outer_couette = 0;
  double leakage_inner_poiseuille = 0, leakage_inner_couette = 0;
  // Friction power loss P_f = −∫(τ + τ_c)·V_rel dA.
  double power_loss_viscous = 0, power_loss_contact = 0;
  // Film diagnostics.
  double moft = 0, moft_theta = 0, moft_zeta = 0;
  double contact_force = 0;  // ∫ p_c dA
  double contact_area_fraction = 0, cavitated_area_fraction = 0;
  double pressure_max = 0;
  double gap_length = 0;
  // Deformation (docs/model.md §13; 0 with rigid bodies): extrema over the gap's nodes of
  // δ_bore (outward) and δ_piston (inward) [m], and the largest viscosity μ(p) [Pa s].
  double bore_deformation_max = 0, bore_deformation_min = 0;
  double piston_deformation_max = 0, piston_deformation_min = 0;
  double viscosity_max = 0;
  // Share of the gap's area where μ(p) is at its cap (FilmModel::kMaxViscosityRatio μ0):
  // there the pressure is the cap's, not the oil's (the piezoviscous limit, docs/theory.md).
  double viscosity_capped_area_fraction = 0;
  double shear_limited_area_fraction = 0;  // fluid.shear_limit: the shear at its limit
  // Solver counts of this solve: factorisations, cavitation active-set iterations, and the
  // coupled solve's iterations (Reynolds solves; 0 for a rigid, constant-viscosity film).
  int factorizations = 0, active_set_iterations = 0;
  int coupled_iterations = 0;
  int coupled_continuation_steps = 0;  // states of the pose continuation (0: not needed)
  double coupled_residual = 0;         // the last iterate's scaled residual (≤ elastic.tolerance)
};

/// Nodal fields of the last solve over the lubricated domain, for output.
struct FilmFields {
  int n_theta = 0;
  int n_rows = 0;                                  // node rows inside the gap (edges included)
  std::vector<double> theta;                       // [n_theta]
  std::vector<double> zeta;                        // [n_rows]
  std::vector<double> h, p, p_contact, cavitated;  // [n_rows × n_theta], row-major in ζ
  // Deformation (zeros with rigid bodies): δ_bore outward, δ_piston inward [m]; h includes them.
  std::vector<double> delta_bore, delta_piston;
};

/// Derivatives of the loads that enter the piston's generalised forces with respect to one
/// velocity (docs/model.md §8).
struct LoadDerivative {
  double force_x = 0, force_y = 0, moment_x = 0, moment_y = 0;
  double friction_force_x = 0, friction_force_y = 0, friction_force_axial = 0;
  double friction_moment_x = 0, friction_moment_y = 0;
};

/// The velocities the film loads are affine in at a fixed active set, in this order.
enum VelocityIndex : int {
  kEccXRate = 0,
  kEccYRate,
  kTiltXRate,
  kTiltYRate,
  kAxialVelocity,
  kNumVelocities
};

}  // namespace pg::film
