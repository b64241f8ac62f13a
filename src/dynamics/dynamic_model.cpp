#include "dynamics/dynamic_model.hpp"

#include <cmath>

namespace pg::dynamics {

// The dynamic state is the deviation from the nominal motion, y = (q − q_nom(t),
// q̇ − q̇_nom(t)) (pump::PumpModel::nominal_motion): the micro-motion is then O(c) in every
// component, which the tolerances need.
DynamicModel::DynamicModel(const io::Case& c, std::shared_ptr<const film::FilmModel> film)
    : MicroMotionModel(c, std::move(film)),
      chi_(c.dynamics.baumgarte_chi),
      kappa_(c.dynamics.baumgarte_kappa) {
  const double tan_g = pump().tan_tilt();
  const double l_hc = pump().head_to_com();
  // Φ_1 = z_O − l_hc + (y_O + l_hc θ_x) tanγ (head on the swash plate), Φ_2 = φ − ωt.
  phi_q_[0] = {0.0, tan_g, 1.0, l_hc * tan_g, 0.0, 0.0};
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

std::unique_ptr<MotionWorkspace> DynamicModel::make_workspace() const {
  return std::make_unique<DynamicWorkspace>(film());
}

void DynamicModel::state_scales(double* scale) const {
  const double tilt = clearance_ / piston_length_;
  const double pos[6] = {clearance_, clearance_, clearance_,
                         tilt,       tilt,       clearance_ / pump().pitch_radius()};
  for (int i = 0; i < 6; ++i) {
    scale[i] = pos[i];
    scale[6 + i] = omega() * pos[i];
  }
}

// y = q − q_nom: x_O − R sin ωt = e_x, y_O − R cos ωt = e_y, z_O from Φ_1 = 0, φ = ωt; the
// rates likewise (φ̇ = ω, so ė_x = ẋ_O − ẋ_nom).
void DynamicModel::state_from_micro(const std::array<double, 4>& position,
                                    const std::array<double, 4>& velocity, double* y) const {
  const double tan_g = pump().tan_tilt();
  const double l_hc = pump().head_to_com();
  // The same linear map for the positions (y[0..5]) and the rates (y[6..11]).
  for (int half = 0; half < 2; ++half) {
    const std::array<double, 4>& v = half == 0 ? position : velocity;
    double* out = y + static_cast<std::ptrdiff_t>(6) * half;
    out[0] = v[0];
    out[1] = v[1];
    out[2] = -(v[1] + l_hc * v[2]) * tan_g;
    out[3] = v[2];
    out[4] = v[3];
    out[5] = 0.0;
  }
}

void DynamicModel::film_pose(double t, const double* y, film::FilmState& s) const {
  const pump::NominalMotion n = pump().nominal_motion(t);
  Vec6 q, qdot;
  for (std::size_t i = 0; i < 6; ++i) {
    q[i] = n.q[i] + y[i];
    qdot[i] = n.qdot[i] + y[6 + i];
  }
  film_state(t, q.data(), qdot.data(), s);
}

void DynamicModel::film_state(double t, const double* q, const double* qdot,
                              film::FilmState& s) const {
  const double phi = q[5];
  const double sp = std::sin(phi);
  const double cp = std::cos(phi);
  const double r = pump().pitch_radius();
  s = film().state_at(phi, q[2]);
  s.time = t;
  s.axial_velocity = qdot[2];
  s.sliding_velocity = qdot[5] * pump().piston_radius();  // φ̇ R_p
  s.ecc_x = q[0] - r * sp;
  s.ecc_y = q[1] - r * cp;
  s.tilt_x = q[3];
  s.tilt_y = q[4];
  s.ecc_x_rate = qdot[0] - r * qdot[5] * cp;
  s.ecc_y_rate = qdot[1] + r * qdot[5] * sp;
  s.tilt_x_rate = qdot[3];
  s.tilt_y_rate = qdot[4];
}

std::array<double, 2> DynamicModel::constraints(double t, const Vec6& q) const {
  const double l_hc = pump().head_to_com();
  return {q[2] - l_hc + (q[1] + l_hc * q[3]) * pump().tan_tilt(), q[5] - omega() * t};
}

// [M Φ_qᵀ; Φ_q 0] [q̈; λ] = [Q; −2χΦ̇ − κ²Φ]  (γ_c = 0: the constraints are linear in q).
void DynamicModel::accelerations(double t, const double* q, const double* qdot, const Vec6& Q,
                                 double* qddot, double* lambda) const {
  const auto [phi1, phi2] = constraints(t, {q[0], q[1], q[2], q[3], q[4], q[5]});
  double dphi[2] = {0.0, -omega()};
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

const PistonSnapshot& DynamicModel::evaluate(double t, const double* y,
                                             MotionWorkspace& mws) const {
  auto& ws = static_cast<DynamicWorkspace&>(mws);
  const pump::NominalMotion n = pump().nominal_motion(t);
  Vec6 q, qdot;
  for (int i = 0; i < 6; ++i) {
    q[static_cast<std::size_t>(i)] = n.q[static_cast<std::size_t>(i)] + y[i];
    qdot[static_cast<std::size_t>(i)] = n.qdot[static_cast<std::size_t>(i)] + y[6 + i];
  }
  film::FilmState s;
  film_state(t, q.data(), qdot.data(), s);
  const film::FilmLoads& loads = film::solve(film(), ws.film, s);
  const Vec6 Q = generalised_forces(loads, s.chamber_pressure);
  double qddot[6];
  double lambda[2];
  accelerations(t, q.data(), qdot.data(), Q, qddot, lambda);
  PistonSnapshot& snap = ws.snapshot;
  snap.time = t;
  snap.shaft_angle = q[5];
  snap.q = q;
  snap.qdot = qdot;
  snap.film = s;
  snap.loads = loads;
  // −Φ_qᵀλ is the reaction on the piston: its z part is −λ_1.
  snap.swash_reaction_normal = -lambda[0];
  snap.shaft_torque = -lambda[1];
  snap.constraint_residual = std::abs(constraints(t, q)[0]);
  snap.quasistatic_residual = 0.0;
  for (int i = 0; i < 6; ++i) {
    ws.acceleration[static_cast<std::size_t>(i)] = qddot[i] - n.qddot[static_cast<std::size_t>(i)];
  }
  return snap;
}

void DynamicModel::rhs(double t, const double* y, double* ydot, MotionWorkspace& mws) const {
  evaluate(t, y, mws);
  const auto& ws = static_cast<const DynamicWorkspace&>(mws);
  for (int i = 0; i < 6; ++i) {
    ydot[i] = y[6 + i];
    ydot[6 + i] = ws.acceleration[static_cast<std::size_t>(i)];
  }
}

// q̈ is linear in (Q, Baumgarte terms): column j of ∂q̈/∂q̇ is the acceleration response to
// dQ = ∂Q/∂q̇_j with the constraint right-hand side −2χ Φ_q e_j (and likewise for q).
void DynamicModel::acceleration_response(const Vec6& dQ, int j, double factor, double* out) const {
  double b[2];
  for (int a = 0; a < 2; ++a) {
    b[a] = factor * phi_q_[a][static_cast<std::size_t>(j)];  // −∂c/∂(q_j or q̇_j)
    for (int i = 0; i < 6; ++i) {
      b[a] += phi_q_[a][static_cast<std::size_t>(i)] * m_inv_[static_cast<std::size_t>(i)] *
              dQ[static_cast<std::size_t>(i)];
    }
  }
  const double lam0 = s_inv_[0][0] * b[0] + s_inv_[0][1] * b[1];
  const double lam1 = s_inv_[1][0] * b[0] + s_inv_[1][1] * b[1];
  for (int i = 0; i < 6; ++i) {
    const auto ii = static_cast<std::size_t>(i);
    out[i] = m_inv_[ii] * (dQ[ii] - phi_q_[0][ii] * lam0 - phi_q_[1][ii] * lam1);
  }
}

void DynamicModel::jacobian(double t, const double* y, double* jac, MotionWorkspace& mws) const {
  auto& ws = static_cast<DynamicWorkspace&>(mws);
  const int n = 12;
  for (int i = 0; i < n * n; ++i) jac[i] = 0.0;
  for (int i = 0; i < 6; ++i) jac[i + n * (6 + i)] = 1.0;  // d(δq)/dt = δq̇
  // Base evaluation and the film's velocity sensitivities at it.
  const PistonSnapshot base = evaluate(t, y, ws);
  const bool coupled = film().coupled();
  const double r = pump().pitch_radius();
  const double sp = std::sin(base.q[5]);
  const double cp = std::cos(base.q[5]);
  std::array<Vec6, 6> dq_dqdot{};
  if (!coupled) {
    const auto& d = film::velocity_derivatives(film(), ws.film);
    dq_dqdot[0] = generalised_force_derivative(d[film::kEccXRate]);
    dq_dqdot[1] = generalised_force_derivative(d[film::kEccYRate]);
    dq_dqdot[2] = generalised_force_derivative(d[film::kAxialVelocity]);
    dq_dqdot[3] = generalised_force_derivative(d[film::kTiltXRate]);
    dq_dqdot[4] = generalised_force_derivative(d[film::kTiltYRate]);
  }
  const Vec6 Q0 = generalised_forces(base.loads, base.film.chamber_pressure);
  const double c = clearance_;
  // A coupled film (deformation, μ(p)): the film's back-substitutions would hold the
  // deformation and the viscosity fixed, so the velocity columns are forward differences of
  // coupled solves instead, each started from the base solve (docs/theory.md, coupled solver).
  // Steps of 1e−3 of the rates' scales: at 1e−4 the coupled solve's tolerance (1e−6 of the
  // deformation) shows in the differences (measured 0.5 % against central differences).
  // Only the four micro-motion coordinates (e_x, e_y, θ_x, θ_y) are differenced: the film
  // sees φ (and φ̇) through them by the chain rule below, and z (ż) only through the gap's
  // length and the Couette velocity, O(c/L) of the eccentricities' effect, while both are
  // held by the constraints' Baumgarte terms; 8 coupled solves per Jacobian instead of 12.
  if (coupled) {
    constexpr std::array<int, 4> kMicro = {0, 1, 3, 4};
    double scales[12];
    state_scales(scales);
    for (const int j : kMicro) {
      const double vstep = 1e-3 * scales[6 + j];
      Vec6 qdot = base.qdot;
      qdot[static_cast<std::size_t>(j)] += vstep;
      film::FilmState s;
      film_state(t, base.q.data(), qdot.data(), s);
      ws.probe.warm_start_from(ws.film);
      const Vec6 Q = generalised_forces(film::solve(film(), ws.probe, s), s.chamber_pressure);
      for (int i = 0; i < 6; ++i) {
        const auto ii = static_cast<std::size_t>(i);
        dq_dqdot[static_cast<std::size_t>(j)][ii] = (Q[ii] - Q0[ii]) / vstep;
      }
    }
  }
  // φ̇ through the eccentricities' rates: ė_x = ẋ_O − R φ̇ cos φ, ė_y = ẏ_O + R φ̇ sin φ.
  for (int i = 0; i < 6; ++i) {
    const auto ii = static_cast<std::size_t>(i);
    dq_dqdot[5][ii] = -r * cp * dq_dqdot[0][ii] + r * sp * dq_dqdot[1][ii];
  }
  // Position columns by forward differences of film solves, in the probe workspace.
  const double steps[6] = {
      1e-4 * c, 1e-4 * c, 1e-4 * c, 1e-4 * c / piston_length_, 1e-4 * c / piston_length_, 1e-7};
  std::array<Vec6, 6> dq_dq{};
  for (int j = 0; j < 6; ++j) {
    if (coupled && (j == 2 || j == 5)) continue;  // see the velocity columns
    Vec6 q = base.q;
    q[static_cast<std::size_t>(j)] += steps[j];
    film::FilmState s;
    film_state(t, q.data(), base.qdot.data(), s);
    ws.probe.warm_start_from(ws.film);  // each perturbation starts from the base's active set
    const Vec6 Q = generalised_forces(film::solve(film(), ws.probe, s), s.chamber_pressure);
    for (int i = 0; i < 6; ++i) {
      const auto ii = static_cast<std::size_t>(i);
      dq_dq[static_cast<std::size_t>(j)][ii] = (Q[ii] - Q0[ii]) / steps[j];
    }
  }
  if (coupled) {
    // e_x = x_O − R sin φ, e_y = y_O − R cos φ and their rates (above) depend on φ.
    const double phidot = base.qdot[5];
    for (int i = 0; i < 6; ++i) {
      const auto ii = static_cast<std::size_t>(i);
      dq_dq[5][ii] = -r * cp * dq_dq[0][ii] + r * sp * dq_dq[1][ii] +
                     r * phidot * sp * dq_dqdot[0][ii] + r * phidot * cp * dq_dqdot[1][ii];
    }
  }
  for (int j = 0; j < 6; ++j) {
    double col[6];
    acceleration_response(dq_dq[static_cast<std::size_t>(j)], j, kappa_ * kappa_,
                          col);  // ∂c/∂q_j = −κ² Φ_q,j
    for (int i = 0; i < 6; ++i) jac[(6 + i) + n * j] = col[i];
    acceleration_response(dq_dqdot[static_cast<std::size_t>(j)], j, 2 * chi_,
                          col);  // ∂c/∂q̇_j = −2χ Φ_q,j
    for (int i = 0; i < 6; ++i) jac[(6 + i) + n * (6 + j)] = col[i];
  }
}

std::array<double, 4> DynamicModel::micro_position(double t, const double* y) const {
  const double phi = omega() * t + y[5];
  const pump::NominalMotion n = pump().nominal_motion(t);
  const double r = pump().pitch_radius();
  return {n.q[0] + y[0] - r * std::sin(phi), n.q[1] + y[1] - r * std::cos(phi), y[3], y[4]};
}

std::optional<std::array<double, 4>> DynamicModel::micro_velocity(double, const double* y) const {
  return std::array<double, 4>{y[6], y[7], y[9], y[10]};
}

}  // namespace pg::dynamics
