// The piston's micro-motion models (docs/model.md §8) behind one interface: the generalised
// coordinates q = (x_O, y_O, z_O, θ_x, θ_y, φ), the swash-plate and shaft-speed constraints,
// and the film, friction, gravity and chamber-pressure generalised forces. Two models:
// `dynamic` (the paper's; 12 states δq, δq̇ about the nominal motion, dynamic_model.hpp) and
// `quasistatic` (force balance for the squeeze velocities; 4 states e_x, e_y, θ_x, θ_y at the
// COM, quasistatic_model.hpp).
//
// A model is immutable and may be shared; every evaluation writes only into the workspace
// it is given (make_workspace()), which holds the film workspace and the model's own warm
// starts. An evaluation is a function of (t, y) and that workspace (with a transient
// deformation, of the deformation's history in it, which only accept_step() advances). A
// periodic-orbit solver (docs/architecture.md) drives a model through the same rhs/jacobian
// calls.
#pragma once

#include <array>
#include <memory>
#include <optional>

#include "core/error.hpp"
#include "film/film_solver.hpp"
#include "io/case.hpp"
#include "pump/pump_model.hpp"

namespace pg::dynamics {

using Vec6 = pump::Vec6;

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

/// Scratch of one model's evaluations: the film workspace, the last record, and (in the
/// derived workspaces) the model's warm starts.
struct MotionWorkspace {
  explicit MotionWorkspace(const film::FilmModel& film_model) : film(film_model) {}
  virtual ~MotionWorkspace() = default;
  MotionWorkspace(const MotionWorkspace&) = delete;
  MotionWorkspace& operator=(const MotionWorkspace&) = delete;

  /// Film solves and numeric factorisations in every film workspace of this one.
  virtual long film_solves() const { return film.solve_count(); }
  virtual long film_factorizations() const { return film.fem().total_factorizations(); }
  virtual film::CoupledCounts coupled_counts() const { return film.coupled_counts(); }
  /// The stop request every film workspace of this one asks during long (coupled) solves;
  /// nullptr: none. The caller keeps it alive while it is set.
  virtual void set_stop(const StopCheck* stop) { film.set_stop(stop); }

  film::FilmWorkspace film;
  PistonSnapshot snapshot;
};

class MicroMotionModel {
 public:
  virtual ~MicroMotionModel() = default;
  MicroMotionModel(const MicroMotionModel&) = delete;
  MicroMotionModel& operator=(const MicroMotionModel&) = delete;

  virtual io::DynamicsModel kind() const = 0;
  virtual int state_size() const = 0;
  virtual std::unique_ptr<MotionWorkspace> make_workspace() const = 0;

  /// Initial state: concentric, aligned, on the nominal motion (docs/model.md §8).
  void initial_state(double* y) const;

  /// The state for given eccentricities and tilts at the COM and their rates (the order of
  /// micro_position) at shaft angle ωt, on the constraints.
  virtual void state_from_micro(const std::array<double, 4>& position,
                                const std::array<double, 4>& velocity, double* y) const = 0;

  /// ẏ = f(t, y) (film solve inside).
  virtual void rhs(double t, const double* y, double* ydot, MotionWorkspace& ws) const = 0;

  /// Whether jacobian() gives ∂f/∂y (otherwise the integrator builds it by differences).
  virtual bool has_jacobian() const { return false; }
  /// ∂f/∂y, column-major. Throws std::logic_error where has_jacobian() is false.
  virtual void jacobian(double t, const double* y, double* jac, MotionWorkspace& ws) const;

  /// Evaluates the model at a state; the record is ws.snapshot.
  virtual const PistonSnapshot& evaluate(double t, const double* y, MotionWorkspace& ws) const = 0;

  /// Transient deformation (film::FilmModel::transient_deformation(), docs/theory.md): (t, y)
  /// is an accepted step of the integrator. When the film's clock wants a deformation there
  /// (film::FilmWorkspace::wants_deformation) the model is evaluated at (t, y) and its
  /// film's deformation joins the clock. Nothing without a transient deformation.
  void accept_step(double t, const double* y, MotionWorkspace& ws) const;
  /// The film state's geometry at (t, y) without a film solve: the pose and the gap's edges
  /// (what places the mesh); the rates as far as y holds them.
  virtual void film_pose(double t, const double* y, film::FilmState& s) const = 0;
  /// The reference an evaluation at (t, y) would step from, without a film solve
  /// (film::FilmWorkspace::reference_at): an output sample's, for the samples' evaluation
  /// after the run (sim::RevolutionMap). false, out.valid = false: none (instant).
  bool sample_reference(double t, const double* y, MotionWorkspace& ws,
                        film::DeformationReference& out) const;
  /// Starts the clock at (t, y), a state without a past (a run's start; a restart whose
  /// clock does not reach t, film::FilmWorkspace::continue_deformation_clock): forgets it,
  /// evaluates with the deformation instant, accepts that.
  void start_clock(double t, const double* y, MotionWorkspace& ws) const;

  /// Absolute-tolerance scales per state (c for eccentricities, c/L_p for tilts, c/R_pitch
  /// for the block angle; rates ω times those).
  virtual void state_scales(double* scale) const = 0;

  /// The integrator's absolute tolerances: each state's scale times position_tolerance for
  /// the positions and rate_tolerance for the rates (dynamics.absolute_tolerance,
  /// dynamics.rate_absolute_tolerance).
  void absolute_tolerances(double position_tolerance, double rate_tolerance, double* atol) const;

  /// Eccentricities and tilts of a state, relative to the bore axis at the COM.
  virtual std::array<double, 4> micro_position(double t, const double* y) const = 0;
  /// Their rates where they are states (dynamic model); none where they are not.
  virtual std::optional<std::array<double, 4>> micro_velocity(double t, const double* y) const = 0;

  const pump::PumpModel& pump() const { return film_->pump(); }
  const film::FilmModel& film() const { return *film_; }
  double omega() const { return pump().omega(); }

 protected:
  MicroMotionModel(const io::Case& c, std::shared_ptr<const film::FilmModel> film);

  /// How many of the states are positions (the rest are rates).
  virtual int position_count() const = 0;

  /// Q = (F_x + F_fx, F_y + F_fy, F_fz − p_DC A_p, M_x + M_fx, M_y + M_fy, 0) + m g
  /// (docs/model.md §8).
  Vec6 generalised_forces(const film::FilmLoads& l, double chamber_pressure) const;
  /// ∂Q/∂v for one film velocity v: the film and friction parts of Q.
  static Vec6 generalised_force_derivative(const film::LoadDerivative& d);

  std::shared_ptr<const film::FilmModel> film_;
  double mass_, jx_, jy_, jz_;
  double clearance_, piston_length_;
  std::array<double, 3> gravity_;
};

/// The case's micro-motion model (dynamics.model) on a film model.
std::unique_ptr<MicroMotionModel> make_micro_motion_model(
    const io::Case& c, std::shared_ptr<const film::FilmModel> film);

}  // namespace pg::dynamics
