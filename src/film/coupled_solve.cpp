// The coupled (elastohydrodynamic) film solve of FilmWorkspace (docs/theory.md, coupled
// solver; docs/model.md §13): the bodies' response to the film's load, the Newton–Krylov
// iteration on the deformation, its continuation in the pose and its retries. The film's
// own assembly, Reynolds solve and loads are in film_solver.cpp.
#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include <fmt/format.h>
#include <Eigen/Cholesky>

#include "core/error.hpp"
#include "film/film_solver.hpp"
#include "tribology/contact.hpp"

namespace pg::film {

namespace {

// Largest change of the deformation in one coupled iteration, in clearances.
constexpr double kMaxCoupledStep = 0.25;
// Largest closing of the film at a node in one step, as a fraction of its thickness (taken
// as at least kMinFilm σ).
constexpr double kMaxClosing = 0.5;
constexpr double kMinFilm = 0.25;
// The piezoviscous step limit (docs/theory.md, coupled solver): along a Newton step the
// pressure P(q + s dq) may rise at a node by at most max(kPiezoviscousGrowth times its
// linearisation s P'(q) dq, kPiezoviscousRise times p) plus kPiezoviscousSlack p_ref (a
// node may cross the cap's knee, where P' jumps to μ_cap/μ0, as far as doubling its
// pressure); the step is shortened to the largest such s (ReducedPressure::step_fraction),
// at least kPiezoviscousMinFraction of it.
constexpr double kPiezoviscousGrowth = 2.0;
constexpr double kPiezoviscousRise = 1.0;
constexpr double kPiezoviscousSlack = 1e-3;
constexpr double kPiezoviscousMinFraction = 1.0 / 4096;
// Consecutive stalled Newton steps (no descent at 1/64 of the step) that end a warm-started
// coupled attempt early (docs/theory.md, coupled solver).
constexpr int kMaxStalls = 3;
// Pose continuation of a coupled solve (docs/theory.md, coupled solver): evaluations per
// continuation state at most, and the shortest step along the path from the last converged
// state to the requested one.
constexpr int kContinuationStepIterations = 40;
constexpr double kMinContinuationStep = 1.0 / 64;
// Full-system Newton: the Reynolds rows' residual, in elastic.tolerance, below which a Newton
// step below the tolerance counts as converged.
constexpr double kFullStepResidualBound = 1e3;
// Full-system Newton: the deformation step, in elastic.tolerance, within which an iteration
// that no longer descends counts as converged (with the load's step within the tolerance).
constexpr double kFullStallStepBound = 10.0;
// Full-system Newton: the floor of the Reynolds rows' scale, in the largest flux that p_ref
// drives through a free row.
constexpr double kFullResidualScaleFloor = 1e-4;
// GMRES of the Newton step: iterations at most (the restart is FilmWorkspace::kGmresRestart).
constexpr int kGmresMaxIterations = 90;
// The full system from earlier converged films: how many of them at most.
constexpr int kHistoryTries = 3;
// The secant predictor (docs/theory.md, coupled solver): history entries it combines at
// most besides its base; the distances from s (state_distance) between which it predicts
// (nearer, the base's deformation is the start; farther, no entry is near enough); the
// ridge regularisation of its least-squares fit (relative to the fit's scale: weights along
// nearly dependent secants stay small) and the largest sum of |weights| (extrapolation).
constexpr int kPredictorSecants = 6;
constexpr double kPredictorMinDistance = 1e-2;
constexpr double kPredictorReach = 20.0;
constexpr double kPredictorRegularisation = 1e-3;
constexpr double kPredictorMaxWeight = 2.0;

// Right-preconditioned GMRES, one cycle of at most max_it iterations (Saad, Iterative
// Methods, §9.3.2), modified Gram–Schmidt and Givens rotations: A x = b with A v = apply(v)
// and x = P⁻¹ u, P⁻¹ v = precondition(v). `achieved` is the final relative residual.
// Allocation-free on the caller's storage (basis n × (max_it + 1) at least).
template <class Apply, class Precondition>
int gmres_right(Apply&& apply, Precondition&& precondition,
                const Eigen::Ref<const Eigen::VectorXd>& b, Eigen::Ref<Eigen::VectorXd> x,
                double rtol, int max_it, Eigen::MatrixXd& basis, Eigen::MatrixXd& h,
                Eigen::VectorXd& cs, Eigen::VectorXd& sn, Eigen::VectorXd& g, Eigen::VectorXd& w,
                Eigen::VectorXd& t, double& achieved) {
  const Eigen::Index n = b.size();
  x.setZero();
  const double beta = b.norm();
  achieved = 0.0;
  if (beta == 0.0) return 0;
  basis.col(0).head(n) = b / beta;
  g.setZero();
  g[0] = beta;
  int k = 0;
  while (k < max_it) {
    precondition(basis.col(k).head(n), t.head(n));
    apply(t.head(n), w.head(n));
    for (int i = 0; i <= k; ++i) {
      h(i, k) = w.head(n).dot(basis.col(i).head(n));
      w.head(n) -= h(i, k) * basis.col(i).head(n);
    }
    const double h_next = w.head(n).norm();
    h(k + 1, k) = h_next;
    if (h_next > 0) basis.col(k + 1).head(n) = w.head(n) / h_next;
    for (int i = 0; i < k; ++i) {
      const double v = cs[i] * h(i, k) + sn[i] * h(i + 1, k);
      h(i + 1, k) = -sn[i] * h(i, k) + cs[i] * h(i + 1, k);
      h(i, k) = v;
    }
    const double r = std::hypot(h(k, k), h(k + 1, k));
    cs[k] = r > 0 ? h(k, k) / r : 1.0;
    sn[k] = r > 0 ? h(k + 1, k) / r : 0.0;
    h(k, k) = r;
    h(k + 1, k) = 0.0;
    g[k + 1] = -sn[k] * g[k];
    g[k] = cs[k] * g[k];
    ++k;
    if (std::abs(g[k]) <= rtol * beta || h_next == 0.0) break;
  }
  achieved = std::abs(g[k]) / beta;
  for (int i = k - 1; i >= 0; --i) {
    double v = g[i];
    for (int j = i + 1; j < k; ++j) v -= h(i, j) * g[j];
    g[i] = v / h(i, i);
  }
  w.head(n).setZero();
  for (int i = 0; i < k; ++i) w.head(n) += g[i] * basis.col(i).head(n);
  precondition(w.head(n), x);
  return k;
}

}  // namespace

void FilmWorkspace::coupled_warm_start(const FilmModel& m) {
  if (!coupled_warm_) {
    delta_.setZero();
    return;
  }
  // The deformation is carried in the bodies' own coordinates: the last solve's patch
  // displacements, transferred to the moved mesh. The local bed's is nodal.
  const GapElasticity* el = m.elasticity();
  if (el != nullptr && el->model == io::ElasticModel::kFiniteElement) {
    const int nt = fem_.n_theta();
    const int rows = fem_.row_hi() - fem_.row_lo() + 1;
    const int n0 = fem_.node(0, fem_.row_lo());
    const std::span<const double> theta(theta_.data(), static_cast<std::size_t>(nt));
    const auto nb = static_cast<std::size_t>(rows) * static_cast<std::size_t>(nt);
    bushing_transfer_->to_film(
        bore_patch_d_, theta,
        std::span<const double>(rows_bore_.data(), static_cast<std::size_t>(rows)),
        std::span<double>(response_bore_.data() + n0, nb));
    piston_transfer_->to_film(
        piston_patch_d_, theta,
        std::span<const double>(rows_piston_.data(), static_cast<std::size_t>(rows)),
        std::span<double>(response_piston_.data() + n0, nb));
    delta_.segment(n0, static_cast<Eigen::Index>(nb)) =
        response_bore_.segment(n0, static_cast<Eigen::Index>(nb)) +
        response_piston_.segment(n0, static_cast<Eigen::Index>(nb));
  }
}

// The rigid translation and tilt of the piston axis in a piston patch field: per ring, the
// first circumferential harmonic (a_l cos θ + b_l sin θ); a_l and b_l fitted by straight
// lines in s over the rings (least squares) and the lines' harmonic subtracted.
void FilmWorkspace::remove_rigid_motion(std::span<double> d) const {
  const auto& g = model_->elasticity()->piston->grid;
  const int nt = g.n_theta;
  const int na = g.n_axial;
  double s_mean = 0.0;
  for (int l = 0; l < na; ++l) s_mean += g.s_centre(l) / na;
  double sa = 0, sb = 0, ssa = 0, ssb = 0, ss = 0;
  for (int l = 0; l < na; ++l) {
    double a = 0.0;
    double b = 0.0;
    for (int k = 0; k < nt; ++k) {
      const double v = d[static_cast<std::size_t>(k) +
                         static_cast<std::size_t>(nt) * static_cast<std::size_t>(l)];
      a += v * ring_cos_[static_cast<std::size_t>(k)];
      b += v * ring_sin_[static_cast<std::size_t>(k)];
    }
    a *= 2.0 / nt;
    b *= 2.0 / nt;
    const double x = g.s_centre(l) - s_mean;
    sa += a;
    sb += b;
    ssa += x * a;
    ssb += x * b;
    ss += x * x;
  }
  const double a0 = sa / na;
  const double b0 = sb / na;
  const double a1 = ss > 0 ? ssa / ss : 0.0;
  const double b1 = ss > 0 ? ssb / ss : 0.0;
  for (int l = 0; l < na; ++l) {
    const double x = g.s_centre(l) - s_mean;
    const double a = a0 + a1 * x;
    const double b = b0 + b1 * x;
    for (int k = 0; k < nt; ++k) {
      d[static_cast<std::size_t>(k) + static_cast<std::size_t>(nt) * static_cast<std::size_t>(l)] -=
          a * ring_cos_[static_cast<std::size_t>(k)] + b * ring_sin_[static_cast<std::size_t>(k)];
    }
  }
}

// docs/model.md §13: the bodies' displacement under p + p_c on the gap and p_DC beyond it.
void FilmWorkspace::elastic_response(const FilmModel& m, const FilmState& s) {
  compliance(m, node_load_, s.case_pressure, s.chamber_pressure, s.chamber_pressure, response_bore_,
             response_piston_);
}

void FilmWorkspace::compliance(const FilmModel& m, const Eigen::VectorXd& node_load,
                               double p_before, double p_after, double p_dc, Eigen::VectorXd& bore,
                               Eigen::VectorXd& piston, bool scratch) {
  const GapElasticity& el = *m.elasticity();
  const int nt = fem_.n_theta();
  const int rows = fem_.row_hi() - fem_.row_lo() + 1;
  const int n0 = fem_.node(0, fem_.row_lo());
  const auto nb = static_cast<Eigen::Index>(rows) * nt;
  if (el.model == io::ElasticModel::kLocal) {
    bore.segment(n0, nb) = el.bore_compliance * node_load.segment(n0, nb);
    piston.segment(n0, nb) = el.piston_compliance * node_load.segment(n0, nb);
    return;
  }
  const std::span<const double> theta(theta_.data(), static_cast<std::size_t>(nt));
  const std::span<const double> load(node_load.data() + n0, static_cast<std::size_t>(nb));
  const std::span<const double> rows_b(rows_bore_.data(), static_cast<std::size_t>(rows));
  const std::span<const double> rows_p(rows_piston_.data(), static_cast<std::size_t>(rows));
  std::vector<double>& bore_p = scratch ? scratch_bore_p_ : bore_patch_p_;
  std::vector<double>& bore_d = scratch ? scratch_bore_d_ : bore_patch_d_;
  std::vector<double>& piston_p = scratch ? scratch_piston_p_ : piston_patch_p_;
  std::vector<double>& piston_d = scratch ? scratch_piston_d_ : piston_patch_d_;
  bushing_transfer_->to_patches(theta, rows_b, load, p_before, p_after, bore_p);
  bushing_op_->apply(bore_p, p_dc, bore_d);
  bushing_transfer_->to_film(bore_d, theta, rows_b,
                             std::span<double>(bore.data() + n0, static_cast<std::size_t>(nb)));
  piston_transfer_->to_patches(theta, rows_p, load, p_before, p_after, piston_p);
  piston_op_->apply(piston_p, p_dc, piston_d);
  if (el.remove_piston_rigid_motion) remove_rigid_motion(piston_d);
  piston_transfer_->to_film(piston_d, theta, rows_p,
                            std::span<double>(piston.data() + n0, static_cast<std::size_t>(nb)));
}

void FilmWorkspace::step_reduced_pressure(const FilmModel& m,
                                          const Eigen::Ref<const Eigen::VectorXd>& z) {
  const int n0 = fem_.node(0, fem_.row_lo());
  nk_v_.setZero();
  nk_v_.segment(n0, z.size()) = m.clearance_ * z;
  apply_residual_derivative(nk_v_, nk_dr_);  // the blocks of this Newton step
  nk_dr_ = -nk_dr_;
  fem_.solve_sensitivity(nk_dr_, nk_dp_);
}

void FilmWorkspace::newton_operator(const FilmModel& m, const Eigen::VectorXd& z,
                                    Eigen::VectorXd& out) {
  const double c = m.clearance_;
  const int n0 = fem_.node(0, fem_.row_lo());
  const auto nb = static_cast<Eigen::Index>(fem_.row_hi() - fem_.row_lo() + 1) * fem_.n_theta();
  step_reduced_pressure(m, z.segment(n0, nb));  // dp = −K⁻¹ ∂R/∂δ v at the fixed active set
  nk_load_.setZero();
  // dp = P'(q) dq with μ(p) (the FEM's unknown is q).
  if (m.variable_viscosity_) {
    nk_dp_.segment(n0, nb).array() *= q_slope_.segment(n0, nb).array();
  }
  nk_load_.segment(n0, nb) =
      nk_dp_.segment(n0, nb) + contact_slope_.segment(n0, nb).cwiseProduct(nk_v_.segment(n0, nb));
  compliance(m, nk_load_, 0.0, 0.0, 0.0, nk_bore_, nk_piston_);
  out.setZero();
  out.segment(n0, nb) =
      z.segment(n0, nb) - (nk_bore_.segment(n0, nb) + nk_piston_.segment(n0, nb)) / c;
}

// Restarted GMRES (cycles of gmres_right, kGmresRestart iterations each), over the gap's
// nodes, unpreconditioned: J = I − ∂G/∂δ is the identity plus a compact-ish operator (the
// bodies' smooth response). A diagonal preconditioner from the local film stiffness was tried
// and made the steps worse in thin-film contact (docs/results-ehd.md); so did the local
// bed's exact step as a preconditioner of the finite-element step (2026-12-17: 0.15 relative
// residual after 90 iterations where the plain iteration reaches 7e−3 in 14). z must not be
// one of the workspace's nk_ buffers: the products use nk_u_ and nk_w_, the cycles nk_r_,
// nk_dz_ and nk_t_ (until 2026-12-17 z aliased the product buffer, which doubled the step and
// lost the iterate at a restart). Allocation-free.
int FilmWorkspace::gmres(const FilmModel& m, const Eigen::VectorXd& b, Eigen::VectorXd& z,
                         double relative_tolerance) {
  const int n0 = fem_.node(0, fem_.row_lo());
  const auto nb = static_cast<Eigen::Index>(fem_.row_hi() - fem_.row_lo() + 1) * fem_.n_theta();
  z.setZero();
  const double b_norm = b.segment(n0, nb).norm();
  if (b_norm == 0.0) return 0;
  const auto apply = [&](const Eigen::Ref<const Eigen::VectorXd>& v,
                         Eigen::Ref<Eigen::VectorXd> out) {
    nk_u_.setZero();
    nk_u_.segment(n0, nb) = v;
    newton_operator(m, nk_u_, nk_w_);
    out = nk_w_.segment(n0, nb);
  };
  const auto identity = [](const Eigen::Ref<const Eigen::VectorXd>& v,
                           Eigen::Ref<Eigen::VectorXd> out) { out = v; };
  int total = 0;
  while (total < kGmresMaxIterations) {
    // r = b − J z, and a cycle for J dz = r.
    newton_operator(m, z, nk_w_);
    nk_r_.segment(n0, nb) = b.segment(n0, nb) - nk_w_.segment(n0, nb);
    const double beta = nk_r_.segment(n0, nb).norm();
    if (beta <= relative_tolerance * b_norm) break;
    const int cycle = std::min(kGmresRestart, kGmresMaxIterations - total);
    double achieved = 1.0;
    const int its = gmres_right(apply, identity, nk_r_.segment(n0, nb), nk_dz_.segment(n0, nb),
                                relative_tolerance * b_norm / beta, cycle, krylov_, hessenberg_,
                                givens_c_, givens_s_, gmres_g_, nk_t_, nk_q_, achieved);
    total += its;
    z.segment(n0, nb) += nk_dz_.segment(n0, nb);
    if (its < cycle) break;  // converged (or broke down) within this cycle
  }
  krylov_iterations_ += total;
  return total;
}

// At gap node n with film pressure p: node_load_ = p + p_c(h) and contact_slope_ = ∂p_c/∂h
// ≤ 0 by a central difference (Greenwood–Tripp is smooth), h = h_rigid + δ. Returns the load.
// Both coupled iterations use it (the full system's contact stiffness is D = −contact_slope_).
double FilmWorkspace::nodal_contact(const FilmModel& m, int n, double p) {
  const double ke = m.case_.surfaces.contact_modulus;
  const auto f52 = m.case_.surfaces.f52;
  const double h = h_rigid_node_[n] + delta_[n];
  node_load_[n] = p + tribology::asperity_pressure(h, m.sigma_, ke, f52);
  const double eps = 1e-3 * std::max(m.sigma_, 1e-3 * m.clearance_);
  contact_slope_[n] = -((tribology::asperity_pressure(h - eps, m.sigma_, ke, f52) -
                         tribology::asperity_pressure(h + eps, m.sigma_, ke, f52)) /
                        (2.0 * eps));
  return node_load_[n];
}

// The stop request of a coupled solve, asked once per iteration: throws pg::Interrupted with
// its reason, the last converged deformation kept for the next solve.
void FilmWorkspace::check_stop(const CoupledProgress& pr) {
  if (stop_ == nullptr || !*stop_) return;
  if (std::string why = (*stop_)(); !why.empty()) {
    restore_converged();
    throw Interrupted(
        fmt::format("{} during a coupled film solve (iteration {})", why, pr.iterations));
  }
}

// Assembly and Reynolds solve at the current deformation; a failure ends the attempt with
// its reason in pr.reynolds_failure.
bool FilmWorkspace::reynolds_at_iterate(const FilmModel& m, const FilmState& s,
                                        CoupledProgress& pr) {
  try {
    assemble_inputs(m, s, false);
    fem_.assemble();
    solve_reynolds(m);
  } catch (const SolverError& e) {
    pr.reynolds_failure = e.what();
    return false;
  }
  return true;
}

// The largest fraction s ∈ (0, 1] of the Newton step (in clearances, over the gap's nodes)
// along which the linearised reduced pressure q + s dq keeps the pressure's rise within the
// piezoviscous bound above at every free node (docs/theory.md, coupled solver: the
// piezoviscous step limit). dq is the step's change of q at the fixed active set
// (one product with the Newton step's blocks and one back-substitution). Near the viscosity
// cap P(q) is strongly convex (its slope rises from 1 to μ_cap/μ0 over a few MPa of q): a
// full step there took a Hertzian film's peak from 0.1 GPa to 10 TPa, its evaluation was
// wasted and the line search then crept back at 1/64 of the step. Allocation-free.
double FilmWorkspace::piezoviscous_step_limit(const FilmModel& m, const FilmState& s,
                                              const Eigen::Ref<const Eigen::VectorXd>& step) {
  const int n0 = fem_.node(0, fem_.row_lo());
  const auto nb = step.size();
  const double slack = kPiezoviscousSlack * std::max({s.chamber_pressure, s.case_pressure, 1e6});
  step_reduced_pressure(m, step);  // dq
  const auto& q = fem_.pressure();
  const auto& p = pressure();
  // Each node is checked at the fraction the nodes before it allow, and bisected below it
  // where it does not allow that: the nodes near the cap are a few.
  double fraction = 1.0;
  for (Eigen::Index i = 0; i < nb; ++i) {
    const auto n = static_cast<int>(n0 + i);
    if (!(nk_dp_[n] > 0.0) || fem_.status(n) != fem::NodeStatus::kFree) continue;
    fraction = m.reduced_.step_fraction(q[n], p[n], q_slope_[n], nk_dp_[n], fraction,
                                        kPiezoviscousGrowth, kPiezoviscousRise, slack);
  }
  return std::max(fraction, kPiezoviscousMinFraction);
}

// The coupled film problem (docs/theory.md, coupled solver). Unknown: the deformation δ at
// the gap's nodes (in clearances). One evaluation: Reynolds with cavitation at the iterate
// (in the reduced pressure q with μ(p), docs/theory.md) → p; δ̃ = C (p + p_c(h)) makes G(x),
// the residual f = G(x) − x. Converged when max|f| ≤ tol and the normal load (F_x, F_y,
// M_x/L, M_y/L) of p + p_c changed over the last step, times the step's reduction
// |f_k|/|f_k−1| of the residual, by at most tol F_ref, F_ref = max(|F|, |M|/L, p_ref 2 R L).
// The step is Newton's: J s = f with J = I − ∂G/∂δ applied matrix-free (the pressure's
// derivative by one back-substitution with the Reynolds factorisation at the fixed active
// set, times dP/dq; the contact's analytically; the bodies' by their operators), solved by
// GMRES to 1e−2 relative, the step limited to kMaxCoupledStep clearances per node and to
// closing no node's film by more than kMaxClosing of it, and shortened (by the quadratic
// model of the residual, to 0.1–0.5 of its length) while the residual does not fall; a new
// step starts at twice the last accepted length. Starts from delta_ on the geometry placed for s;
// counts its evaluations in `iterations` up to `budget`. With `stall_exit`, three steps in a row
// that do not reduce the residual even at 1/64 of their length end it early. A Reynolds failure
// ends it with the reason in reynolds_failure_ (failure path only).
bool FilmWorkspace::coupled_newton(const FilmModel& m, const FilmState& s, int budget,
                                   bool stall_exit, CoupledProgress& pr) {
  const int nt = fem_.n_theta();
  const int n0 = fem_.node(0, fem_.row_lo());
  const auto nb = static_cast<Eigen::Index>(fem_.row_hi() - fem_.row_lo() + 1) * nt;
  const double c = m.clearance_;
  const double p_ref = std::max({s.chamber_pressure, s.case_pressure, 1e6});
  const double length = s.inner_edge - s.outer_edge;
  const double tol = m.case_.elastic.tolerance;

  auto x = x_.head(nb);
  auto f = f_.head(nb);
  auto x_accepted = x_accepted_.head(nb);
  auto step = step_.head(nb);
  x = delta_.segment(n0, nb) / c;

  std::array<double, 4> load_prev{};
  bool have_prev = false;
  double accepted_norm = std::numeric_limits<double>::infinity();
  double lambda = 1.0;  // step length
  int stalls = 0;       // consecutive steps accepted at the shortest length without descent
  double previous_norm = std::numeric_limits<double>::infinity();
  while (pr.iterations < budget) {
    ++pr.iterations;
    check_stop(pr);
    if (!reynolds_at_iterate(m, s, pr)) return false;
    const auto& p = pressure();
    // G(x): the bodies' response to this pressure.
    std::array<double, 4> load{};
    for (int j = fem_.row_lo(); j <= fem_.row_hi(); ++j) {
      const double zeta = fem_.row_y()[static_cast<std::size_t>(j)];
      for (int i = 0; i < nt; ++i) {
        const int n = fem_.node(i, j);
        const double w = node_area_[n] * nodal_contact(m, n, p[n]);
        load[0] -= w * node_sin_[static_cast<std::size_t>(i)];
        load[1] -= w * node_cos_[static_cast<std::size_t>(i)];
        load[2] += w * zeta * node_cos_[static_cast<std::size_t>(i)] / length;
        load[3] -= w * zeta * node_sin_[static_cast<std::size_t>(i)] / length;
      }
    }
    elastic_response(m, s);
    f = (response_bore_.segment(n0, nb) + response_piston_.segment(n0, nb)) / c - x;
    pr.r_h = f.cwiseAbs().maxCoeff();
    const double f_ref = std::max({std::hypot(load[0], load[1]), std::hypot(load[2], load[3]),
                                   p_ref * 2.0 * m.radius_ * length});
    const double norm = f.norm();
    pr.r_f = std::numeric_limits<double>::infinity();
    pr.r_f_reynolds = false;
    if (have_prev) {
      // The load's remaining error, estimated as its change over the last step scaled by
      // the step's reduction of the residual (the next step changes the load by about as
      // much less as the residual fell).
      pr.r_f = 0.0;
      for (std::size_t a = 0; a < 4; ++a) {
        pr.r_f = std::max(pr.r_f, std::abs(load[a] - load_prev[a]));
      }
      pr.r_f *= std::min(1.0, norm / previous_norm) / f_ref;
    }
    previous_norm = norm;
    if (!std::isfinite(pr.r_h)) return false;
    if (pr.r_h <= tol && pr.r_f <= tol) return true;
    load_prev = load;
    have_prev = true;

    // Shortened from the last accepted iterate while the residual does not fall.
    if (norm > (1.0 - 1e-4 * lambda) * accepted_norm && lambda > 1.0 / 64) {
      // The minimiser of the quadratic model of ½|f|² along the step (value and slope −|f₀|²
      // of a Newton step at 0, the value at λ), within [0.1 λ, 0.5 λ] (Dennis and Schnabel,
      // §6.3.2): a step into a thin film whose residual grew by orders of magnitude is cut
      // tenfold at once.
      const double phi0 = 0.5 * accepted_norm * accepted_norm;
      const double phil = 0.5 * norm * norm;
      const double t = phi0 * lambda / std::max(phil - phi0 + 2.0 * phi0 * lambda, 1e-300);
      lambda = std::max(lambda * std::clamp(t, 0.1, 0.5), 1.0 / 64);
      x = x_accepted + lambda * step;
    } else {
      // A stall: the shortest step did not reduce the residual either.
      stalls = norm > (1.0 - 1e-4 * lambda) * accepted_norm ? stalls + 1 : 0;
      if (stall_exit && stalls >= kMaxStalls) return false;
      accepted_norm = norm;
      // The next step starts at twice the length just accepted (at most 1): in a Hertzian
      // film the steps stay short for several iterations, each halving an evaluation.
      lambda = std::min(1.0, 2.0 * lambda);
      x_accepted = x;
      nk_b_.setZero();
      nk_b_.segment(n0, nb) = f;
      // Inexact Newton: the linear tolerance tightens with the residual (superlinear).
      prepare_residual_derivative(m, s);
      gmres(m, nk_b_, nk_step_, std::clamp(0.1 * norm, 1e-10, 1e-2));
      step = nk_step_.segment(n0, nb);
      const double largest = step.cwiseAbs().maxCoeff();
      double scale = largest > kMaxCoupledStep ? kMaxCoupledStep / largest : 1.0;
      // A step closes no node's film by more than half of it (the pressure grows like
      // h⁻² to h⁻³ there: a full Newton step into a thin film overshoots to GPa).
      for (Eigen::Index i = 0; i < nb; ++i) {
        const double closing = -c * step[i];
        if (closing <= 0) continue;
        const int n = static_cast<int>(n0 + i);
        const double room =
            kMaxClosing * std::max(h_rigid_node_[n] + delta_[n], kMinFilm * m.sigma_ + 1e-3 * c);
        if (closing * scale > room) scale = room / closing;
      }
      step *= scale;
      if (m.variable_viscosity_) step *= piezoviscous_step_limit(m, s, step);
      x += lambda * step;
    }
    delta_.segment(n0, nb) = c * x;
  }
  return false;
}

// The full-system residual (docs/theory.md, coupled solver) at the pressure fs_p_ and the
// deformation delta_, the geometry placed for s: the Reynolds rows (K Q(p) − F)_n / r_scale
// at free interior nodes and (p − p_cav)/p_ref at cavitated ones, and the deformation rows
// x − C(p + p_c(h))/c. Leaves the FEM's unknown at Q(p), node_load_, contact_slope_ and
// the bodies' response at this iterate. Returns |r|² + |e|².
double FilmWorkspace::full_residual(const FilmModel& m, const FilmState& s, double r_scale,
                                    double p_ref, bool fischer) {
  const int nt = fem_.n_theta();
  const int n0 = fem_.node(0, fem_.row_lo());
  const auto nb = static_cast<Eigen::Index>(fem_.row_hi() - fem_.row_lo() + 1) * nt;
  const Eigen::Index ni = nb - 2 * static_cast<Eigen::Index>(nt);
  const double c = m.clearance_;
  const double p_cav = m.case_.film.cavitation_pressure;
  assemble_inputs(m, s, false);
  fem_.assemble();
  auto& q = fem_.pressure_mut();
  for (Eigen::Index b = 0; b < nb; ++b) {
    const auto n = static_cast<Eigen::Index>(n0) + b;
    q[n] = m.reduced_.reduced(fs_p_[n]);
    if (m.variable_viscosity_) {
      p_[n] = fs_p_[n];
      q_slope_[n] = m.reduced_.slope(q[n]);
    }
  }
  const bool complementarity = m.case_.film.cavitation == io::Cavitation::kReynolds;
  for (Eigen::Index a = 0; a < ni; ++a) {
    const int n = static_cast<int>(n0 + nt + a);
    const double g = (fs_p_[n] - p_cav) / p_ref;
    if (!complementarity || !fischer) {
      // The active-set rows: Reynolds' at free nodes, g at cavitated ones.
      const bool cavitated = fem_.status(n) == fem::NodeStatus::kCavitated;
      fs_r_[a] = cavitated ? g : fem_.node_residual(n) / r_scale;
      fs_da_[a] = cavitated ? 1.0 : 0.0;
      fs_db_[a] = cavitated ? 0.0 : 1.0;
      continue;
    }
    // Fischer–Burmeister: φ(g, r) = g + r − √(g² + r²) = 0 ⇔ g ≥ 0, r ≥ 0, g r = 0, with
    // g = (p − p_cav)/p_ref and r the row's flux residual (the cavitated node's multiplier).
    // At g = r = 0 an element of the generalised Jacobian, (1 − 1/√2) for both.
    const double r = fem_.node_residual(n) / r_scale;
    const double root = std::hypot(g, r);
    fs_r_[a] = g + r - root;
    fs_da_[a] = root > 0 ? 1.0 - g / root : 1.0 - std::sqrt(0.5);
    fs_db_[a] = root > 0 ? 1.0 - r / root : 1.0 - std::sqrt(0.5);
  }
  for (Eigen::Index b = 0; b < nb; ++b) {
    const int n = static_cast<int>(n0 + b);
    nodal_contact(m, n, fs_p_[n]);
  }
  elastic_response(m, s);
  fs_e_.head(nb) = delta_.segment(n0, nb) / c -
                   (response_bore_.segment(n0, nb) + response_piston_.segment(n0, nb)) / c;
  return fs_r_.head(ni).squaredNorm() + fs_e_.head(nb).squaredNorm();
}

// Full-system Newton (docs/theory.md, coupled solver; Habchi's full-system approach for
// EHL): the unknowns are the interior nodal pressures p and the deformation x = δ/c
// together, so that where the film is piezoviscous and Hertzian (μ at its cap, the
// Reynolds flux insensitive to p) the pressure is set by the bodies and the film's shape by
// Reynolds, instead of the pressure being re-solved from a fixed film, which there amplifies
// every change of h by μ/μ0 (up to 1e4). The residual is full_residual(); the Jacobian
//   [ K diag(dQ/dp) p_ref / r_scale    ∂R/∂x / r_scale ]   (free rows; cavitated: identity)
//   [ −Ĉ p_ref                         I + Ĉ D c        ]
// with Ĉ = C/c dense (one compliance application per gap node, rebuilt when the gap's rows
// move), ∂R/∂x by residual_derivative() on a colouring of the nodes, D = −∂p_c/∂h. The
// deformation is eliminated (M = I + Ĉ D c by Woodbury over the contact nodes) and the
// Schur complement S = J_pp + J_px M⁻¹ Ĝ on the pressure is solved by GMRES, applied
// matrix-free (Ĝ by the bodies' operators) and preconditioned by a single-precision dense
// LU of an earlier S (refactorised, and GMRES run again, when it does not reach
// kFullGmresTolerance in kFullGmresIterations).
// The interior rows: with `fischer`, the Fischer–Burmeister function of every node (no set
// iterated on; the set read off the converged pressure); else the active-set rows, the
// cavitated set updated each iteration as by the FEM's primal–dual active-set method (p ≤
// p_cav: cavitated; a negative multiplier: free), trial pressures projected on p ≥ p_cav.
// Backtracking on |r|² + |e|², the deformation step limited to kMaxCoupledStep. Converged
// when max|e| ≤ tol, max|r| ≤ tol and (active-set rows) the set did not change, or at a
// stall within the step bounds (docs/theory.md, coupled solver).
bool FilmWorkspace::coupled_full_newton(const FilmModel& m, const FilmState& s, int budget,
                                        bool fischer, CoupledProgress& pr) {
  const int nt = fem_.n_theta();
  const int lo = fem_.row_lo();
  const int hi = fem_.row_hi();
  const int n0 = fem_.node(0, lo);
  const auto nb = static_cast<Eigen::Index>(hi - lo + 1) * nt;
  const Eigen::Index ni = nb - 2 * static_cast<Eigen::Index>(nt);
  const double c = m.clearance_;
  const double tol = m.case_.elastic.tolerance;
  const double p_ref = std::max({s.chamber_pressure, s.case_pressure, 1e6});
  const double p_cav = m.case_.film.cavitation_pressure;
  const bool complementarity = m.case_.film.cavitation == io::Cavitation::kReynolds;
  if (m.case_.film.cavitation == io::Cavitation::kClip) return false;
  // The first pressure: the last converged one where there is one (the pose is near), else
  // Reynolds at the starting deformation, held below the viscosity's cap (a rigid film at
  // edge contact carries 1e13 Pa, docs/results-ehd.md). A converged pressure is not held:
  // an elastohydrodynamic film's peak is a few GPa, and held at 1 GPa (until 2026-12-22)
  // the restart from the last converged state itself had a deformation residual of 0.05 c,
  // so that continuation steps of 1e−11 m in the pose failed where the piston is cocked.
  if (!coupled_warm_) {
    if (!reynolds_at_iterate(m, s, pr)) return false;
    ++pr.iterations;
  }
  const double p_hold = coupled_warm_ ? std::numeric_limits<double>::infinity()
                                      : std::min(m.reduced_.cap_pressure(), 1e9);
  {
    const auto& p = coupled_warm_ ? converged_.p : pressure();
    for (Eigen::Index b = 0; b < nb; ++b) {
      const auto n = static_cast<Eigen::Index>(n0) + b;
      fs_p_[n] = std::min(p[n], p_hold);
    }
    for (int i = 0; i < nt; ++i) {
      fs_p_[fem_.node(i, lo)] = s.case_pressure;
      fs_p_[fem_.node(i, hi)] = s.chamber_pressure;
    }
  }
  // Ĉ = C/c over the gap's nodes, one unit load at a time, for these rows.
  bool same_rows = fs_c_lo_ == lo && fs_c_hi_ == hi;
  for (int j = 0; same_rows && j <= hi - lo; ++j) {
    const auto r = static_cast<std::size_t>(j);
    same_rows = fs_c_rows_[2 * r] == rows_bore_[r] && fs_c_rows_[2 * r + 1] == rows_piston_[r];
  }
  for (int i = 0; same_rows && i < nt; ++i) {
    same_rows = fs_c_theta_[static_cast<std::size_t>(i)] == theta_[static_cast<std::size_t>(i)];
  }
  if (!same_rows) {
    // nb operator applications (seconds at 40 × 40): a stop request is honoured between
    // them, and Ĉ counts as unbuilt until the last.
    fs_c_lo_ = -1;
    for (Eigen::Index j = 0; j < nb; ++j) {
      if (j % nt == 0) check_stop(pr);
      nk_load_.setZero();
      nk_load_[n0 + j] = 1.0;
      compliance(m, nk_load_, 0.0, 0.0, 0.0, nk_bore_, nk_piston_, true);
      fs_c_.col(j).head(nb) = (nk_bore_.segment(n0, nb) + nk_piston_.segment(n0, nb)) / c;
    }
    fs_c_lo_ = lo;
    fs_c_hi_ = hi;
    for (int j = 0; j <= hi - lo; ++j) {
      const auto r = static_cast<std::size_t>(j);
      fs_c_rows_[2 * r] = rows_bore_[r];
      fs_c_rows_[2 * r + 1] = rows_piston_[r];
    }
    for (int i = 0; i < nt; ++i) {
      fs_c_theta_[static_cast<std::size_t>(i)] = theta_[static_cast<std::size_t>(i)];
    }
  }
  const auto g_hat = fs_c_.block(0, nt, nb, ni);  // Ĝ / p_ref
  // Ĝ w over the gap, into `out` (nb values): the bodies' operators applied (FFTs and the
  // transfers, docs/theory.md), cheaper than the dense product with Ĝ (it streamed 20 MB
  // from memory per product at 40 × 40, 330 MB at 80 × 80), and exact.
  const auto apply_g = [&](const Eigen::Ref<const Eigen::VectorXd>& w,
                           Eigen::Ref<Eigen::VectorXd> out) {
    nk_load_.setZero();
    nk_load_.segment(n0 + nt, ni) = p_ref * w;
    compliance(m, nk_load_, 0.0, 0.0, 0.0, nk_bore_, nk_piston_, true);
    out = (nk_bore_.segment(n0, nb) + nk_piston_.segment(n0, nb)) / c;
  };
  // Colours of the nodes for ∂R/∂x: nodes of one colour share no triangle neighbour.
  int kc = nt;
  for (int k = 3; k <= nt; ++k) {
    if (nt % k == 0) {
      kc = k;
      break;
    }
  }
  // The Reynolds rows' scale: the largest element load at the first iterate, at least
  // kFullResidualScaleFloor of the flux p_ref drives through a free row (the diagonal of K):
  // a film without sources (the piston at rest, centred, equal boundary pressures) has
  // round-off loads, and the rows would be scaled by round-off.
  assemble_inputs(m, s, false);
  fem_.assemble();
  double r_scale = 0.0;
  double k_scale = 0.0;
  for (Eigen::Index a = 0; a < ni; ++a) {
    const int n = static_cast<int>(n0 + nt + a);
    r_scale = std::max(r_scale, std::abs(fem_.load_vector()[n]));
    if (fem_.status(n) != fem::NodeStatus::kFree) continue;  // a cavitated row is no flux
    k_scale = std::max(k_scale, std::abs(fem_.stiffness().coeff(n, n)) /
                                    m.reduced_.slope(m.reduced_.reduced(fs_p_[n])));
  }
  r_scale = std::max(r_scale, kFullResidualScaleFloor * p_ref * k_scale);
  if (!(r_scale > 0)) r_scale = 1.0;
  // With the Fischer–Burmeister rows the cavitated set is not iterated on but read off the
  // converged pressure (p at p_cav where the multiplier is the larger), so the FEM's nodes
  // are all free meanwhile.
  if (complementarity && fischer) {
    for (Eigen::Index a = 0; a < ni; ++a) {
      fem_.set_cavitated(static_cast<int>(n0 + nt + a), false, 0.0);
    }
  }
  const double q_cav = m.reduced_.reduced(p_cav);
  const auto settle_cavitation = [&]() {
    if (!complementarity || !fischer) return;
    for (Eigen::Index a = 0; a < ni; ++a) {
      const int n = static_cast<int>(n0 + nt + a);
      const bool cavitated = (fs_p_[n] - p_cav) / p_ref < fem_.node_residual(n) / r_scale;
      fem_.set_cavitated(n, cavitated, q_cav);
      if (cavitated) {
        fs_p_[n] = p_cav;
        fem_.pressure_mut()[n] = q_cav;
        if (m.variable_viscosity_) {
          p_[n] = p_cav;
          q_slope_[n] = m.reduced_.slope(q_cav);
        }
      }
    }
  };
  double merit = full_residual(m, s, r_scale, p_ref, fischer);
  ++pr.iterations;
  bool force_direct = false;    // the last GMRES step did not descend: refactorise
  bool set_changed = !fischer;  // active-set rows: the set is updated before the first step
  bool predicted_set = false;   // active-set rows: the set was just predicted from a step
  Eigen::Index ns = 0;
  // M⁻¹ v over the gap (Woodbury with the contact nodes of this iterate), in place.
  const auto apply_m_inverse = [&](Eigen::Ref<Eigen::VectorXd> v) {
    if (ns == 0) return;
    for (Eigen::Index u = 0; u < ns; ++u) {
      fs_gs_[u] = v[fs_contact_[static_cast<std::size_t>(u)]];
    }
    fs_gs_.head(ns) = fs_wlu_.solve(fs_gs_.head(ns)).eval();
    v.noalias() -= fs_u_.topLeftCorner(v.size(), ns) * fs_gs_.head(ns);
  };
  // S v = J_pp v + J_px M⁻¹ Ĝ v.
  const auto apply_schur = [&](const Eigen::Ref<const Eigen::VectorXd>& v,
                               Eigen::Ref<Eigen::VectorXd> out) {
    apply_g(v, fs_t1_.head(nb));
    apply_m_inverse(fs_t1_.head(nb));
    out.noalias() = fs_jpp_ * v;
    out.noalias() += fs_jpx_ * fs_t1_.head(nb);
  };
  while (pr.iterations < budget) {
    check_stop(pr);
    pr.r_h = fs_e_.head(nb).cwiseAbs().maxCoeff();
    pr.r_f = fs_r_.head(ni).cwiseAbs().maxCoeff();
    pr.r_f_reynolds = true;
    if (!std::isfinite(merit)) return false;
    if (!set_changed && pr.r_h <= tol && pr.r_f <= tol) {
      settle_cavitation();
      return true;
    }
    // Active-set rows: the cavitated set at this iterate, as the FEM's primal–dual
    // active-set method updates it.
    set_changed = false;
    if (complementarity && !fischer) {
      for (Eigen::Index a = 0; a < ni; ++a) {
        const int n = static_cast<int>(n0 + nt + a);
        if (fem_.status(n) == fem::NodeStatus::kFree && fs_p_[n] <= p_cav) {
          fem_.set_cavitated(n, true, p_cav);
          fs_p_[n] = p_cav;
          set_changed = true;
        } else if (!predicted_set && fem_.status(n) == fem::NodeStatus::kCavitated &&
                   fem_.node_residual(n) < -tol * r_scale) {
          // Freed only by a multiplier beyond the tolerance of the Reynolds rows: a node at
          // p_cav whose multiplier is round-off would otherwise flip every iteration.
          fem_.set_cavitated(n, false, p_cav);
          set_changed = true;
        }
      }
      if (set_changed) {
        merit = full_residual(m, s, r_scale, p_ref, fischer);
        ++pr.iterations;
      }
    }
    // J_pp: diag(∂φ/∂r) K diag(dQ/dp) + diag(∂φ/∂g) (the complementarity rows).
    const auto& k = fem_.stiffness();
    const auto& q = fem_.pressure();
    fs_triplets_.clear();
    for (Eigen::Index a = 0; a < ni; ++a) {
      const int n = static_cast<int>(n0 + nt + a);
      if (fs_da_[a] != 0.0) {
        fs_triplets_.emplace_back(static_cast<int>(a), static_cast<int>(a), fs_da_[a]);
      }
      const double row = fs_db_[a] * p_ref / r_scale;
      for (Eigen::SparseMatrix<double>::InnerIterator it(k, n); it; ++it) {
        const Eigen::Index b = it.row() - n0 - nt;
        if (b < 0 || b >= ni) continue;
        fs_triplets_.emplace_back(static_cast<int>(a), static_cast<int>(b),
                                  row * it.value() / m.reduced_.slope(q[it.row()]));
      }
    }
    fs_jpp_.resize(ni, ni);
    fs_jpp_.setFromTriplets(fs_triplets_.begin(), fs_triplets_.end());
    // J_px by colours, each a product with this iterate's blocks of ∂R/∂δ.
    fs_triplets_.clear();
    prepare_residual_derivative(m, s);
    for (int ci = 0; ci < kc; ++ci) {
      for (int cj = 0; cj < 3; ++cj) {
        nk_v_.setZero();
        for (int j = lo; j <= hi; ++j) {
          if ((j - lo) % 3 != cj) continue;
          for (int i = ci; i < nt; i += kc) nk_v_[fem_.node(i, j)] = c;
        }
        apply_residual_derivative(nk_v_, nk_dr_);
        for (int j = lo + 1; j < hi; ++j) {
          for (int i = 0; i < nt; ++i) {
            const int n = fem_.node(i, j);
            const double row = fs_db_[n - n0 - nt] * nk_dr_[n] / r_scale;
            for (int dj = -1; dj <= 1; ++dj) {
              const int jb = j + dj;
              if ((jb - lo) % 3 != cj) continue;
              for (int di = -1; di <= 1; ++di) {
                const int ib = ((i + di) % nt + nt) % nt;
                if (ib % kc != ci) continue;
                fs_triplets_.emplace_back(static_cast<int>(n - n0 - nt), fem_.node(ib, jb) - n0,
                                          row);
              }
            }
          }
        }
      }
    }
    fs_jpx_.resize(ni, nb);
    fs_jpx_.setFromTriplets(fs_triplets_.begin(), fs_triplets_.end());
    // The contact nodes, U = Ĉ_{:,S} d_S and W = I + Ĉ_SS d_S (d = D c).
    fs_contact_.clear();
    for (Eigen::Index b = 0; b < nb; ++b) {
      if (contact_slope_[n0 + b] < 0) fs_contact_.push_back(static_cast<int>(b));
    }
    ns = static_cast<Eigen::Index>(fs_contact_.size());
    if (fs_u_.cols() < ns || fs_u_.rows() < nb) {
      // Grows to the largest contact set met (then allocation-free).
      const Eigen::Index cap = std::max(ns, fs_u_.cols());
      fs_u_.resize(std::max(nb, fs_u_.rows()), cap);
      fs_w_.resize(cap, cap);
      fs_ws_.resize(cap, fs_schur_.cols());
    }
    if (ns > 0) {
      for (Eigen::Index u = 0; u < ns; ++u) {
        const auto col = static_cast<Eigen::Index>(fs_contact_[static_cast<std::size_t>(u)]);
        fs_u_.col(u).head(nb) = -contact_slope_[n0 + col] * c * fs_c_.col(col).head(nb);
        for (Eigen::Index v = 0; v < ns; ++v) {
          fs_w_(v, u) = fs_u_(fs_contact_[static_cast<std::size_t>(v)], u);
        }
        fs_w_(u, u) += 1.0;
      }
      fs_wlu_.compute(fs_w_.topLeftCorner(ns, ns));
    }
    // rhs = −r + J_px M⁻¹ e.
    fs_z_.head(nb) = fs_e_.head(nb);
    apply_m_inverse(fs_z_.head(nb));
    fs_rhs_.head(ni) = -fs_r_.head(ni);
    fs_rhs_.head(ni).noalias() += fs_jpx_ * fs_z_.head(nb);
    // S dp = rhs: GMRES preconditioned by the last LU, or a new LU.
    bool solved = false;
    // Inexact Newton: the linear tolerance tightens with the residual (superlinear).
    const double linear_tolerance = std::clamp(0.1 * std::sqrt(merit), 1e-10, kFullGmresTolerance);
    const auto precondition = [&](const Eigen::Ref<const Eigen::VectorXd>& v,
                                  Eigen::Ref<Eigen::VectorXd> out) {
      fs_vf_.head(ni) = v.cast<float>();
      fs_of_.head(ni) = fs_lu_.solve(fs_vf_.head(ni));
      out = fs_of_.head(ni).cast<double>();
    };
    const auto solve_gmres = [&]() {
      double achieved = 1.0;
      const int its = gmres_right(apply_schur, precondition, fs_rhs_.head(ni), fs_dp_.head(ni),
                                  linear_tolerance, kFullGmresIterations, fs_krylov_,
                                  fs_hessenberg_, fs_cs_, fs_sn_, fs_g_, fs_t2_, fs_t3_, achieved);
      fs_gmres_iterations_ += its;
      return achieved <= linear_tolerance;
    };
    if (fs_lu_size_ == ni && !force_direct) solved = solve_gmres();
    if (!solved) {
      auto y = fs_y_.topLeftCorner(nb, ni);
      y = p_ref * g_hat;
      if (ns > 0) {
        fs_ws_.topLeftCorner(ns, ni) = fs_wlu_.solve(y(fs_contact_, Eigen::all));
        y.noalias() -= fs_u_.topLeftCorner(nb, ns) * fs_ws_.topLeftCorner(ns, ni);
      }
      auto schur = fs_schur_.topLeftCorner(ni, ni);
      schur = fs_jpp_;
      schur.noalias() += fs_jpx_ * y;
      fs_lu_.compute(schur.cast<float>());
      fs_lu_size_ = ni;
      ++fs_factorizations_;
      // GMRES again, preconditioned by the new LU: S is badly scaled where the film is
      // Hertzian (dQ/dp down to 1e−4), and a single-precision LU's solution is only as good
      // as its pivots; GMRES with the operator itself corrects it (as the double LU's two
      // steps of iterative refinement did until 2026-12-24). Its iterate is taken even
      // short of the linear tolerance: the backtracking below judges the step.
      solve_gmres();
    }
    // dx = M⁻¹ Ĝ dp − z.
    apply_g(fs_dp_.head(ni), fs_dx_.head(nb));
    apply_m_inverse(fs_dx_.head(nb));
    fs_dx_.head(nb) -= fs_z_.head(nb);
    // Converged also when the whole Newton step is below the tolerance: the deformation's at
    // every node, and the normal load's (of dp and of the contact's response to dx) against
    // F_ref. At a kink of the discrete map (the film floor, a node at p_cav) the residual of
    // the Reynolds rows can stall above tol while the step that would remove it is this small
    // (measured in the EHD baseline's run: max|r| 3e−5 to 4e−4 with |e| < 1e−10, no descent
    // even with a fresh factorisation). Only with the Reynolds rows within
    // kFullStepResidualBound tol: a step is only a measure of the error near a solution.
    double step_dx = std::numeric_limits<double>::infinity();
    double step_load_norm = std::numeric_limits<double>::infinity();
    if (!set_changed && pr.r_f <= kFullStepResidualBound * tol) {
      const double length = s.inner_edge - s.outer_edge;
      std::array<double, 4> load{};
      std::array<double, 4> step_load{};
      for (int j = lo; j <= hi; ++j) {
        const double zeta = fem_.row_y()[static_cast<std::size_t>(j)];
        for (int i = 0; i < nt; ++i) {
          const int n = fem_.node(i, j);
          const Eigen::Index b = n - n0;
          double dp = contact_slope_[n] * c * fs_dx_[b];
          if (j > lo && j < hi) dp += p_ref * fs_dp_[b - nt];
          const double sn = node_sin_[static_cast<std::size_t>(i)];
          const double cs = node_cos_[static_cast<std::size_t>(i)];
          for (auto [w, out] : {std::pair{node_area_[n] * node_load_[n], &load},
                                std::pair{node_area_[n] * dp, &step_load}}) {
            (*out)[0] -= w * sn;
            (*out)[1] -= w * cs;
            (*out)[2] += w * zeta * cs / length;
            (*out)[3] -= w * zeta * sn / length;
          }
        }
      }
      const double f_ref = std::max({std::hypot(load[0], load[1]), std::hypot(load[2], load[3]),
                                     p_ref * 2.0 * m.radius_ * length});
      double step_norm = 0.0;
      for (const double v : step_load) step_norm = std::max(step_norm, std::abs(v) / f_ref);
      step_dx = fs_dx_.head(nb).cwiseAbs().maxCoeff();
      step_load_norm = step_norm;
      if (step_dx <= tol && step_norm <= tol) {
        pr.r_f = step_norm;
        pr.r_f_reynolds = false;
        settle_cavitation();
        return true;
      }
    }
    // Backtracking from the accepted iterate (Armijo on |φ|² + |e|², continuously
    // differentiable with the Fischer–Burmeister rows).
    fs_p_accepted_ = fs_p_;
    fs_x_accepted_.head(nb) = delta_.segment(n0, nb) / c;
    const double largest = fs_dx_.head(nb).cwiseAbs().maxCoeff();
    double lambda = largest > kMaxCoupledStep ? kMaxCoupledStep / largest : 1.0;
    bool accepted = false;
    for (int tries = 0; tries < 8 && pr.iterations < budget; ++tries) {
      fs_p_.segment(n0 + nt, ni) =
          fs_p_accepted_.segment(n0 + nt, ni) + lambda * p_ref * fs_dp_.head(ni);
      if (complementarity && !fischer) {
        // Projected: a free node does not go below p_cav (the set update then decides).
        fs_p_.segment(n0 + nt, ni) = fs_p_.segment(n0 + nt, ni).cwiseMax(p_cav);
      }
      delta_.segment(n0, nb) = c * (fs_x_accepted_.head(nb) + lambda * fs_dx_.head(nb));
      const double trial = full_residual(m, s, r_scale, p_ref, fischer);
      ++pr.iterations;
      if (trial < (1.0 - 1e-4 * lambda) * merit) {
        merit = trial;
        accepted = true;
        break;
      }
      lambda *= 0.5;
    }
    if (!accepted) {
      fs_p_ = fs_p_accepted_;
      delta_.segment(n0, nb) = c * fs_x_accepted_.head(nb);
      merit = full_residual(m, s, r_scale, p_ref, fischer);
      ++pr.iterations;
      // A step of GMRES with an earlier factorisation: once more with this iterate's.
      if (solved) {
        force_direct = true;
        continue;
      }
      // Active-set rows: free nodes that the full step takes below p_cav were projected in
      // every trial, so the step was not Newton's: they join the cavitated set (as the
      // primal–dual active-set method predicts from the linear step), and the iteration
      // goes on.
      bool predicted = false;
      if (complementarity && !fischer) {
        for (Eigen::Index a = 0; a < ni; ++a) {
          const int n = static_cast<int>(n0 + nt + a);
          if (fem_.status(n) == fem::NodeStatus::kFree &&
              fs_p_accepted_[n] + p_ref * fs_dp_[a] < p_cav) {
            fem_.set_cavitated(n, true, p_cav);
            fs_p_[n] = p_cav;
            predicted = true;
          }
        }
      }
      if (predicted) {
        merit = full_residual(m, s, r_scale, p_ref, fischer);
        set_changed = true;
        predicted_set = true;
        continue;
      }
      // No descent even along a direct step: at a kink of the discrete map (a node beside the
      // film floor, a cavitation boundary) the iteration ends where the Newton step no longer
      // reduces the residual. Converged if the deformation is consistent (max|e| ≤ tol),
      // the step's normal load is within tol F_ref and its deformation within
      // kFullStallStepBound tol (measured on the EHD baseline's cocked 49.81° pose: 1.5e−6 c,
      // the load 7e−7 F_ref, max|φ| 3e−5 after a stall at merit 1.3e−9).
      if (pr.r_h <= tol && step_dx <= kFullStallStepBound * tol && step_load_norm <= tol) {
        pr.r_f = step_load_norm;
        pr.r_f_reynolds = false;
        settle_cavitation();
        return true;
      }
      return false;
    }
    // A GMRES step that had to be cut to a quarter or less was a poor direction (the
    // preconditioner's factorisation is from another iterate, or another pose): the next
    // one is solved with this iterate's factorisation.
    force_direct = solved && lambda < 0.3;
    predicted_set = false;
  }
  return false;
}

// The full system from the nearest earlier converged films (history_, docs/theory.md,
// coupled solver): at most kHistoryTries of them, nearest first, each distinct from the last
// converged state and from those tried, each with a budget of elastic.max_iterations. On
// failure the last converged film is the warm start again.
bool FilmWorkspace::coupled_from_history(const FilmModel& m, const FilmState& s,
                                         CoupledProgress& pr) {
  std::array<std::pair<double, int>, kHistory> order{};
  int n = 0;
  for (int k = 0; k < history_count_; ++k) {
    const FilmState& h = history_[static_cast<std::size_t>(k)].state;
    if (state_distance(m, h, converged_.state) <= kHistorySeparation) continue;
    order[static_cast<std::size_t>(n++)] = {state_distance(m, s, h), k};
  }
  std::sort(order.begin(), order.begin() + n);
  const auto entry = [&](int a) -> const ConvergedFilm& {
    return history_[static_cast<std::size_t>(order[static_cast<std::size_t>(a)].second)];
  };
  int tried = 0;
  for (int a = 0; a < n && tried < kHistoryTries; ++a) {
    bool distinct = true;
    for (int b = 0; b < a && distinct; ++b) {
      distinct = state_distance(m, entry(a).state, entry(b).state) > kHistorySeparation;
    }
    if (!distinct) continue;
    ++tried;
    converged_ = entry(a);
    restore_converged();
    coupled_place(m, s);
    pr.reynolds_failure.clear();
    if (coupled_full_newton(m, s, pr.iterations + m.case_.elastic.max_iterations, true, pr)) {
      return true;
    }
  }
  // The last converged film is always the history's newest entry (save_converged).
  converged_ = history_[static_cast<std::size_t>(history_newest_)];
  restore_converged();
  return false;
}

// The secant predictor's features of a state (docs/theory.md, coupled solver): the
// eccentricities at both edges [c] and their rates [v_ref = c u/R], ζ_OLE [c], the axial
// velocity's squeeze-like part v_p c/L [v_ref], p_DC [MPa] and, with a transient
// deformation, the time [the lag].
FilmWorkspace::Features FilmWorkspace::state_features(const FilmModel& m, const FilmState& a,
                                                      double v_ref) const {
  const double c = m.clearance_;
  Features f = Features::Zero();
  int k = 0;
  for (const double zeta : {a.outer_edge, a.inner_edge}) {
    f[k++] = a.ecc_x_at(zeta) / c;
    f[k++] = a.ecc_y_at(zeta) / c;
    f[k++] = a.ecc_x_rate_at(zeta) / v_ref;
    f[k++] = a.ecc_y_rate_at(zeta) / v_ref;
  }
  f[k++] = a.outer_edge / c;
  f[k++] = a.axial_velocity * c / std::max(a.inner_edge - a.outer_edge, c) / v_ref;
  f[k++] = a.chamber_pressure * 1e-6;
  f[k] = m.transient_deformation() ? a.time / m.transient_lag() : 0.0;
  return f;
}

// The secant predictor (docs/theory.md, coupled solver): base b = the history entry nearest
// to s, secants the next nearest ones (up to kPredictorSecants, each within kPredictorReach
// of s and distinct from b); weights w fit φ(s) − φ(b) ≈ Σ w_i (φ(e_i) − φ(b)) in the least
// squares (regularised, Σ|w| at most kPredictorMaxWeight), and the bodies' patch
// deformation is predicted by the same combination. Finite-element bodies only (the local
// bed's deformation is nodal on the moving mesh). Allocation-free.
bool FilmWorkspace::predict_deformation(const FilmModel& m, const FilmState& s) {
  const GapElasticity* el = m.elasticity();
  if (el == nullptr || el->model != io::ElasticModel::kFiniteElement || history_count_ < 2) {
    return false;
  }
  std::array<std::pair<double, int>, kHistory> order{};
  for (int k = 0; k < history_count_; ++k) {
    order[static_cast<std::size_t>(k)] = {
        state_distance(m, s, history_[static_cast<std::size_t>(k)].state), k};
  }
  std::sort(order.begin(), order.begin() + history_count_);
  const auto entry = [&](int a) -> const ConvergedFilm& {
    return history_[static_cast<std::size_t>(order[static_cast<std::size_t>(a)].second)];
  };
  const ConvergedFilm& base = entry(0);
  // Near the base its deformation is as good a start (the Jacobian's perturbed solves).
  if (order[0].first < kPredictorMinDistance || order[0].first > kPredictorReach) return false;
  const double v_ref = std::max(m.clearance_ * std::abs(s.sliding_velocity) / m.radius_, 1e-12);
  const Features phi_b = state_features(m, base.state, v_ref);
  Eigen::Matrix<double, kFeatures, kPredictorSecants> a =
      Eigen::Matrix<double, kFeatures, kPredictorSecants>::Zero();
  std::array<int, kPredictorSecants> used{};
  int n = 0;
  for (int k = 1; k < history_count_ && n < kPredictorSecants; ++k) {
    if (order[static_cast<std::size_t>(k)].first > kPredictorReach) break;
    if (state_distance(m, entry(k).state, base.state) <= kHistorySeparation) continue;
    a.col(n) = state_features(m, entry(k).state, v_ref) - phi_b;
    used[static_cast<std::size_t>(n++)] = k;
  }
  if (n == 0) return false;
  const Features r = state_features(m, s, v_ref) - phi_b;
  Eigen::Matrix<double, kPredictorSecants, kPredictorSecants> normal = a.transpose() * a;
  const double scale = normal.trace() / n;
  if (!(scale > 0.0)) return false;
  normal.diagonal().array() += kPredictorRegularisation * scale;
  for (int i = n; i < kPredictorSecants; ++i) normal(i, i) = 1.0;  // unused: weight 0
  Eigen::Matrix<double, kPredictorSecants, 1> w = normal.ldlt().solve(a.transpose() * r);
  const double total = w.head(n).cwiseAbs().sum();
  if (!std::isfinite(total)) return false;
  if (total > kPredictorMaxWeight) w *= kPredictorMaxWeight / total;
  bore_patch_d_ = base.bore_patch;
  piston_patch_d_ = base.piston_patch;
  for (int i = 0; i < n; ++i) {
    const ConvergedFilm& e = entry(used[static_cast<std::size_t>(i)]);
    const double wi = w[i];
    for (std::size_t j = 0; j < bore_patch_d_.size(); ++j) {
      bore_patch_d_[j] += wi * (e.bore_patch[j] - base.bore_patch[j]);
    }
    for (std::size_t j = 0; j < piston_patch_d_.size(); ++j) {
      piston_patch_d_[j] += wi * (e.piston_patch[j] - base.piston_patch[j]);
    }
  }
  return true;
}

void FilmWorkspace::coupled_place(const FilmModel& m, const FilmState& s) {
  if (m.graded_columns_) place_columns(m, s);
  place_rows(m, s);
  coupled_geometry(m, s);
  coupled_warm_start(m);
  transient_reference(m, s);
}

// Transient deformation (docs/theory.md): the reference δ_ref = δ(t_ref) and 1/(t − t_ref).
// t_ref = t − lag, δ(t_ref) linear in time between the two entries of the clock around it
// (so the right-hand side of the run is continuous in t); t_ref = the newest entry's time
// when t − lag is later (a step longer than the lag: one backward-Euler step from it); the
// pinned entry as it is. None (inv_dt_ = 0, the deformation instant) while the history is
// shorter than the lag.
void FilmWorkspace::transient_reference(const FilmModel& m, const FilmState& s) {
  inv_dt_ = 0.0;
  if (!m.transient_deformation() || clock_.newest < 0) return;
  constexpr int kn = DeformationClock::kSize;
  const auto entry = [&](int back) -> const DeformationReference& {
    return clock_.refs[static_cast<std::size_t>((clock_.newest - back + kn) % kn)];
  };
  const DeformationReference& newest = entry(0);
  if (!newest.valid) return;
  const double t_ref = s.time - m.transient_lag();
  if (clock_.pinned || t_ref >= newest.time) {
    if (s.time <= newest.time) return;
    inv_dt_ = 1.0 / (s.time - newest.time);
    delta_ref_.setZero();
    add_reference(newest, 1.0);
    return;
  }
  for (int k = 1; k < kn; ++k) {
    const DeformationReference& a = entry(k);
    if (!a.valid) return;
    if (a.time <= t_ref) {
      const DeformationReference& b = entry(k - 1);
      const double w = (t_ref - a.time) / (b.time - a.time);
      inv_dt_ = 1.0 / m.transient_lag();
      delta_ref_.setZero();
      add_reference(a, 1.0 - w);
      add_reference(b, w);
      return;
    }
  }
}

// delta_ref_ += weight × r's deformation at the nodes placed now, at the same point of the
// piston (θ, ζ): bilinear in r's node columns (periodic) and rows (held at the gap's edges
// beyond them), so that (δ − δ_ref)/(t − t_ref) is the rate at a point of the piston, the
// bore's deformation sliding past included.
void FilmWorkspace::add_reference(const DeformationReference& r, double weight) {
  if (weight == 0.0) return;
  const int nt = fem_.n_theta();
  // Each current column's bracket in r's columns (which increase from 0 to 2π), once.
  for (int i = 0; i < nt; ++i) {
    const double th = theta_[static_cast<std::size_t>(i)];
    const auto it = std::upper_bound(r.theta.begin(), r.theta.end(), th);
    const int a = std::clamp(static_cast<int>(it - r.theta.begin()) - 1, 0, nt - 1);
    const double t0 = r.theta[static_cast<std::size_t>(a)];
    const double t1 = r.theta[static_cast<std::size_t>(a) + 1];
    ref_column_[static_cast<std::size_t>(i)] = a;
    ref_column_weight_[static_cast<std::size_t>(i)] = std::clamp((th - t0) / (t1 - t0), 0.0, 1.0);
  }
  const auto& y = fem_.row_y();
  const auto lo = r.zeta.begin() + r.row_lo;
  const auto hi = r.zeta.begin() + r.row_hi + 1;
  const auto at = [&](int col, int row) {
    return r.delta[static_cast<std::size_t>(fem_.node(col, row))];
  };
  for (int j = fem_.row_lo(); j <= fem_.row_hi(); ++j) {
    const double z = y[static_cast<std::size_t>(j)];
    const int b = std::clamp(static_cast<int>(std::upper_bound(lo, hi, z) - r.zeta.begin()) - 1,
                             r.row_lo, r.row_hi - 1);
    const double z0 = r.zeta[static_cast<std::size_t>(b)];
    const double z1 = r.zeta[static_cast<std::size_t>(b) + 1];
    const double wb = std::clamp((z - z0) / (z1 - z0), 0.0, 1.0);
    for (int i = 0; i < nt; ++i) {
      const int a = ref_column_[static_cast<std::size_t>(i)];
      const int a1 = (a + 1) % nt;
      const double wa = ref_column_weight_[static_cast<std::size_t>(i)];
      delta_ref_[fem_.node(i, j)] +=
          weight * ((1.0 - wb) * ((1.0 - wa) * at(a, b) + wa * at(a1, b)) +
                    wb * ((1.0 - wa) * at(a, b + 1) + wa * at(a1, b + 1)));
    }
  }
}

bool FilmWorkspace::wants_deformation(double time) const {
  if (!model_->transient_deformation()) return false;
  if (clock_.newest < 0 || clock_.pinned) return true;
  const DeformationReference& n = clock_.refs[static_cast<std::size_t>(clock_.newest)];
  return !n.valid || time >= n.time + 0.25 * model_->transient_lag();
}

void FilmWorkspace::accept_deformation(double time) {
  if (!wants_deformation(time)) return;
  if (!geometry_valid_ || last_state_.time != time) {
    throw std::logic_error(
        "FilmWorkspace::accept_deformation: the last solve is not a converged one at this time");
  }
  if (clock_.pinned) clear_deformation_clock();
  clock_.newest = (clock_.newest + 1) % DeformationClock::kSize;
  record_reference(time, delta_, clock_.refs[static_cast<std::size_t>(clock_.newest)]);
}

// r = (time, the current mesh, the nodal field): the sizes are the workspace's (no allocation).
void FilmWorkspace::record_reference(double time, const Eigen::VectorXd& field,
                                     DeformationReference& r) const {
  r.valid = true;
  r.time = time;
  r.row_lo = fem_.row_lo();
  r.row_hi = fem_.row_hi();
  std::copy(theta_.begin(), theta_.end(), r.theta.begin());
  const auto& y = fem_.row_y();
  std::copy(y.begin(), y.end(), r.zeta.begin());
  std::copy(field.begin(), field.end(), r.delta.begin());
}

void FilmWorkspace::clear_deformation_clock() {
  for (DeformationReference& r : clock_.refs) r.valid = false;
  clock_.newest = -1;
  clock_.pinned = false;
}

void FilmWorkspace::restore_deformation_clock(const DeformationClock& in, double time) {
  clock_ = in;
  drop_deformation_after(time);
}

bool FilmWorkspace::continue_deformation_clock(double time) {
  if (!model_->transient_deformation()) return false;
  if (clock_.pinned) {
    clear_deformation_clock();
    return false;
  }
  drop_deformation_after(time);
  if (clock_.newest < 0) return false;
  const DeformationReference& n = clock_.refs[static_cast<std::size_t>(clock_.newest)];
  if (n.valid && time - n.time <= 2.0 * model_->transient_lag()) return true;
  clear_deformation_clock();
  return false;
}

void FilmWorkspace::drop_deformation_after(double time) {
  constexpr int kn = DeformationClock::kSize;
  while (clock_.newest >= 0) {
    DeformationReference& r = clock_.refs[static_cast<std::size_t>(clock_.newest)];
    if (r.valid && r.time <= time) break;
    r.valid = false;
    const int older = (clock_.newest - 1 + kn) % kn;
    const DeformationReference& o = clock_.refs[static_cast<std::size_t>(older)];
    clock_.newest = o.valid && o.time < r.time ? older : -1;
  }
}

bool FilmWorkspace::last_reference(DeformationReference& out) const {
  out.valid = false;
  if (!model_->transient_deformation() || inv_dt_ <= 0.0 || !geometry_valid_) return false;
  record_reference(last_state_.time - 1.0 / inv_dt_, delta_ref_, out);
  return true;
}

bool FilmWorkspace::reference_at(const FilmModel& m, const FilmState& s,
                                 DeformationReference& out) {
  check_model(m);
  out.valid = false;
  if (!m.transient_deformation()) return false;
  geometry_valid_ = false;  // the mesh is moved: the next solve places its own
  if (m.graded_columns_) place_columns(m, s);
  place_rows(m, s);
  transient_reference(m, s);
  if (inv_dt_ <= 0.0) return false;
  record_reference(s.time - 1.0 / inv_dt_, delta_ref_, out);
  return true;
}

void FilmWorkspace::pin_deformation_reference(const DeformationReference& r) {
  if (!model_->transient_deformation()) return;
  clear_deformation_clock();
  if (!r.valid) return;
  clock_.refs[0] = r;  // equal sizes: no allocation
  clock_.newest = 0;
  clock_.pinned = true;
}

DeformationReference FilmWorkspace::make_deformation_reference() const {
  DeformationReference r;
  if (!model_->transient_deformation()) return r;
  r = clock_.refs[0];
  r.valid = false;
  return r;
}

// Continuation in the pose (docs/theory.md, coupled solver): from the last converged state
// (or, before any, from the centred piston at rest, solved from the rigid film) along the
// straight line of states to s, in steps that double after a converged one and halve after
// a failed one, each from the last converged deformation, down to kMinContinuationStep.
// Ends with the geometry placed for s when it converges there.
bool FilmWorkspace::coupled_continuation(const FilmModel& m, const FilmState& s,
                                         CoupledProgress& pr) {
  const int budget = pr.iterations + m.case_.elastic.max_iterations;
  if (!coupled_warm_) {
    FilmState centred = s;
    centred.ecc_x = centred.ecc_y = centred.tilt_x = centred.tilt_y = 0.0;
    centred.ecc_x_rate = centred.ecc_y_rate = centred.tilt_x_rate = centred.tilt_y_rate = 0.0;
    coupled_place(m, centred);
    const bool ok = m.case_.elastic.solver == io::CoupledSolver::kFullSystem
                        ? coupled_full_newton(m, centred, budget, fischer_everywhere_, pr)
                        : coupled_newton(m, centred, budget, true, pr);
    if (!ok) return false;
    coupled_warm_ = true;
    save_converged(centred);
  }
  restore_converged();
  const FilmState from = converged_.state;
  double tau = 0.0;
  double dtau = 0.5;
  while (pr.iterations < budget) {
    const double next = std::min(1.0, tau + dtau);
    const FilmState target = next >= 1.0 ? s : states_between(from, s, next);
    coupled_place(m, target);
    ++pr.continuation_steps;
    const int step_budget = std::min(budget, pr.iterations + kContinuationStepIterations);
    const bool ok = coupled_full_newton(m, target, step_budget, fischer_everywhere_, pr);
    if (ok) {
      if (next >= 1.0) return true;
      save_converged(target);
      dtau = 2.0 * (next - tau);
      tau = next;
    } else {
      restore_converged();
      dtau = 0.5 * (next - tau);
      if (dtau < kMinContinuationStep) return false;
    }
  }
  return false;
}

// The coupled solve (docs/theory.md, coupled solver), elastic.solver = "auto": Newton on
// the deformation from the last converged one (none on a first solve); if that fails, the
// full system from the last converged pressure and deformation; then continuation in the
// pose (full system) from the last converged state; then Newton on the deformation from
// the rigid film. "full_system": the full system, then its continuation. Throws
// pg::RecoverableSolverError with the pose and the residuals if all fail, the last
// converged deformation kept for the next solve.
const FilmLoads& FilmWorkspace::solve_coupled(const FilmModel& m, const FilmState& s) {
  ++geometry_count_;
  ++coupled_solves_;
  geometry_valid_ = false;
  const int max_iterations = m.case_.elastic.max_iterations;
  const bool warm = coupled_warm_;
  const bool full = m.case_.elastic.solver == io::CoupledSolver::kFullSystem;
  CoupledProgress pr;
  // The next attempt starts from the last converged pressure and deformation.
  const auto from_last_film = [&] {
    restore_converged();
    coupled_place(m, s);
    pr.reynolds_failure.clear();
  };
  // Newton on the deformation from the secant predictor's (from the last converged one when
  // there is none, or when the predicted start fails).
  const bool predicted = warm && !full && secant_predictor_ && predict_deformation(m, s);
  coupled_place(m, s);
  bool converged = false;
  if (!full) converged = coupled_newton(m, s, max_iterations, true, pr);
  if (predicted) {
    ++predictions_;
    if (!converged) {
      ++predictions_failed_;
      from_last_film();
      converged = coupled_newton(m, s, pr.iterations + max_iterations, true, pr);
    }
  }
  if (!converged && warm) {
    // The full system from the last converged pressure and deformation.
    from_last_film();
    converged = coupled_full_newton(m, s, pr.iterations + max_iterations, true, pr);
    if (!converged) converged = coupled_from_history(m, s, pr);
  }
  if (!converged && !(s.same_geometry(converged_.state) && warm)) {
    converged = coupled_continuation(m, s, pr);
  }
  if (!converged && warm && !full) {
    // From the rigid film's high pressures: at edge contact the warm start can sit where
    // the Newton steps are poor (docs/results-ehd.md) while this start is not.
    coupled_place(m, s);
    delta_.setZero();
    pr.reynolds_failure.clear();
    converged = coupled_newton(m, s, pr.iterations + max_iterations, false, pr);
  }
  coupled_iterations_ += pr.iterations;
  const int nt = fem_.n_theta();
  const int n0 = fem_.node(0, fem_.row_lo());
  const auto nb = static_cast<Eigen::Index>(fem_.row_hi() - fem_.row_lo() + 1) * nt;
  if (!converged) {
    restore_converged();  // the next solve starts from the last converged one
    const std::string how =
        full   ? (warm ? " (by the full system from the last solve, then by continuation from its "
                         "pose)"
                       : " (by the full system, by continuation from the centred piston)")
        : warm ? " (from the last solve's deformation, by the full system from it, by "
                 "continuation from its pose, then from the rigid film)"
               : " (from the rigid film, then by continuation from the centred piston)";
    if (!pr.reynolds_failure.empty()) {
      throw RecoverableSolverError(fmt::format("coupled film solve{}, iteration {}: {}", how,
                                               pr.iterations, pr.reynolds_failure));
    }
    throw RecoverableSolverError(fmt::format(
        "coupled film solve (elastic.model) did not converge in {} iterations{} at ζ_OLE = "
        "{:.4f} mm, ζ_ILE = {:.4f} mm, e = ({:.4f}, {:.4f}) µm, tilt = ({:.6g}, {:.6g}) mrad, "
        "rates ė = ({:.6g}, {:.6g}) m/s, θ̇ = ({:.6g}, {:.6g}) rad/s, v_p = {:.6g} m/s, p_DC = "
        "{:.3f} MPa: residuals deformation {:.3g} c, {} {:.3g} (elastic.tolerance = "
        "{:g}); a larger elastic.max_iterations may help",
        pr.iterations, how, s.outer_edge * 1e3, s.inner_edge * 1e3, s.ecc_x * 1e6, s.ecc_y * 1e6,
        s.tilt_x * 1e3, s.tilt_y * 1e3, s.ecc_x_rate, s.ecc_y_rate, s.tilt_x_rate, s.tilt_y_rate,
        s.axial_velocity, s.chamber_pressure * 1e-6, pr.r_h,
        pr.r_f_reynolds ? "Reynolds rows (scaled)" : "load (in F_ref)", pr.r_f,
        m.case_.elastic.tolerance));
  }
  coupled_warm_ = true;
  save_converged(s);
  last_state_ = s;
  // The FEM's factorisation for the velocity sensitivities, at this K and cavitated set: the
  // full system solves without one, and the last one may be of another band (NaN loads'
  // derivatives in a quasistatic run before 2026-12-24).
  fem_.refactorize();
  compute_loads(m, s, false);
  loads_.coupled_iterations = pr.iterations;
  loads_.coupled_residual = std::max(pr.r_h, pr.r_f);
  loads_.coupled_continuation_steps = pr.continuation_steps;
  loads_.bore_deformation_max = response_bore_.segment(n0, nb).maxCoeff();
  loads_.bore_deformation_min = response_bore_.segment(n0, nb).minCoeff();
  loads_.piston_deformation_max = response_piston_.segment(n0, nb).maxCoeff();
  loads_.piston_deformation_min = response_piston_.segment(n0, nb).minCoeff();
  geometry_valid_ = true;
  return loads_;
}

}  // namespace pg::film
