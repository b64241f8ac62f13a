// The paper's micro-motion model (docs/model.md §8): Lagrangian multibody dynamics of the
// piston with the swash-plate and shaft-speed constraints under Baumgarte stabilisation.
// State y = (δq, δq̇), the deviation from the nominal motion.
#pragma once

#include "dynamics/micro_motion.hpp"

namespace pg::dynamics {

/// The dynamic model's scratch: the film workspace of rhs() and evaluate(), and a second
/// one for the Jacobian's perturbed film solves, so that building a Jacobian does not move
/// the warm start (cavitated set) that the next rhs() starts from.
struct DynamicWorkspace : MotionWorkspace {
  explicit DynamicWorkspace(const film::FilmModel& m) : MotionWorkspace(m), probe(m) {}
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
  film::FilmWorkspace probe;
  Vec6 acceleration{};  // δq̈ of the last evaluation
};

class DynamicModel final : public MicroMotionModel {
 public:
  DynamicModel(const io::Case& c, std::shared_ptr<const film::FilmModel> film);

  io::DynamicsModel kind() const override { return io::DynamicsModel::kDynamic; }
  int state_size() const override { return 12; }
  std::unique_ptr<MotionWorkspace> make_workspace() const override;
  void state_from_micro(const std::array<double, 4>& position,
                        const std::array<double, 4>& velocity, double* y) const override;
  void rhs(double t, const double* y, double* ydot, MotionWorkspace& ws) const override;
  bool has_jacobian() const override { return true; }
  /// Velocity columns from the film's sensitivities, position columns by forward
  /// differences of film solves (in the workspace's probe).
  void jacobian(double t, const double* y, double* jac, MotionWorkspace& ws) const override;
  const PistonSnapshot& evaluate(double t, const double* y, MotionWorkspace& ws) const override;
  void state_scales(double* scale) const override;
  void film_pose(double t, const double* y, film::FilmState& s) const override;
  std::array<double, 4> micro_position(double t, const double* y) const override;
  std::optional<std::array<double, 4>> micro_velocity(double t, const double* y) const override;

  /// The two constraints at (t, q) (docs/model.md §8): Φ_1 = z_O − l_hc + (y_O + l_hc θ_x)
  /// tanγ (head on the swash plate) [m] and Φ_2 = φ − ωt (shaft speed) [rad].
  std::array<double, 2> constraints(double t, const Vec6& q) const;
  /// Φ_q, constant because both constraints are linear in q (rows Φ_1, Φ_2).
  const std::array<Vec6, 2>& constraint_jacobian() const { return phi_q_; }

 private:
  int position_count() const override { return 6; }
  void film_state(double t, const double* q, const double* qdot, film::FilmState& s) const;
  void accelerations(double t, const double* q, const double* qdot, const Vec6& Q, double* qddot,
                     double* lambda) const;
  // The acceleration response to a change dQ of the generalised forces together with a
  // change of the Baumgarte right-hand side of `factor` Φ_q,j (docs/model.md §8).
  void acceleration_response(const Vec6& dQ, int j, double factor, double* out) const;

  double chi_, kappa_;
  // Constant constraint algebra: Φ_q (2 × 6), M⁻¹, S⁻¹ = (Φ_q M⁻¹ Φ_qᵀ)⁻¹.
  std::array<Vec6, 2> phi_q_{};
  Vec6 m_inv_{};
  std::array<std::array<double, 2>, 2> s_inv_{};
};

}  // namespace pg::dynamics
