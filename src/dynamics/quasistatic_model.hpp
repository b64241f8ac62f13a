// The quasistatic micro-motion model (docs/model.md §8, the force-balance approach of the
// Purdue FSTI line of work): the micro-motion inertia is neglected against the film; at each
// instant the four in-plane force and moment balances are solved for the squeeze velocities,
// and the eccentricities and tilts at the COM (the 4 states) are integrated.
#pragma once

#include "dynamics/micro_motion.hpp"

namespace pg::dynamics {

/// The quasistatic model's scratch: the film workspace and the warm start of the force
/// balance (the last two converged balances, for a linear predictor).
struct QuasistaticWorkspace : MotionWorkspace {
  explicit QuasistaticWorkspace(const film::FilmModel& m) : MotionWorkspace(m), probe(m) {}
  long film_solves() const override { return film.solve_count() + probe.solve_count(); }
  long film_factorizations() const override {
    return film.fem().total_factorizations() + probe.fem().total_factorizations();
  }
  film::CoupledCounts coupled_counts() const override {
    film::CoupledCounts c = film.coupled_counts();
    c += probe.coupled_counts();
    return c;
  }
  void set_stop(const StopCheck* stop) override {
    film.set_stop(stop);
    probe.set_stop(stop);
  }
  // The coupled film's differenced velocity Jacobian (unused with a rigid film).
  film::FilmWorkspace probe;
  std::array<double, 4> velocity{};  // the last balance's squeeze velocities
  std::array<double, 4> previous_velocity{};
  double time = -1.0;
  double previous_time = -1.0;
};

class QuasistaticModel final : public MicroMotionModel {
 public:
  QuasistaticModel(const io::Case& c, std::shared_ptr<const film::FilmModel> film);

  io::DynamicsModel kind() const override { return io::DynamicsModel::kQuasistatic; }
  int state_size() const override { return 4; }
  std::unique_ptr<MotionWorkspace> make_workspace() const override;
  void state_from_micro(const std::array<double, 4>& position,
                        const std::array<double, 4>& velocity, double* y) const override;
  void rhs(double t, const double* y, double* ydot, MotionWorkspace& ws) const override;
  const PistonSnapshot& evaluate(double t, const double* y, MotionWorkspace& ws) const override;
  void state_scales(double* scale) const override;
  void film_pose(double t, const double* y, film::FilmState& s) const override;
  std::array<double, 4> micro_position(double t, const double* y) const override;
  std::optional<std::array<double, 4>> micro_velocity(double t, const double* y) const override;
  /// A coupled film: ∂v/∂e by forward differences of force balances at steps of 1e−3 of
  /// the state scales; a rigid film: none (the integrator differences rhs itself).
  bool has_jacobian() const override;
  void jacobian(double t, const double* y, double* jac, MotionWorkspace& ws) const override;

 private:
  int position_count() const override { return 4; }
  // z_O of the head on the swash plate for its y_O and the tilt θ_x.
  double head_axial(double y_o, double tilt_x) const;
  // Solves the force balance at (t, e) into ws (its velocities and snapshot).
  void solve_balance(double t, const double* e, QuasistaticWorkspace& ws) const;
};

}  // namespace pg::dynamics
