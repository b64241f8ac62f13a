#include "dynamics/piston_model.hpp"

#include <Eigen/Dense>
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

// The dynamic state is the deviation from the nominal motion, y = (q − q_nom(t),
// q̇ − q̇_nom(t)) with q_nom = (R sin ωt, R cos ωt, l_hc − R tanγ cos ωt, 0, 0, ωt): the
// micro-motion is then O(c) in every component, which the tolerances need.
PistonModel::PistonModel(const io::Case& c, film::FilmSolver& film)
    : case_(c),
      film_(film),
      kinematics_(c),
      chamber_(c.chamber),
      quasistatic_(c.dynamics.model == io::DynamicsModel::kQuasistatic),
      mass_(c.piston.mass),
      jx_(c.piston.inertia_x),
      jy_(c.piston.inertia_y),
      jz_(c.pump.block_inertia),
      l_hc_(c.piston.head_to_com),
      tan_tilt_(std::tan(c.pump.tilt)),
      pitch_radius_(c.pump.pitch_radius),
      omega_(c.pump.shaft_speed),
      area_(std::numbers::pi * c.piston.radius * c.piston.radius),
      chi_(c.dynamics.baumgarte_chi),
      kappa_(c.dynamics.baumgarte_kappa),
      gravity_(c.dynamics.gravity) {
  // Φ_1 = z_O − l_hc + (y_O + l_hc θ_x) tanγ (head on the swash plate), Φ_2 = φ − ωt.
  phi_q_[0] = {0.0, tan_tilt_, 1.0, l_hc_ * tan_tilt_, 0.0, 0.0};
  phi_q_[1] = {0.0, 0.0, 0.0, 0.0, 0.0, 1.0};
  m_inv_ = {1.0 / mass_, 1.0 / mass_, 1.0 / mass_, 1.0 / jx_, 1.0 / jy_, 1.0 / jz_};
  double s[2][2] = {{0, 0}, {0, 0}};
  for (int a = 0; a < 2; ++a) {
    for (int b = 0; b < 2; ++b) {
      for (int i = 0; i < 6; ++i) s[a][b] += phi_q_[a][i] * m_inv_[i] * phi_q_[b][i];
    }
  }
  const double det = s[0][0] * s[1][1] - s[0][1] * s[1][0];
  s_inv_ = {{{s[1][1] / det, -s[0][1] / det}, {-s[1][0] / det, s[0][0] / det}}};
}

void PistonModel::state_scales(double* scale) const {
  const double c = case_.bore.clearance;
  const double tilt = c / case_.piston.length;
  if (quasistatic_) {
    scale[0] = scale[1] = c;
    scale[2] = scale[3] = tilt;
    return;
  }
  const double pos[6] = {c, c, c, tilt, tilt, c / pitch_radius_};
  for (int i = 0; i < 6; ++i) {
    scale[i] = pos[i];
    scale[6 + i] = omega_ * pos[i];
  }
}

void PistonModel::absolute_tolerances(double position_tolerance, double rate_tolerance,
                                      double* atol) const {
  state_scales(atol);
  const int positions = quasistatic_ ? 4 : 6;  // the dynamic model's rates follow
  for (int i = 0; i < state_size(); ++i) {
    atol[i] *= i < positions ? position_tolerance : rate_tolerance;
  }
}

void PistonModel::initial_state(double, double* y) const {
  for (int i = 0; i < state_size(); ++i) y[i] = 0.0;  // concentric, aligned, nominal
}

// y = q − q_nom: x_O − R sin ωt = e_x, y_O − R cos ωt = e_y, z_O from Φ_1 = 0, φ = ωt; the
// rates likewise (φ̇ = ω, so ė_x = ẋ_O − ẋ_nom).
void PistonModel::state_from_micro(const std::array<double, 4>& position,
                                   const std::array<double, 4>& velocity, double* y) const {
  if (quasistatic_) {
    for (int i = 0; i < 4; ++i) y[i] = position[static_cast<std::size_t>(i)];
    return;
  }
  // The same linear map for the positions (y[0..5]) and the rates (y[6..11]).
  for (int half = 0; half < 2; ++half) {
    const std::array<double, 4>& v = half == 0 ? position : velocity;
    double* out = y + static_cast<std::ptrdiff_t>(6) * half;
    out[0] = v[0];
    out[1] = v[1];
    out[2] = -(v[1] + l_hc_ * v[2]) * tan_tilt_;
    out[3] = v[2];
    out[4] = v[3];
    out[5] = 0.0;
  }
}

namespace {
struct Nominal {
  Vec6 q, qdot, qddot;
};
Nominal nominal(double t, double R, double w, double tan_g, double l_hc) {
  const double phi = w * t;
  const double s = std::sin(phi);
  const double c = std::cos(phi);
  Nominal n;
  n.q = {R * s, R * c, l_hc - R * tan_g * c, 0.0, 0.0, phi};
  n.qdot = {R * w * c, -R * w * s, R * tan_g * w * s, 0.0, 0.0, w};
  n.qddot = {-R * w * w * s, -R * w * w * c, R * tan_g * w * w * c, 0.0, 0.0, 0.0};
  return n;
}
}  // namespace

void PistonModel::film_state_dynamic(double, const double* q, const double* qdot,
                                     film::FilmState& s) const {
  const double phi = q[5];
  const double sp = std::sin(phi);
  const double cp = std::cos(phi);
  const pump::GapEdges e = kinematics_.edges_at_z(q[2]);
  s.outer_edge = e.outer;
  s.inner_edge = e.inner;
  s.axial_velocity = qdot[2];
  s.sliding_velocity = qdot[5] * case_.piston.radius;
  s.case_pressure = 0.0;
  s.chamber_pressure = chamber_(phi);
  s.ecc_x = q[0] - pitch_radius_ * sp;
  s.ecc_y = q[1] - pitch_radius_ * cp;
  s.tilt_x = q[3];
  s.tilt_y = q[4];
  s.ecc_x_rate = qdot[0] - pitch_radius_ * qdot[5] * cp;
  s.ecc_y_rate = qdot[1] + pitch_radius_ * qdot[5] * sp;
  s.tilt_x_rate = qdot[3];
  s.tilt_y_rate = qdot[4];
}

// docs/model.md §8: Q = (F_x + F_fx, F_y + F_fy, F_fz − p_DC A_p, M_x + M_fx, M_y + M_fy, 0) + m g.
Vec6 PistonModel::generalised_forces(const film::FilmLoads& l, double chamber_pressure) const {
  return {l.force_x + l.friction_force_x + mass_ * gravity_[0],
          l.force_y + l.friction_force_y + mass_ * gravity_[1],
          l.friction_force_axial - chamber_pressure * area_ + mass_ * gravity_[2],
          l.moment_x + l.friction_moment_x,
          l.moment_y + l.friction_moment_y,
          0.0};
}

std::array<double, 2> PistonModel::constraints(double t, const Vec6& q) const {
  return {q[2] - l_hc_ + (q[1] + l_hc_ * q[3]) * tan_tilt_, q[5] - omega_ * t};
}

// [M Φ_qᵀ; Φ_q 0] [q̈; λ] = [Q; −2χΦ̇ − κ²Φ]  (γ_c = 0: the constraints are linear in q).
void PistonModel::accelerations(double t, const double* q, const double* qdot, const Vec6& Q,
                                double* qddot, double* lambda) const {
  const auto [phi1, phi2] = constraints(t, {q[0], q[1], q[2], q[3], q[4], q[5]});
  double dphi[2] = {0.0, -omega_};
  for (int i = 0; i < 6; ++i) {
    dphi[0] += phi_q_[0][i] * qdot[i];
    dphi[1] += phi_q_[1][i] * qdot[i];
  }
  const double rhs_c[2] = {-2 * chi_ * dphi[0] - kappa_ * kappa_ * phi1,
                           -2 * chi_ * dphi[1] - kappa_ * kappa_ * phi2};
  double b[2] = {-rhs_c[0], -rhs_c[1]};
  for (int a = 0; a < 2; ++a) {
    for (int i = 0; i < 6; ++i) b[a] += phi_q_[a][i] * m_inv_[i] * Q[i];
  }
  const double lam[2] = {s_inv_[0][0] * b[0] + s_inv_[0][1] * b[1],
                         s_inv_[1][0] * b[0] + s_inv_[1][1] * b[1]};
  for (int i = 0; i < 6; ++i) {
    qddot[i] = m_inv_[i] * (Q[i] - phi_q_[0][i] * lam[0] - phi_q_[1][i] * lam[1]);
  }
  if (lambda) {
    lambda[0] = lam[0];
    lambda[1] = lam[1];
  }
}

const PistonSnapshot& PistonModel::evaluate(double t, const double* y) {
  if (quasistatic_) {
    quasistatic_solve(t, y);
    return snap_;
  }
  const Nominal n = nominal(t, pitch_radius_, omega_, tan_tilt_, l_hc_);
  Vec6 q, qdot;
  for (int i = 0; i < 6; ++i) {
    q[static_cast<std::size_t>(i)] = n.q[static_cast<std::size_t>(i)] + y[i];
    qdot[static_cast<std::size_t>(i)] = n.qdot[static_cast<std::size_t>(i)] + y[6 + i];
  }
  film::FilmState s;
  film_state_dynamic(t, q.data(), qdot.data(), s);
  const film::FilmLoads& loads = film_.solve(s);
  const Vec6 Q = generalised_forces(loads, s.chamber_pressure);
  double qddot[6];
  double lambda[2];
  accelerations(t, q.data(), qdot.data(), Q, qddot, lambda);
  snap_.time = t;
  snap_.shaft_angle = q[5];
  snap_.q = q;
  snap_.qdot = qdot;
  snap_.film = s;
  snap_.loads = loads;
  // −Φ_qᵀλ is the reaction on the piston: its z part is −λ_1.
  snap_.swash_reaction_normal = -lambda[0];
  snap_.shaft_torque = -lambda[1];
  snap_.constraint_residual = std::abs(constraints(t, q)[0]);
  snap_.quasistatic_residual = 0.0;
  // Keep the accelerations for rhs().
  for (int i = 0; i < 6; ++i) {
    qs_accel_[static_cast<std::size_t>(i)] = qddot[i] - n.qddot[static_cast<std::size_t>(i)];
  }
  return snap_;
}

void PistonModel::rhs(double t, const double* y, double* ydot) {
  evaluate(t, y);
  if (quasistatic_) {
    for (int i = 0; i < 4; ++i) ydot[i] = qs_velocity_[static_cast<std::size_t>(i)];
    return;
  }
  for (int i = 0; i < 6; ++i) {
    ydot[i] = y[6 + i];
    ydot[6 + i] = qs_accel_[static_cast<std::size_t>(i)];
  }
}

void PistonModel::jacobian(double t, const double* y, double* jac) {
  const int n = 12;
  for (int i = 0; i < n * n; ++i) jac[i] = 0.0;
  for (int i = 0; i < 6; ++i) jac[i + n * (6 + i)] = 1.0;  // d(δq)/dt = δq̇
  // Base evaluation and the film's velocity sensitivities at it.
  evaluate(t, y);
  const PistonSnapshot base = snap_;
  const auto& d = film_.velocity_derivatives();
  auto dq_of = [](const film::LoadDerivative& l) {
    return Vec6{l.force_x + l.friction_force_x,   l.force_y + l.friction_force_y,
                l.friction_force_axial,           l.moment_x + l.friction_moment_x,
                l.moment_y + l.friction_moment_y, 0.0};
  };
  const double sp = std::sin(base.q[5]);
  const double cp = std::cos(base.q[5]);
  std::array<Vec6, 6> dq_dqdot{};
  dq_dqdot[0] = dq_of(d[film::kEccXRate]);
  dq_dqdot[1] = dq_of(d[film::kEccYRate]);
  dq_dqdot[2] = dq_of(d[film::kAxialVelocity]);
  dq_dqdot[3] = dq_of(d[film::kTiltXRate]);
  dq_dqdot[4] = dq_of(d[film::kTiltYRate]);
  for (int i = 0; i < 6; ++i) {
    dq_dqdot[5][static_cast<std::size_t>(i)] =
        -pitch_radius_ * cp * dq_dqdot[0][static_cast<std::size_t>(i)] +
        pitch_radius_ * sp * dq_dqdot[1][static_cast<std::size_t>(i)];
  }
  // Position columns by forward differences of film solves.
  const Vec6 q0 = base.q;
  const Vec6 qd0 = base.qdot;
  const Vec6 Q0 = generalised_forces(base.loads, base.film.chamber_pressure);
  const double c = case_.bore.clearance;
  const double steps[6] = {
      1e-4 * c, 1e-4 * c, 1e-4 * c, 1e-4 * c / case_.piston.length, 1e-4 * c / case_.piston.length,
      1e-7};
  std::array<Vec6, 6> dq_dq{};
  for (int j = 0; j < 6; ++j) {
    Vec6 q = q0;
    q[static_cast<std::size_t>(j)] += steps[j];
    film::FilmState s;
    film_state_dynamic(t, q.data(), qd0.data(), s);
    const Vec6 Q = generalised_forces(film_.solve(s), s.chamber_pressure);
    for (int i = 0; i < 6; ++i) {
      dq_dq[static_cast<std::size_t>(j)][static_cast<std::size_t>(i)] =
          (Q[static_cast<std::size_t>(i)] - Q0[static_cast<std::size_t>(i)]) / steps[j];
    }
  }
  // q̈ is linear in (Q, Baumgarte terms): column j of ∂q̈/∂q̇ is the acceleration response to
  // dQ = ∂Q/∂q̇_j with the constraint right-hand side −2χ Φ_q e_j (and likewise for q).
  auto response = [&](const Vec6& dQ, int j, double factor, double* out) {
    double b[2];
    for (int a = 0; a < 2; ++a) {
      b[a] = factor * phi_q_[a][static_cast<std::size_t>(j)];  // −∂c/∂(q_j or q̇_j)
      for (int i = 0; i < 6; ++i)
        b[a] += phi_q_[a][static_cast<std::size_t>(i)] * m_inv_[static_cast<std::size_t>(i)] *
                dQ[static_cast<std::size_t>(i)];
    }
    const double lam0 = s_inv_[0][0] * b[0] + s_inv_[0][1] * b[1];
    const double lam1 = s_inv_[1][0] * b[0] + s_inv_[1][1] * b[1];
    for (int i = 0; i < 6; ++i) {
      const auto ii = static_cast<std::size_t>(i);
      out[i] = m_inv_[ii] * (dQ[ii] - phi_q_[0][ii] * lam0 - phi_q_[1][ii] * lam1);
    }
  };
  for (int j = 0; j < 6; ++j) {
    double col[6];
    response(dq_dq[static_cast<std::size_t>(j)], j, kappa_ * kappa_, col);  // ∂c/∂q_j = −κ² Φ_q,j
    for (int i = 0; i < 6; ++i) jac[(6 + i) + n * j] = col[i];
    response(dq_dqdot[static_cast<std::size_t>(j)], j, 2 * chi_, col);  // ∂c/∂q̇_j = −2χ Φ_q,j
    for (int i = 0; i < 6; ++i) jac[(6 + i) + n * (6 + j)] = col[i];
  }
}

std::array<double, 4> PistonModel::micro_position(double t, const double* y) const {
  if (quasistatic_) return {y[0], y[1], y[2], y[3]};
  const double phi = omega_ * t + y[5];
  const Nominal n = nominal(t, pitch_radius_, omega_, tan_tilt_, l_hc_);
  return {n.q[0] + y[0] - pitch_radius_ * std::sin(phi),
          n.q[1] + y[1] - pitch_radius_ * std::cos(phi), y[3], y[4]};
}

std::array<double, 4> PistonModel::micro_velocity(double, const double* y) const {
  if (quasistatic_) return qs_velocity_;
  return {y[6], y[7], y[9], y[10]};
}

// Quasistatic model: neglect the micro-motion inertia; the squeeze velocities v = (ė_x, ė_y,
// θ̇_x, θ̇_y) satisfy the four in-plane balances, with λ_1 from the axial one:
//   x: Q_x − m ẍ_nom = 0, y: Q_y − λ_1 tanγ − m ÿ_nom = 0, θ_x: Q_θx − λ_1 l_hc tanγ = 0,
//   θ_y: Q_θy = 0, λ_1 = Q_z − m z̈_nom, and z_O, ż_O follow the swash-plate constraint.
// The residual is affine in v at a fixed active set, so Newton with the film's velocity
// Jacobian converges in one or two steps.
void PistonModel::quasistatic_solve(double t, const double* e) {
  const Nominal n = nominal(t, pitch_radius_, omega_, tan_tilt_, l_hc_);
  const double phi = omega_ * t;
  const double y_o = n.q[1] + e[1];
  const double z_o = l_hc_ - (y_o + l_hc_ * e[2]) * tan_tilt_;
  film::FilmState s;
  const pump::GapEdges edges = kinematics_.edges_at_z(z_o);
  s.outer_edge = edges.outer;
  s.inner_edge = edges.inner;
  s.sliding_velocity = omega_ * case_.piston.radius;
  s.chamber_pressure = chamber_(phi);
  s.ecc_x = e[0];
  s.ecc_y = e[1];
  s.tilt_x = e[2];
  s.tilt_y = e[3];
  Eigen::Vector4d v(qs_velocity_[0], qs_velocity_[1], qs_velocity_[2], qs_velocity_[3]);
  // Predictor: the integrator and the sampling loop mostly move forward in time, so the
  // velocities extrapolated linearly from the last two balances start Newton closer than the
  // last velocities (measured: 17 % fewer film solves on the baseline). Only the starting
  // point changes; the balance is converged to the same tolerance.
  const double dt_hist = qs_time_ - qs_prev_time_;
  if (qs_prev_time_ >= 0.0 && dt_hist > 0.0 && t > qs_time_ && t - qs_time_ <= 2.0 * dt_hist) {
    const double a = (t - qs_time_) / dt_hist;
    for (int i = 0; i < 4; ++i) {
      const auto k = static_cast<std::size_t>(i);
      v[i] = qs_velocity_[k] + a * (qs_velocity_[k] - qs_prev_velocity_[k]);
    }
  }
  const double force_scale =
      s.chamber_pressure * area_ + mass_ * omega_ * omega_ * pitch_radius_ + 1.0;
  auto residual = [&](const Vec6& Q, double& lambda1) {
    lambda1 = Q[2] - mass_ * n.qddot[2];
    return Eigen::Vector4d(Q[0] - mass_ * n.qddot[0],
                           Q[1] - lambda1 * tan_tilt_ - mass_ * n.qddot[1],
                           Q[3] - lambda1 * l_hc_ * tan_tilt_, Q[4]);
  };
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
    const auto& d = film_.velocity_derivatives();
    auto dq_of = [](const film::LoadDerivative& l) {
      return Vec6{l.force_x + l.friction_force_x,   l.force_y + l.friction_force_y,
                  l.friction_force_axial,           l.moment_x + l.friction_moment_x,
                  l.moment_y + l.friction_moment_y, 0.0};
    };
    const Vec6 dv = dq_of(d[film::kAxialVelocity]);
    Vec6 cols[4] = {dq_of(d[film::kEccXRate]), dq_of(d[film::kEccYRate]),
                    dq_of(d[film::kTiltXRate]), dq_of(d[film::kTiltYRate])};
    for (int i = 0; i < 6; ++i) {
      cols[1][static_cast<std::size_t>(i)] += -tan_tilt_ * dv[static_cast<std::size_t>(i)];
      cols[2][static_cast<std::size_t>(i)] += -l_hc_ * tan_tilt_ * dv[static_cast<std::size_t>(i)];
    }
    Eigen::Matrix4d j;
    for (int k = 0; k < 4; ++k) {
      const Vec6& dq = cols[k];
      j.col(k) << dq[0], dq[1] - dq[2] * tan_tilt_, dq[3] - dq[2] * l_hc_ * tan_tilt_, dq[4];
    }
    return j;
  };
  Eigen::Matrix4d jr = Eigen::Matrix4d::Zero();
  long jacobian_factorization = -1;  // the factorisation jr was computed with
  for (int iter = 0; iter < kQuasistaticMaxIterations; ++iter) {
    s.ecc_x_rate = v[0];
    s.ecc_y_rate = v[1];
    s.tilt_x_rate = v[2];
    s.tilt_y_rate = v[3];
    const double ydot = n.qdot[1] + v[1];
    s.axial_velocity = -(ydot + l_hc_ * v[2]) * tan_tilt_;
    const film::FilmLoads& loads = film_.solve(s);
    const Vec6 Q = generalised_forces(loads, s.chamber_pressure);
    r = residual(Q, lambda1);
    const double length_scale = case_.piston.length;
    const double r_norm = std::max({std::abs(r[0]), std::abs(r[1]), std::abs(r[2]) / length_scale,
                                    std::abs(r[3]) / length_scale});
    snap_.loads = loads;
    if (r_norm < kQuasistaticTolerance * force_scale && iter > 0) break;
    if (iter > 0 && r_norm >= r_accepted && damping > 1.0 / 64) {
      damping *= 0.5;
      v = v_accepted - damping * step_accepted;
      continue;
    }
    // Chord Newton: the Jacobian is recomputed only when the active set (and so the
    // factorisation) changed; at a fixed set the residual is affine in v and the Jacobian
    // exact up to the contact-friction direction's dependence on v_p.
    if (film_.fem().total_factorizations() != jacobian_factorization) {
      jr = velocity_jacobian();
      jacobian_factorization = film_.fem().total_factorizations();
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
  if (t != qs_time_) {
    qs_prev_velocity_ = qs_velocity_;
    qs_prev_time_ = qs_time_;
    qs_time_ = t;
  }
  for (int i = 0; i < 4; ++i) qs_velocity_[static_cast<std::size_t>(i)] = v[i];
  snap_.time = t;
  snap_.shaft_angle = phi;
  snap_.q = {n.q[0] + e[0], y_o, z_o, e[2], e[3], phi};
  const double ydot = n.qdot[1] + v[1];
  snap_.qdot = {n.qdot[0] + v[0], ydot, -(ydot + l_hc_ * v[2]) * tan_tilt_, v[2], v[3], omega_};
  snap_.film = s;
  snap_.swash_reaction_normal = -lambda1;
  snap_.shaft_torque = 0.0;
  snap_.constraint_residual = 0.0;  // the constraint holds exactly in this model
  snap_.quasistatic_residual = std::max(std::abs(r[0]), std::abs(r[1]));
}

}  // namespace pg::dynamics
