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
// A coupled film's load noise relative to elastic.tolerance × F_ref (solve_balance).
constexpr double kCoupledLoadNoise = 1000.0;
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

bool QuasistaticModel::has_jacobian() const { return film().coupled(); }

// The integrator's own difference quotients perturb e by √ε |e| (~1e−13 m), where a coupled
// film's loads are known only to their convergence (QuasistaticModel::solve_balance, the
// film's load noise): the quotient would be noise and the integrator's Newton iteration
// fails (measured at 6.76° of the EHD baseline: the step collapsed with every balance
// converged). Steps of 1e−3 of the scales c and c/L move the film's load by ~1e2 N against
// its noise of 0.1–1 N.
void QuasistaticModel::jacobian(double t, const double* y, double* jac,
                                MotionWorkspace& mws) const {
  if (!film().coupled()) MicroMotionModel::jacobian(t, y, jac, mws);
  auto& ws = static_cast<QuasistaticWorkspace&>(mws);
  solve_balance(t, y, ws);
  const std::array<double, 4> base = ws.velocity;
  double scales[4];
  state_scales(scales);
  for (int j = 0; j < 4; ++j) {
    double e[4] = {y[0], y[1], y[2], y[3]};
    const double h = 1e-3 * scales[j];
    e[j] += h;
    solve_balance(t, e, ws);
    for (int i = 0; i < 4; ++i) {
      const auto ii = static_cast<std::size_t>(i);
      jac[i + 4 * j] = (ws.velocity[ii] - base[ii]) / h;
    }
  }
  // The next balance starts from the base's velocities (not re-solved there: every rhs and
  // evaluate solves its own balance, so only the starting point matters).
  ws.velocity = base;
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
// z_O on the swash plate for the head's y_O and the tilt θ_x (docs/model.md §1, swash plate).
double QuasistaticModel::head_axial(double y_o, double tilt_x) const {
  const double l_hc = pump().head_to_com();
  return l_hc - (y_o + l_hc * tilt_x) * pump().tan_tilt();
}

void QuasistaticModel::film_pose(double t, const double* e, film::FilmState& s) const {
  const pump::NominalMotion n = pump().nominal_motion(t);
  s = film().state_at(pump().omega() * t, head_axial(n.q[1] + e[1], e[2]));
  s.time = t;
  s.ecc_x = e[0];
  s.ecc_y = e[1];
  s.tilt_x = e[2];
  s.tilt_y = e[3];
}

void QuasistaticModel::solve_balance(double t, const double* e, QuasistaticWorkspace& ws) const {
  const pump::NominalMotion n = pump().nominal_motion(t);
  const double omega = pump().omega();
  const double tan_tilt = pump().tan_tilt();
  const double l_hc = pump().head_to_com();
  const double phi = omega * t;
  const double y_o = n.q[1] + e[1];
  const double z_o = head_axial(y_o, e[2]);
  film::FilmState s;
  film_pose(t, e, s);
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
  // The largest residual in N (the moment balances divided by L).
  auto balance_norm = [&](const Eigen::Vector4d& res) {
    return std::max({std::abs(res[0]), std::abs(res[1]), std::abs(res[2]) / piston_length_,
                     std::abs(res[3]) / piston_length_});
  };
  // The balance cannot be closed below what the film's loads are known to (a coupled
  // solve's elastic.tolerance, FilmModel::load_tolerance).
  const double balance_tolerance = std::max(kQuasistaticTolerance, film().load_tolerance());
  double lambda1 = 0.0;
  Eigen::Vector4d r;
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
  // started from the base solve (as in the dynamic model's Jacobian), at steps of
  // `fraction` of the rates' scales c ω and c ω / L.
  const bool coupled = film().coupled();
  auto coupled_jacobian = [&](const Eigen::Vector4d& r0, double fraction) {
    Eigen::Matrix4d j;
    for (int k = 0; k < 4; ++k) {
      Eigen::Vector4d vk = v;
      const double h = fraction * clearance_ * omega / (k < 2 ? 1.0 : piston_length_);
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
  if (coupled) {
    // A coupled film: Newton with a differenced Jacobian, Broyden's update after a step that
    // contracts the residual by half or more, a fresh Jacobian after one that does not,
    // and backtracking on the largest residual (docs/theory.md, quasistatic model with a
    // coupled film). Differenced columns miss the curvature over a whole Newton step:
    // measured at 4° of the EHD baseline (steps of 1e−3, a chord Jacobian), the Jacobian
    // was half the secant slope, and Newton alternated between two points with r → −r.
    const double tolerance = balance_tolerance * force_scale;
    // What the coupled film's loads are known to: its deformation converges to
    // elastic.tolerance × c, and at edge contact the contact law's slope (~1e15 Pa/m)
    // turns that into load changes of 1e2–1e3 elastic.tolerance × F_ref (measured on the
    // EHD baseline with elastic.tolerance = 1e−6, F_ref ≈ 2.5 kN: residuals that stall
    // between 6e−4 and 0.1 N at 6.6°, at 0.28 N at 6.88°, with no descent along a fresh
    // Newton step). A balance within 1e3 elastic.tolerance × F_ref whose full Newton step
    // does not descend is accepted; the velocity error it leaves (r / (∂r/∂v), ~1e−5 m/s
    // at ∂r/∂v ~ 1e5 N s/m) moves the piston by ~1e−10 m over a step of 1e−5 s, below the
    // integrator's absolute tolerance (1e−4 c = 1.5e−9 m).
    const double noise_tolerance =
        std::max(tolerance, kCoupledLoadNoise * film().load_tolerance() * force_scale);
    auto evaluate_at = [&](const Eigen::Vector4d& rates) {
      set_rates(rates, s);
      const film::FilmLoads& loads = film::solve(film(), ws.film, s);
      ws.snapshot.loads = loads;
      r = residual(generalised_forces(loads, s.chamber_pressure), lambda1);
      return balance_norm(r);
    };
    // Difference steps: 1e−3 of the rates' scales, and 1e−2 where that gives no descent:
    // at edge contact a step of 1e−3 moves the load by ~0.2 N, as much as its noise, while
    // at light load (0° of the EHD baseline) a step of 1e−2 crosses changes of the
    // cavitated set and Newton stalls at 5 N.
    constexpr double kSmallStep = 1e-3;
    constexpr double kLargeStep = 1e-2;
    double fd_step = kSmallStep;
    // The residual in N: the moment balances divided by L.
    const Eigen::Matrix4d scale_rows =
        Eigen::Vector4d(1.0, 1.0, 1.0 / piston_length_, 1.0 / piston_length_).asDiagonal();
    auto merit = [&](const Eigen::Vector4d& res) { return (scale_rows * res).norm(); };
    double r_norm = evaluate_at(v);
    Eigen::Matrix4d jac = coupled_jacobian(r, fd_step);
    bool fresh = true;  // jac was differenced at v_base, not updated since
    int newton_steps = 0;
    while (r_norm >= tolerance) {
      if (++newton_steps > kQuasistaticMaxIterations) {
        // Recoverable: at a trial state of the integrator a smaller step may avoid it.
        throw RecoverableSolverError(fmt::format(
            "quasistatic force balance did not converge at shaft angle {:.2f} deg "
            "(largest residual {:.3e} N after {} Newton steps, tolerance {:.3e} N)",
            phi * 180 / std::numbers::pi, r_norm, kQuasistaticMaxIterations, tolerance));
      }
      const Eigen::Vector4d v_base = v;
      // A copy: evaluate_at overwrites r.
      const Eigen::Vector4d r_base = r;  // NOLINT(performance-unnecessary-copy-initialization)
      const double norm_base = r_norm;
      const double merit_base = merit(r);
      bool marquardt_tried = false;
      Eigen::Vector4d step = jac.partialPivLu().solve(r);
      double fraction = 1.0;
      for (;;) {
        if (!step.allFinite()) {
          throw RecoverableSolverError(
              fmt::format("quasistatic force balance is singular at shaft angle {:.2f} deg",
                          phi * 180 / std::numbers::pi));
        }
        v = v_base - fraction * step;
        r_norm = evaluate_at(v);
        // Sufficient decrease of the scaled 2-norm (the max norm can rise along a step
        // that descends in every other sense).
        if (merit(r) <= (1.0 - 1e-4 * fraction) * merit_base) break;
        if (norm_base < noise_tolerance) {
          // Within the film's noise and the full step does not descend: what is left
          // of r is not the balance's (measured at 6.88°: from 0.11 N the step went to
          // 15 N, and backtracking gained 0.1 % a step for 40 steps).
          v = v_base;
          r_norm = evaluate_at(v);
          break;
        }
        if (fraction > 1.0 / 16) {
          fraction *= 0.5;
          continue;
        }
        if (fresh && fd_step == kLargeStep && !marquardt_tried) {
          // Levenberg–Marquardt steps (JᵀJ + μ diag JᵀJ) δ = Jᵀ r on the scaled residual,
          // μ from 1e−2 up by 10: they turn from the Newton step towards the gradient.
          marquardt_tried = true;
          const Eigen::Matrix4d js = scale_rows * jac;
          const Eigen::Matrix4d jtj = js.transpose() * js;
          const Eigen::Vector4d jtr = js.transpose() * (scale_rows * r_base);
          bool descended = false;
          for (double mu = 1e-2; mu <= 1e3 && !descended; mu *= 10) {
            Eigen::Matrix4d a = jtj;
            a.diagonal() *= 1.0 + mu;
            v = v_base - a.ldlt().solve(jtr);
            r_norm = evaluate_at(v);
            descended = v.allFinite() && merit(r) <= (1.0 - 1e-4) * merit_base;
          }
          if (descended) break;
        }
        if (fresh && fd_step == kLargeStep) {
          throw RecoverableSolverError(
              fmt::format("quasistatic force balance did not converge at shaft angle {:.2f} deg "
                          "(no descent along the Newton step; largest residual {:.3e} N, tolerance "
                          "{:.3e} N)",
                          phi * 180 / std::numbers::pi, norm_base, tolerance));
        }
        // An updated Jacobian, or one differenced at the small step, that gives no
        // descent: difference it afresh at the base, at the large step if it was fresh.
        if (fresh) fd_step = kLargeStep;
        v = v_base;
        evaluate_at(v);
        jac = coupled_jacobian(r, fd_step);
        fresh = true;
        step = jac.partialPivLu().solve(r);
        fraction = 1.0;
      }
      if (r_norm < tolerance || v == v_base) break;
      if (r_norm > 0.5 * norm_base) {
        jac = coupled_jacobian(r, fd_step);
        fresh = true;
      } else {
        // Broyden's update: J s equals the observed change of r along the step s, in the
        // scaled norm of the rates (ė in m/s, L θ̇ in m/s).
        const Eigen::Vector4d sv = v - v_base;
        const double l2 = piston_length_ * piston_length_;
        const Eigen::Vector4d w(sv[0], sv[1], sv[2] * l2, sv[3] * l2);
        const double sw = sv.dot(w);
        if (sw > 0.0) jac += (r - r_base - jac * sv) * w.transpose() / sw;
        fresh = false;
      }
    }
  } else {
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
    for (int iter = 0; iter < kQuasistaticMaxIterations; ++iter) {
      set_rates(v, s);
      const film::FilmLoads& loads = film::solve(film(), ws.film, s);
      const Vec6 Q = generalised_forces(loads, s.chamber_pressure);
      r = residual(Q, lambda1);
      const double r_norm = balance_norm(r);
      ws.snapshot.loads = loads;
      if (r_norm < balance_tolerance * force_scale && iter > 0) break;
      if (iter > 0 && r_norm >= r_accepted && damping > 1.0 / 64) {
        damping *= 0.5;
        v = v_accepted - damping * step_accepted;
        continue;
      }
      // Chord Newton: the Jacobian is recomputed only when the active set (and so the
      // factorisation) changed; at a fixed set the residual is affine in v and the Jacobian
      // exact up to the contact-friction direction's dependence on v_p.
      if (ws.film.fem().total_factorizations() != jacobian_factorization) {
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
