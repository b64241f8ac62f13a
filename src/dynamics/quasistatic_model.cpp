#include "dynamics/quasistatic_model.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include <fmt/format.h>

#include "core/error.hpp"

namespace pg::dynamics {

namespace {
constexpr int kQuasistaticMaxIterations = 40;
// Force-balance residual accepted, relative to the largest load scale (p_DC A_p + m ω² R):
// 1e-8 of ~3 kN is 30 µN, far below every reported load's resolution.
constexpr double kQuasistaticTolerance = 1e-8;
}  // namespace

QuasistaticModel::QuasistaticModel(const io::Case& c, std::shared_ptr<const film::FilmModel> film)
    : MicroMotionModel(c, std::move(film)) {}

std::unique_ptr<MotionWorkspace> QuasistaticModel::make_workspace() const {
  return std::make_unique<QuasistaticWorkspace>(film());
}

void QuasistaticModel::state_scales(double* scale) const {
  scale[0] = scale[1] = clearance_;
  scale[2] = scale[3] = clearance_ / piston_length_;
}

void QuasistaticModel::state_from_micro(const std::array<double, 4>& position,
                                        const std::array<double, 4>&, double* y) const {
  for (int i = 0; i < 4; ++i) y[i] = position[static_cast<std::size_t>(i)];
}

const PistonSnapshot& QuasistaticModel::evaluate(double t, const double* y,
                                                 MotionWorkspace& ws) const {
  solve_balance(t, y, static_cast<QuasistaticWorkspace&>(ws));
  return ws.snapshot;
}

void QuasistaticModel::rhs(double t, const double* y, double* ydot, MotionWorkspace& mws) const {
  auto& ws = static_cast<QuasistaticWorkspace&>(mws);
  solve_balance(t, y, ws);
  for (int i = 0; i < 4; ++i) ydot[i] = ws.velocity[static_cast<std::size_t>(i)];
}

std::array<double, 4> QuasistaticModel::micro_position(double, const double* y) const {
  return {y[0], y[1], y[2], y[3]};
}

std::optional<std::array<double, 4>> QuasistaticModel::micro_velocity(double, const double*) const {
  return std::nullopt;  // the squeeze velocities are not states of this model
}

// Quasistatic model: neglect the micro-motion inertia; the squeeze velocities v = (ė_x, ė_y,
// θ̇_x, θ̇_y) satisfy the four in-plane balances, with λ_1 from the axial one:
//   x: Q_x − m ẍ_nom = 0, y: Q_y − λ_1 tanγ − m ÿ_nom = 0, θ_x: Q_θx − λ_1 l_hc tanγ = 0,
//   θ_y: Q_θy = 0, λ_1 = Q_z − m z̈_nom, and z_O, ż_O follow the swash-plate constraint.
// The residual is affine in v at a fixed active set, so Newton with the film's velocity
// Jacobian converges in one or two steps.
void QuasistaticModel::solve_balance(double t, const double* e, QuasistaticWorkspace& ws) const {
  const pump::NominalMotion n = pump().nominal_motion(t);
  const double omega = pump().omega();
  const double tan_tilt = pump().tan_tilt();
  const double l_hc = pump().head_to_com();
  const double phi = omega * t;
  const double y_o = n.q[1] + e[1];
  const double z_o = l_hc - (y_o + l_hc * e[2]) * tan_tilt;
  film::FilmState s = film().state_at(phi, z_o);
  s.ecc_x = e[0];
  s.ecc_y = e[1];
  s.tilt_x = e[2];
  s.tilt_y = e[3];
  Eigen::Vector4d v(ws.velocity[0], ws.velocity[1], ws.velocity[2], ws.velocity[3]);
  // Predictor: the integrator and the sampling loop mostly move forward in time, so the
  // velocities extrapolated linearly from the last two balances start Newton closer than the
  // last velocities (measured: 17 % fewer film solves on the baseline). Only the starting
  // point changes; the balance is converged to the same tolerance.
  const double dt_hist = ws.time - ws.previous_time;
  if (ws.previous_time >= 0.0 && dt_hist > 0.0 && t > ws.time && t - ws.time <= 2.0 * dt_hist) {
    const double a = (t - ws.time) / dt_hist;
    for (int i = 0; i < 4; ++i) {
      const auto k = static_cast<std::size_t>(i);
      v[i] = ws.velocity[k] + a * (ws.velocity[k] - ws.previous_velocity[k]);
    }
  }
  const double force_scale = s.chamber_pressure * pump().piston_area() +
                             mass_ * omega * omega * pump().pitch_radius() + 1.0;
  auto residual = [&](const Vec6& Q, double& lambda1) {
    lambda1 = Q[2] - mass_ * n.qddot[2];
    return Eigen::Vector4d(Q[0] - mass_ * n.qddot[0],
                           Q[1] - lambda1 * tan_tilt - mass_ * n.qddot[1],
                           Q[3] - lambda1 * l_hc * tan_tilt, Q[4]);
  };
  // The balance cannot be closed below what the film's loads are known to (a coupled
  // solve's elastic.tolerance, FilmModel::load_tolerance).
  const double balance_tolerance = std::max(kQuasistaticTolerance, film().load_tolerance());
  double lambda1 = 0.0;
  Eigen::Vector4d r;
  // The residual is affine in v only while the cavitated set stays the same; across a
  // change of the set Newton can overshoot and cycle, so a step that does not reduce the
  // residual is halved (backtracking from the last accepted point).
  Eigen::Vector4d v_accepted = v;
  Eigen::Vector4d step_accepted = Eigen::Vector4d::Zero();
  double r_accepted = std::numeric_limits<double>::infinity();
  double damping = 1.0;
  // ∂r/∂v from the film's velocity sensitivities at its last solve.
  auto velocity_jacobian = [&] {
    const auto& d = film::velocity_derivatives(film(), ws.film);
    const Vec6 dv = generalised_force_derivative(d[film::kAxialVelocity]);
    Vec6 cols[4] = {generalised_force_derivative(d[film::kEccXRate]),
                    generalised_force_derivative(d[film::kEccYRate]),
                    generalised_force_derivative(d[film::kTiltXRate]),
                    generalised_force_derivative(d[film::kTiltYRate])};
    for (int i = 0; i < 6; ++i) {
      cols[1][static_cast<std::size_t>(i)] += -tan_tilt * dv[static_cast<std::size_t>(i)];
      cols[2][static_cast<std::size_t>(i)] += -l_hc * tan_tilt * dv[static_cast<std::size_t>(i)];
    }
    Eigen::Matrix4d j;
    for (int k = 0; k < 4; ++k) {
      const Vec6& dq = cols[k];
      j.col(k) << dq[0], dq[1] - dq[2] * tan_tilt, dq[3] - dq[2] * l_hc * tan_tilt, dq[4];
    }
    return j;
  };
  Eigen::Matrix4d jr = Eigen::Matrix4d::Zero();
  long jacobian_factorization = -1;  // the factorisation jr was computed with
  const auto set_rates = [&](const Eigen::Vector4d& rates, film::FilmState& state) {
    state.ecc_x_rate = rates[0];
    state.ecc_y_rate = rates[1];
    state.tilt_x_rate = rates[2];
    state.tilt_y_rate = rates[3];
    const double ydot = n.qdot[1] + rates[1];
    state.axial_velocity = -(ydot + l_hc * rates[2]) * tan_tilt;
  };
  // A coupled film (deformation, μ(p)): its back-substitutions hold the deformation and
  // the viscosity fixed, so ∂r/∂v is taken by forward differences of coupled solves, each
  // started from the base solve (as in the dynamic model's Jacobian), at steps of 1e−3 of
  // the rates' scales c ω and c ω / L.
  const bool coupled = film().coupled();
  bool refresh_jacobian = true;
  auto coupled_jacobian = [&](const Eigen::Vector4d& r0) {
    Eigen::Matrix4d j;
    for (int k = 0; k < 4; ++k) {
      Eigen::Vector4d vk = v;
      const double h = 1e-3 * clearance_ * omega / (k < 2 ? 1.0 : piston_length_);
      vk[k] += h;
      film::FilmState sk = s;
      set_rates(vk, sk);
      ws.probe.warm_start_from(ws.film);
      double lambda_k = 0.0;
      j.col(k) =
          (residual(generalised_forces(film::solve(film(), ws.probe, sk), sk.chamber_pressure),
                    lambda_k) -
           r0) /
          h;
    }
    return j;
  };
  for (int iter = 0; iter < kQuasistaticMaxIterations; ++iter) {
    set_rates(v, s);
    const film::FilmLoads& loads = film::solve(film(), ws.film, s);
    const Vec6 Q = generalised_forces(loads, s.chamber_pressure);
    r = residual(Q, lambda1);
    const double length_scale = piston_length_;
    const double r_norm = std::max({std::abs(r[0]), std::abs(r[1]), std::abs(r[2]) / length_scale,
                                    std::abs(r[3]) / length_scale});
    ws.snapshot.loads = loads;
    if (r_norm < balance_tolerance * force_scale && iter > 0) break;
    if (iter > 0 && r_norm >= r_accepted && damping > 1.0 / 64) {
      damping *= 0.5;
      v = v_accepted - damping * step_accepted;
      refresh_jacobian = true;  // coupled: the chord matrix is stale
      continue;
    }
    // Chord Newton: the Jacobian is recomputed only when the active set (and so the
    // factorisation) changed; at a fixed set the residual is affine in v and the Jacobian
    // exact up to the contact-friction direction's dependence on v_p. A coupled film's
    // differenced Jacobian is recomputed after a rejected step.
    if (coupled) {
      if (refresh_jacobian) {
        jr = coupled_jacobian(r);
        refresh_jacobian = false;
      }
    } else if (ws.film.fem().total_factorizations() != jacobian_factorization) {
      jr = velocity_jacobian();
      jacobian_factorization = ws.film.fem().total_factorizations();
    }
    const Eigen::Vector4d step = jr.partialPivLu().solve(r);
    if (!step.allFinite()) {
      throw SolverError(
          fmt::format("quasistatic force balance is singular at shaft angle {:.2f} deg",
                      phi * 180 / std::numbers::pi));
    }
    v_accepted = v;
    step_accepted = step;
    r_accepted = r_norm;
    damping = 1.0;
    v -= step;
    if (iter == kQuasistaticMaxIterations - 1) {
      throw SolverError(
          fmt::format("quasistatic force balance did not converge at shaft angle {:.2f} deg",
                      phi * 180 / std::numbers::pi));
    }
  }
  if (t != ws.time) {
    ws.previous_velocity = ws.velocity;
    ws.previous_time = ws.time;
    ws.time = t;
  }
  for (int i = 0; i < 4; ++i) ws.velocity[static_cast<std::size_t>(i)] = v[i];
  ws.snapshot.time = t;
  ws.snapshot.shaft_angle = phi;
  ws.snapshot.q = {n.q[0] + e[0], y_o, z_o, e[2], e[3], phi};
  const double ydot = n.qdot[1] + v[1];
  ws.snapshot.qdot = {n.qdot[0] + v[0], ydot, -(ydot + l_hc * v[2]) * tan_tilt, v[2], v[3], omega};
  ws.snapshot.film = s;
  ws.snapshot.swash_reaction_normal = -lambda1;
  ws.snapshot.shaft_torque = 0.0;
  ws.snapshot.constraint_residual = 0.0;  // the constraint holds exactly in this model
  ws.snapshot.quasistatic_residual = std::max(std::abs(r[0]), std::abs(r[1]));
}

}  // namespace pg::dynamics
