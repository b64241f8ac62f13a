#include "dynamics/micro_motion.hpp"

#include <stdexcept>

#include "dynamics/dynamic_model.hpp"
#include "dynamics/quasistatic_model.hpp"

namespace pg::dynamics {

MicroMotionModel::MicroMotionModel(const io::Case& c, std::shared_ptr<const film::FilmModel> film)
    : film_(std::move(film)),
      mass_(c.piston.mass),
      jx_(c.piston.inertia_x),
      jy_(c.piston.inertia_y),
      jz_(c.pump.block_inertia),
      clearance_(c.bore.clearance),
      piston_length_(c.piston.length),
      gravity_(c.dynamics.gravity) {}

void MicroMotionModel::initial_state(double* y) const {
  for (int i = 0; i < state_size(); ++i) y[i] = 0.0;  // concentric, aligned, nominal
}

void MicroMotionModel::accept_step(double t, const double* y, MotionWorkspace& ws) const {
  if (!ws.film.wants_deformation(t)) return;
  evaluate(t, y, ws);
  ws.film.accept_deformation(t);
}

bool MicroMotionModel::sample_reference(double t, const double* y, MotionWorkspace& ws,
                                        film::DeformationReference& out) const {
  film::FilmState s;
  film_pose(t, y, s);
  return ws.film.reference_at(film(), s, out);
}

void MicroMotionModel::start_clock(double t, const double* y, MotionWorkspace& ws) const {
  if (!film().transient_deformation()) return;
  ws.film.clear_deformation_clock();
  accept_step(t, y, ws);
}

void MicroMotionModel::jacobian(double, const double*, double*, MotionWorkspace&) const {
  throw std::logic_error("this micro-motion model has no analytic Jacobian");
}

void MicroMotionModel::absolute_tolerances(double position_tolerance, double rate_tolerance,
                                           double* atol) const {
  state_scales(atol);
  for (int i = 0; i < state_size(); ++i) {
    atol[i] *= i < position_count() ? position_tolerance : rate_tolerance;
  }
}

// docs/model.md §8: Q = (F_x + F_fx, F_y + F_fy, F_fz − p_DC A_p, M_x + M_fx, M_y + M_fy, 0)
// + m g.
Vec6 MicroMotionModel::generalised_forces(const film::FilmLoads& l, double chamber_pressure) const {
  return {l.force_x + l.friction_force_x + mass_ * gravity_[0],
          l.force_y + l.friction_force_y + mass_ * gravity_[1],
          l.friction_force_axial - chamber_pressure * pump().piston_area() + mass_ * gravity_[2],
          l.moment_x + l.friction_moment_x,
          l.moment_y + l.friction_moment_y,
          0.0};
}

Vec6 MicroMotionModel::generalised_force_derivative(const film::LoadDerivative& d) {
  return {d.force_x + d.friction_force_x,   d.force_y + d.friction_force_y,
          d.friction_force_axial,           d.moment_x + d.friction_moment_x,
          d.moment_y + d.friction_moment_y, 0.0};
}

std::unique_ptr<MicroMotionModel> make_micro_motion_model(
    const io::Case& c, std::shared_ptr<const film::FilmModel> film) {
  switch (c.dynamics.model) {
    case io::DynamicsModel::kDynamic:
      return std::make_unique<DynamicModel>(c, std::move(film));
    case io::DynamicsModel::kQuasistatic:
      return std::make_unique<QuasistaticModel>(c, std::move(film));
  }
  throw std::logic_error("unknown micro-motion model");
}

}  // namespace pg::dynamics
