// The piston's multibody model (docs/model.md §8): generalised coordinates
// q = (x_O, y_O, z_O, θ_x, θ_y, φ), mass matrix diag(m, m, m, J_px, J_py, J_cz), the
// swash-plate and shaft-speed constraints with Baumgarte stabilisation, and the film,
// friction, gravity and chamber-pressure generalised forces. Two micro-motion models:
// `dynamic` (the paper's; 12 states q, q̇) and `quasistatic` (force balance for the
// squeeze velocities; 4 states e_x, e_y, θ_x, θ_y at the COM).
#pragma once

#include <array>

#include "film/film_solver.hpp"
#include "io/case.hpp"
#include "pump/chamber_pressure.hpp"
#include "pump/kinematics.hpp"

namespace pg::dynamics {

using Vec6 = std::array<double, 6>;

/// Everything recorded about the piston at one instant.
struct PistonSnapshot {
  double time = 0, shaft_angle = 0;
  Vec6 q{}, qdot{};
  film::FilmState film;  // the film state the loads were computed for
  film::FilmLoads loads;
  double swash_reaction_normal = 0;  // λ_1: the swash-plate constraint force [N]
  double shaft_torque = 0;           // λ_2 [N m]
  double constraint_residual = 0;    // |Φ_1| [m]
  double quasistatic_residual = 0;   // force-balance residual (quasistatic model) [N]
  long integrator_steps = 0;         // BDF steps in the sample interval ending here (set by sim/)
};

class PistonModel {
 public:
  PistonModel(const io::Case& c, film::FilmSolver& film);

  bool quasistatic() const { return quasistatic_; }
  int state_size() const { return quasistatic_ ? 4 : 12; }

  /// Initial state: concentric, aligned, on the nominal motion at t (docs/model.md §8).
  void initial_state(double t, double* y) const;

  /// The state of this model for given eccentricities and tilts at the COM and their rates
  /// (micro_position / micro_velocity order) at shaft angle ωt, on the swash-plate and
  /// shaft-speed constraints (e.g. to start the dynamic model from a quasistatic state).
  void state_from_micro(const std::array<double, 4>& position,
                        const std::array<double, 4>& velocity, double* y) const;

  /// ẏ = f(t, y) (film solve inside). Fills `snapshot` with the evaluation's details.
  void rhs(double t, const double* y, double* ydot);

  /// ∂f/∂y, column-major (dynamic model): velocity columns from the film's sensitivities,
  /// position columns by forward differences of film solves.
  void jacobian(double t, const double* y, double* jac);

  /// Evaluates the model at a state and returns the record (film solve inside).
  const PistonSnapshot& evaluate(double t, const double* y);

  /// Absolute-tolerance scales per state (c for eccentricities, c/L_p for tilts, …; the
  /// dynamic model's six rates, after its six positions, ω times those).
  void state_scales(double* scale) const;

  /// The integrator's absolute tolerances: each state's scale times position_tolerance for
  /// the positions and rate_tolerance for the dynamic model's rates
  /// (dynamics.absolute_tolerance, dynamics.rate_absolute_tolerance).
  void absolute_tolerances(double position_tolerance, double rate_tolerance, double* atol) const;

  /// Eccentricities and tilts of a state, relative to the bore axis at the COM.
  std::array<double, 4> micro_position(double t, const double* y) const;
  std::array<double, 4> micro_velocity(double t, const double* y) const;

  /// The two constraints at (t, q) (docs/model.md §8): Φ_1 = z_O − l_hc + (y_O + l_hc θ_x) tanγ
  /// (head on the swash plate) [m] and Φ_2 = φ − ωt (shaft speed) [rad].
  std::array<double, 2> constraints(double t, const Vec6& q) const;
  /// Φ_q, constant because both constraints are linear in q (rows Φ_1, Φ_2).
  const std::array<Vec6, 2>& constraint_jacobian() const { return phi_q_; }

  double omega() const { return omega_; }
  const pump::Kinematics& kinematics() const { return kinematics_; }

 private:
  // Dynamic model pieces.
  void film_state_dynamic(double t, const double* q, const double* qdot, film::FilmState& s) const;
  Vec6 generalised_forces(const film::FilmLoads& l, double chamber_pressure) const;
  void accelerations(double t, const double* q, const double* qdot, const Vec6& Q, double* qddot,
                     double* lambda) const;
  // Quasistatic pieces.
  void quasistatic_solve(double t, const double* e);

  const io::Case& case_;
  film::FilmSolver& film_;
  pump::Kinematics kinematics_;
  pump::ChamberPressure chamber_;
  bool quasistatic_;
  double mass_, jx_, jy_, jz_, l_hc_, tan_tilt_, pitch_radius_, omega_, area_;
  double chi_, kappa_;
  std::array<double, 3> gravity_;
  // Constant constraint algebra: Φ_q (2 × 6), M⁻¹, S⁻¹ = (Φ_q M⁻¹ Φ_qᵀ)⁻¹.
  std::array<Vec6, 2> phi_q_{};
  Vec6 m_inv_{};
  std::array<std::array<double, 2>, 2> s_inv_{};
  // Workspace.
  PistonSnapshot snap_;
  std::array<double, 4> qs_velocity_{};  // quasistatic: last squeeze velocities (warm start)
  // The two previous converged force balances (time, velocities), for a linear predictor.
  std::array<double, 4> qs_prev_velocity_{};
  double qs_time_ = -1.0;
  double qs_prev_time_ = -1.0;
  Vec6 qs_accel_{};  // dynamic: δq̈ of the last evaluation
};

}  // namespace pg::dynamics
