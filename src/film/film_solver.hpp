// The gap for one piston pose: geometry → average Reynolds → loads (MODEL.md §2–6, §9).
// `pistongap film` and the pump simulation both call FilmSolver::solve().
#pragma once

#include <array>
#include <complex>
#include <vector>

#include "fem/strip_fem.hpp"
#include "io/case.hpp"
#include "pump/chamber_pressure.hpp"
#include "pump/kinematics.hpp"
#include "tribology/contact.hpp"
#include "tribology/factor_table.hpp"
#include "tribology/flow_factors.hpp"

namespace pg::film {

/// Everything the film needs at one instant, in SI. Eccentricities and tilts are those of
/// the piston axis relative to the bore axis at the COM (MODEL.md §1): e_x(ζ) = ecc_x + ζ θ_y,
/// e_y(ζ) = ecc_y − ζ θ_x, and likewise for the rates.
struct FilmState {
  double outer_edge = 0;        // ζ_OLE [m]
  double inner_edge = 0;        // ζ_ILE [m]
  double axial_velocity = 0;    // v_p [m/s], > 0 in the pumping stroke
  double sliding_velocity = 0;  // u = ω R_p [m/s]
  double case_pressure = 0;     // p at the OLE [Pa] (gauge, 0)
  double chamber_pressure = 0;  // p_DC at the ILE [Pa]
  double ecc_x = 0, ecc_y = 0, tilt_x = 0, tilt_y = 0;
  double ecc_x_rate = 0, ecc_y_rate = 0, tilt_x_rate = 0, tilt_y_rate = 0;
};

/// Loads and diagnostics of one solve (MODEL.md §6), SI, signs as documented there.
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
  // Solver counts of this solve.
  int factorizations = 0, active_set_iterations = 0;
};

/// Nodal fields of the last solve over the lubricated domain, for output.
struct FilmFields {
  int n_theta = 0;
  int n_rows = 0;                                  // node rows inside the gap (edges included)
  std::vector<double> theta;                       // [n_theta]
  std::vector<double> zeta;                        // [n_rows]
  std::vector<double> h, p, p_contact, cavitated;  // [n_rows × n_theta], row-major in ζ
};

/// Derivatives of the loads that enter the piston's generalised forces with respect to one
/// velocity (MODEL.md §8).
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

/// Node columns clustered around the axis of the thin film (docs/theory.md, mesh):
/// θ_i = θ(s0 + 2πi/n), θ(s) = s − ½ Im(Q e^{2is}) − ¼ Im(Q₄ e^{4is}), θ(s0) = 0, with
/// D = E_O² + E_I², Q = g D̄/√(|D|² + (c²/4)²) and Q₄ = −0.8 Q²/g, where E = e_y + i e_x is
/// the eccentricity of an edge (its argument is the θ of that edge's thinnest film). The
/// axis is the direction arg(D)/2 and the one opposite, where the two edges' thin films lie
/// when the piston is tilted across the bore. With x = s − arg(D)/2 (θ = s on the axis),
/// θ′ = 1 − |Q| cos 2x + 0.8 (|Q|²/g)(2 cos² 2x − 1): symmetric about the axis, finest on
/// its flanks (cos 2x = g/(3.2 |Q|); at |Q| = g = 0.5, 26° in θ either side of the axis,
/// spacing 0.52 of uniform), 0.9 of uniform on the axis and coarsest (1.9) 90° away;
/// positive for every g < 1. The grading fades to uniform as the piston nears concentric
/// and is smooth in the state.
/// theta has n + 1 entries; theta[0] = 0 and theta[n] = 2π. grading g ∈ [0, 1).
void circumferential_columns(double grading, double clearance, std::complex<double> e_outer,
                             std::complex<double> e_inner, std::vector<double>& theta);

class FilmSolver {
 public:
  /// Builds the mesh, the sparsity pattern and its symbolic factorisation. For the
  /// snapped mesh the piston body is meshed so that the shortest gap of the nominal
  /// revolution holds film.elements_axial elements.
  explicit FilmSolver(const io::Case& c);

  /// The state on the nominal motion at shaft angle φ: edges, v_p, u and p_DC from the
  /// case, piston concentric and aligned.
  FilmState nominal_state(double shaft_angle) const;

  /// Solves the film. Allocation-free. Throws pg::SolverError on a failed solve and
  /// pg::InputError if an edge lies outside the piston.
  const FilmLoads& solve(const FilmState& state);

  const FilmLoads& loads() const { return loads_; }

  /// Number of solve() calls since construction.
  long solve_count() const { return solve_count_; }

  /// ∂(loads)/∂(velocity) at the last solve for ė_x, ė_y, θ̇_x, θ̇_y and v_p: the Reynolds
  /// source is linear in them, so each column is one back-substitution with the last
  /// factorisation (cavitated set held fixed; with `clip`, clipped nodes held fixed).
  /// Contact friction's dependence on the sliding direction is included. Allocation-free.
  const std::array<LoadDerivative, kNumVelocities>& velocity_derivatives();
  FilmFields fields() const;  // of the last solve (allocates; not for the time loop)

  const fem::PeriodicStripFem& fem() const { return fem_; }
  int mesh_rows() const { return fem_.n_rows(); }

 private:
  // One triangle of the active band and one of its quadrature points (MODEL.md §9).
  struct TriangleView {
    int t = 0;     // triangle index
    int kind = 0;  // 0 or 1 (fem::PeriodicStripFem::triangle_nodes)
    std::array<int, 3> nodes{};
    std::array<std::array<double, 3>, 2> grad{};  // ∂N_a/∂x, ∂N_a/∂y
    double w = 0;                                 // quadrature weight: area / 3
  };
  struct PointView {
    int q = 0;           // point within the triangle (barycentric bary_[q])
    std::size_t qi = 0;  // global point index, for the per-point workspace arrays
    double sin_t = 0, cos_t = 0, zeta = 0;
  };
  template <class OnTriangle, class OnPoint>
  void for_each_point(OnTriangle&& on_triangle, OnPoint&& on_point) const;

  void place_rows(const FilmState& s);
  // Columns graded towards the thin-film axis (film.circumferential_grading), and the
  // quadrature tables of the current columns.
  void place_columns(const FilmState& s);
  void set_column_tables();
  // same_geometry: only the velocities differ from the last solve (per-point caches valid).
  void assemble_inputs(const FilmState& s, bool same_geometry);
  void compute_loads(const FilmState& s, bool same_geometry);
  void build_derivative_weights();
  double film_thickness(const FilmState& s, double sin_t, double cos_t, double zeta) const;

  // Description (immutable after construction).
  io::Case case_;
  pump::Kinematics kinematics_;
  pump::ChamberPressure chamber_;
  const tribology::FactorCoefficients* coeffs_;
  tribology::FactorTable factors_;
  double radius_, clearance_, viscosity_, sigma_, variance_diff_, h_floor_;
  bool smooth_;
  bool snapped_;
  bool graded_columns_;
  int n_axial_;
  double body_start_, body_step_;
  // Node columns θ_i (n_theta + 1 entries, θ_0 = 0, θ_n = 2π) and the quadrature tables
  // (3 interior points per triangle), fixed for the run unless the columns are graded.
  std::vector<double> theta_;
  std::vector<double> col_x_;                         // R θ_i, handed to the strip
  std::array<std::array<double, 3>, 3> bary_{};       // bary_[q][a]
  std::array<std::array<double, 3>, 2> eta_{};        // ζ fraction of point q in kind k
  std::vector<double> sin_q_, cos_q_;                 // [(i*2 + k)*3 + q]
  std::vector<double> edge_sin_, edge_cos_, edge_w_;  // edge quadrature around a row

  // Workspace.
  fem::PeriodicStripFem fem_;
  std::vector<double> h_q_;        // true film thickness at each quadrature point
  std::vector<double> phi_c_q_;    // contact factor φc at each quadrature point
  std::vector<double> dphis_q_;    // (V_r1 − V_r2) Φs'(H) at each quadrature point
  std::vector<double> shear_p_q_;  // Φfp h_f / 2: shear per unit pressure gradient
  std::vector<double> shear_v_q_;  // μ (Φf − φfs)/h_c: Couette shear per unit velocity
  std::vector<double> pc_q_;       // asperity pressure
  std::array<Eigen::VectorXd, kNumVelocities> dsource_;    // sensitivity right-hand sides
  std::array<Eigen::VectorXd, kNumVelocities> dpressure_;  // sensitivities of the pressure
  std::array<LoadDerivative, kNumVelocities> derivatives_{};
  // Per geometry, for velocity_derivatives(): nodal weights of the loads linear in p, and
  // integrals of the Couette shear and the asperity pressure (built lazily).
  enum LoadWeight : int {
    kWeightForceX = 0,
    kWeightForceY,
    kWeightMomentX,
    kWeightMomentY,
    kWeightFrictionX,
    kWeightFrictionY,
    kWeightFrictionAxial,
    kWeightFrictionMomentX,
    kWeightFrictionMomentY,
    kNumLoadWeights
  };
  std::array<Eigen::VectorXd, kNumLoadWeights> load_weight_;
  std::array<double, 5> shear_v_moments_{};
  std::array<double, 5> contact_moments_{};
  long geometry_count_ = 0;        // solves with a new geometry
  long derivative_geometry_ = -1;  // the geometry the weights were built for
  std::vector<char> clipped_;      // clip mode: node was clipped
  FilmLoads loads_;
  FilmState last_state_;
  bool geometry_valid_ = false;  // the per-point caches hold last_state_'s geometry
  long solve_count_ = 0;
};

}  // namespace pg::film
