#include "film/film_solver.hpp"

#include <algorithm>
#include <cmath>
#include <complex>
#include <limits>
#include <numbers>

#include <fmt/format.h>

#include <Eigen/Cholesky>

#include "core/error.hpp"
#include "tribology/contact.hpp"

namespace pg::film {

namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kTwoPi = 2.0 * std::numbers::pi;
constexpr int kCavitationMaxIterations = 200;

// A nodal field on one triangle: its vertex values and its (constant) P1 gradient.
struct TriangleField {
  double v[3] = {0, 0, 0};
  double dx = 0.0;
  double dy = 0.0;
  template <class Tri>
  void gather(const Eigen::VectorXd& field, const Tri& tri) {
    dx = 0.0;
    dy = 0.0;
    for (int a = 0; a < 3; ++a) {
      v[a] = field[tri.nodes[static_cast<std::size_t>(a)]];
      dx += v[a] * tri.grad[0][static_cast<std::size_t>(a)];
      dy += v[a] * tri.grad[1][static_cast<std::size_t>(a)];
    }
  }
  double at(const std::array<double, 3>& bary) const {
    return bary[0] * v[0] + bary[1] * v[1] + bary[2] * v[2];
  }
};

}  // namespace

FilmWorkspace::FilmWorkspace(const FilmModel& m)
    : model_(&m),
      fem_(m.n_theta_, m.n_rows_, kTwoPi * m.radius_),
      theta_(static_cast<std::size_t>(m.n_theta_) + 1, 0.0),
      col_x_(static_cast<std::size_t>(m.n_theta_), 0.0),
      sin_q_(static_cast<std::size_t>(m.n_theta_) * 6, 0.0),
      cos_q_(sin_q_.size(), 0.0),
      edge_sin_(static_cast<std::size_t>(m.n_theta_) * 3, 0.0),
      edge_cos_(edge_sin_.size(), 0.0),
      edge_w_(edge_sin_.size(), 0.0) {
  const int nt = fem_.n_theta();
  for (int i = 0; i <= nt; ++i) theta_[static_cast<std::size_t>(i)] = kTwoPi * i / nt;
  set_column_tables(m);
  const auto n_points = static_cast<std::size_t>(fem_.num_triangles()) * 3;
  h_q_.assign(n_points, 0.0);
  phi_c_q_.assign(n_points, 1.0);
  dphis_q_.assign(n_points, 0.0);
  shear_p_q_.assign(n_points, 0.0);
  shear_v_q_.assign(n_points, 0.0);
  pc_q_.assign(n_points, 0.0);
  for (auto& d : dsource_) d = Eigen::VectorXd::Zero(fem_.num_nodes());
  for (auto& d : dpressure_) d = Eigen::VectorXd::Zero(fem_.num_nodes());
  for (auto& g : load_weight_) g = Eigen::VectorXd::Zero(fem_.num_nodes());
  clipped_.assign(static_cast<std::size_t>(fem_.num_nodes()), 0);
  if (m.variable_viscosity()) {
    p_ = Eigen::VectorXd::Zero(fem_.num_nodes());
    q_slope_ = Eigen::VectorXd::Ones(fem_.num_nodes());
  }
  for (const int h : m.expected_band_heights()) fem_.prepare_band(h);
  if (m.coupled()) {
    const Eigen::Index n = fem_.num_nodes();
    for (Eigen::VectorXd* v : {&delta_, &response_bore_, &response_piston_, &h_rigid_node_,
                               &node_load_, &node_area_, &converged_.delta, &converged_.p}) {
      *v = Eigen::VectorXd::Zero(n);
    }
    converged_.cavitation.assign(static_cast<std::size_t>(n), 0);
    node_sin_.assign(static_cast<std::size_t>(nt), 0.0);
    node_cos_.assign(static_cast<std::size_t>(nt), 0.0);
    rows_bore_.assign(static_cast<std::size_t>(fem_.n_rows()), 0.0);
    rows_piston_.assign(static_cast<std::size_t>(fem_.n_rows()), 0.0);
    for (auto* v : {&dax_q_, &day_q_, &dpsi_h_q_, &dpsi_g_q_}) v->assign(n_points, 0.0);
    dr_nodes_.assign(n_points / 3, {});
    dr_block_.assign(n_points / 3, {});
    for (Eigen::VectorXd* v :
         {&contact_slope_, &nk_v_, &nk_dr_, &nk_dp_, &nk_load_, &nk_bore_, &nk_piston_, &nk_step_,
          &nk_w_, &nk_b_, &nk_u_, &nk_r_, &nk_dz_, &nk_t_, &nk_q_}) {
      *v = Eigen::VectorXd::Zero(n);
    }
    krylov_ = Eigen::MatrixXd::Zero(n, kGmresRestart + 1);
    hessenberg_ = Eigen::MatrixXd::Zero(kGmresRestart + 1, kGmresRestart);
    givens_c_ = Eigen::VectorXd::Zero(kGmresRestart);
    givens_s_ = Eigen::VectorXd::Zero(kGmresRestart);
    gmres_g_ = Eigen::VectorXd::Zero(kGmresRestart + 1);
    const GapElasticity* el = m.elasticity();
    if (el != nullptr && el->model == io::ElasticModel::kFiniteElement) {
      bushing_op_.emplace(*el->bushing);
      piston_op_.emplace(*el->piston);
      bushing_transfer_.emplace(el->bushing->grid, nt, fem_.n_rows());
      piston_transfer_.emplace(el->piston->grid, nt, fem_.n_rows());
      bore_patch_p_.assign(static_cast<std::size_t>(el->bushing->grid.size()), 0.0);
      bore_patch_d_.assign(bore_patch_p_.size(), 0.0);
      piston_patch_p_.assign(static_cast<std::size_t>(el->piston->grid.size()), 0.0);
      piston_patch_d_.assign(piston_patch_p_.size(), 0.0);
      scratch_bore_p_ = bore_patch_p_;
      scratch_bore_d_ = bore_patch_p_;
      scratch_piston_p_ = piston_patch_p_;
      scratch_piston_d_ = piston_patch_p_;
      converged_.bore_patch.assign(bore_patch_d_.size(), 0.0);
      converged_.piston_patch.assign(piston_patch_d_.size(), 0.0);
      const auto& g = el->piston->grid;
      for (int k = 0; k < g.n_theta; ++k) {
        ring_cos_.push_back(std::cos(g.theta_centre(k)));
        ring_sin_.push_back(std::sin(g.theta_centre(k)));
      }
    }
    for (Eigen::VectorXd* v : {&x_, &f_, &x_accepted_, &step_}) *v = Eigen::VectorXd::Zero(n);
    if (m.transient_deformation()) {
      for (DeformationReference& r : clock_.refs) {
        r.theta.assign(static_cast<std::size_t>(nt) + 1, 0.0);
        r.zeta.assign(static_cast<std::size_t>(fem_.n_rows()), 0.0);
        r.delta.assign(static_cast<std::size_t>(n), 0.0);
      }
      delta_ref_ = Eigen::VectorXd::Zero(n);
      ref_column_.assign(static_cast<std::size_t>(nt), 0);
      ref_column_weight_.assign(static_cast<std::size_t>(nt), 0.0);
    }
    for (auto& h : history_) h = converged_;
    // The full-system Newton's storage (docs/theory.md, coupled solver): dense over the
    // strip's nodes; the contact's Woodbury factors grow with the largest contact set met.
    for (Eigen::VectorXd* v :
         {&fs_p_, &fs_r_, &fs_da_, &fs_db_, &fs_e_, &fs_dp_, &fs_dx_, &fs_z_, &fs_rhs_,
          &fs_p_accepted_, &fs_x_accepted_, &fs_t1_, &fs_t2_, &fs_t3_, &fs_gs_}) {
      *v = Eigen::VectorXd::Zero(n);
    }
    for (Eigen::MatrixXd* a : {&fs_c_, &fs_y_, &fs_schur_}) *a = Eigen::MatrixXd::Zero(n, n);
    fs_vf_ = Eigen::VectorXf::Zero(n);
    fs_of_ = Eigen::VectorXf::Zero(n);
    fs_krylov_ = Eigen::MatrixXd::Zero(n, kFullGmresIterations + 1);
    fs_hessenberg_ = Eigen::MatrixXd::Zero(kFullGmresIterations + 1, kFullGmresIterations);
    fs_cs_ = Eigen::VectorXd::Zero(kFullGmresIterations);
    fs_sn_ = Eigen::VectorXd::Zero(kFullGmresIterations);
    fs_g_ = Eigen::VectorXd::Zero(kFullGmresIterations + 1);
    fs_c_rows_.assign(2 * static_cast<std::size_t>(fem_.n_rows()), 0.0);
    fs_c_theta_.assign(static_cast<std::size_t>(nt), 0.0);
  }
}

void FilmWorkspace::warm_start_from(const FilmWorkspace& other) {
  fem_.copy_cavitation(other.fem_);
  if (model_->transient_deformation()) clock_ = other.clock_;  // equal sizes: no allocation
  if (!model_->coupled() || !other.coupled_warm_) return;
  // The other's last converged film (its current fields are that film, restored if its last
  // solve failed), as this workspace's start.
  converged_ = other.converged_;
  history_ = other.history_;
  history_count_ = other.history_count_;
  history_newest_ = other.history_newest_;
  response_bore_ = other.response_bore_;
  response_piston_ = other.response_piston_;
  coupled_warm_ = true;
  restore_converged();
}

void FilmWorkspace::save_converged(const FilmState& s) {
  converged_.state = s;
  converged_.delta = delta_;
  converged_.p = pressure();
  converged_.bore_patch = bore_patch_d_;
  converged_.piston_patch = piston_patch_d_;
  fem_.save_cavitation(converged_.cavitation);
  // Into the history when it is not (nearly) the newest entry's state: the integrator's
  // Jacobian columns would otherwise fill it with one state.
  if (history_newest_ < 0 ||
      state_distance(*model_, s, history_[static_cast<std::size_t>(history_newest_)].state) >
          kHistorySeparation) {
    history_newest_ = (history_newest_ + 1) % kHistory;
    history_count_ = std::min(history_count_ + 1, kHistory);
  }
  history_[static_cast<std::size_t>(history_newest_)] = converged_;
}

// A distance between two states in the film's own scales (docs/theory.md, coupled solver):
// the largest change of the eccentricities at the edges in c, of their rates in c ω (ω =
// u/R), of ζ_OLE in c and of p_DC in MPa.
double FilmWorkspace::state_distance(const FilmModel& m, const FilmState& a,
                                     const FilmState& b) const {
  const double c = m.clearance_;
  const double v_ref = std::max(c * std::abs(a.sliding_velocity) / m.radius_, 1e-12);
  double d = 0.0;
  for (const double zeta : {a.outer_edge, a.inner_edge}) {
    d = std::max(d, (std::abs(a.ecc_x_at(zeta) - b.ecc_x_at(zeta)) +
                     std::abs(a.ecc_y_at(zeta) - b.ecc_y_at(zeta))) /
                        c);
    d = std::max(d, (std::abs(a.ecc_x_rate_at(zeta) - b.ecc_x_rate_at(zeta)) +
                     std::abs(a.ecc_y_rate_at(zeta) - b.ecc_y_rate_at(zeta))) /
                        v_ref);
  }
  d = std::max(d, std::abs(a.outer_edge - b.outer_edge) / c);
  d = std::max(d, std::abs(a.chamber_pressure - b.chamber_pressure) / 1e6);
  return d;
}

void FilmWorkspace::restore_converged() {
  if (!coupled_warm_) return;  // nothing converged yet: the next solve starts from δ = 0
  delta_ = converged_.delta;
  bore_patch_d_ = converged_.bore_patch;
  piston_patch_d_ = converged_.piston_patch;
  fem_.restore_cavitation(converged_.cavitation);
}

void FilmWorkspace::check_model(const FilmModel& m) const {
  if (&m != model_) {
    throw std::logic_error("film workspace used with a model it was not built for");
  }
}

void FilmWorkspace::place_columns(const FilmModel& m, const FilmState& s) {
  const auto edge = [&](double zeta) {
    // E = e_y + i e_x: its argument is θ of the thinnest film (θ from +y towards +x).
    return std::complex<double>(s.ecc_y_at(zeta), s.ecc_x_at(zeta));
  };
  circumferential_columns(m.case_.film.circumferential_grading, m.clearance_, edge(s.outer_edge),
                          edge(s.inner_edge), theta_);
  set_column_tables(m);
}

void FilmWorkspace::set_column_tables(const FilmModel& m) {
  const int nt = fem_.n_theta();
  for (int i = 0; i < nt; ++i) {
    col_x_[static_cast<std::size_t>(i)] = m.radius_ * theta_[static_cast<std::size_t>(i)];
  }
  fem_.set_columns(col_x_);
  // Edge rule: 3-point Gauss–Legendre on each θ segment.
  const double gl_x[3] = {-std::sqrt(0.6), 0.0, std::sqrt(0.6)};
  constexpr double kGlW[3] = {5.0 / 9, 8.0 / 9, 5.0 / 9};
  for (int i = 0; i < nt; ++i) {
    const double t0 = theta_[static_cast<std::size_t>(i)];
    const double dt = theta_[static_cast<std::size_t>(i) + 1] - t0;
    for (int k = 0; k < 2; ++k) {
      for (int q = 0; q < 3; ++q) {
        const double xi = k == 0 ? m.bary_[q][1] + m.bary_[q][2] : m.bary_[q][1];
        const double theta = t0 + xi * dt;
        const auto idx = static_cast<std::size_t>(i * 2 + k) * 3 + static_cast<std::size_t>(q);
        sin_q_[idx] = std::sin(theta);
        cos_q_[idx] = std::cos(theta);
      }
    }
    for (int g = 0; g < 3; ++g) {
      const double theta = t0 + (0.5 + 0.5 * gl_x[g]) * dt;
      const auto idx = static_cast<std::size_t>(i) * 3 + static_cast<std::size_t>(g);
      edge_sin_[idx] = std::sin(theta);
      edge_cos_[idx] = std::cos(theta);
      edge_w_[idx] = 0.5 * kGlW[g] * fem_.dx(i);
    }
  }
}

void FilmWorkspace::place_rows(const FilmModel& m, const FilmState& s) {
  m.check_edges(s);
  auto& y = fem_.row_y();
  const int n_rows = fem_.n_rows();
  int lo = 0;
  int hi = n_rows - 1;
  if (m.snapped_) {
    for (int j = 0; j < n_rows; ++j) {
      y[static_cast<std::size_t>(j)] = m.body_start_ + j * m.body_step_;
    }
    lo = std::clamp(static_cast<int>(std::lround((s.outer_edge - m.body_start_) / m.body_step_)), 0,
                    n_rows - 1);
    hi = std::clamp(static_cast<int>(std::lround((s.inner_edge - m.body_start_) / m.body_step_)), 0,
                    n_rows - 1);
    if (hi - lo < 2) {
      throw SolverError(
          fmt::format("gap of {:.4f} mm is shorter than two mesh rows ({:.4f} mm each)",
                      (s.inner_edge - s.outer_edge) * 1e3, m.body_step_ * 1e3));
    }
    y[static_cast<std::size_t>(lo)] = s.outer_edge;
    y[static_cast<std::size_t>(hi)] = s.inner_edge;
  } else {
    // Rows mapped onto the gap, clustered towards both edges by β (film.edge_grading):
    // ζ(s) = ζ_OLE + L ((1 − β) s + β (1 − cos πs)/2), s = j/N.
    const double length = s.inner_edge - s.outer_edge;
    const double beta = m.case_.film.edge_grading;
    for (int j = 0; j < n_rows; ++j) {
      const double u = static_cast<double>(j) / (n_rows - 1);
      y[static_cast<std::size_t>(j)] =
          s.outer_edge + length * ((1.0 - beta) * u + beta * 0.5 * (1.0 - std::cos(kPi * u)));
    }
    y[static_cast<std::size_t>(n_rows - 1)] = s.inner_edge;
  }
  // The Dirichlet values in the reduced pressure (the pressures themselves for a constant μ).
  const auto& rp = m.reduced_;
  fem_.set_band(lo, hi, rp.reduced(s.case_pressure), rp.reduced(s.chamber_pressure));
}

template <class OnTriangle, class OnPoint>
void FilmWorkspace::for_each_point(const FilmModel& m, OnTriangle&& on_triangle,
                                   OnPoint&& on_point) const {
  const int nt = fem_.n_theta();
  const auto& y = fem_.row_y();
  for (int j = fem_.row_lo(); j < fem_.row_hi(); ++j) {
    const double y0 = y[static_cast<std::size_t>(j)];
    const double dy = y[static_cast<std::size_t>(j) + 1] - y0;
    for (int i = 0; i < nt; ++i) {
      for (int k = 0; k < 2; ++k) {
        TriangleView tri;
        tri.t = 2 * (j * nt + i) + k;
        tri.kind = k;
        tri.nodes = fem_.triangle_nodes(tri.t);
        tri.grad = fem::PeriodicStripFem::gradients(k, fem_.dx(i), dy);
        tri.w = fem_.dx(i) * dy / 6.0;
        on_triangle(tri);
        for (int q = 0; q < 3; ++q) {
          const auto tq = static_cast<std::size_t>(i * 2 + k) * 3 + static_cast<std::size_t>(q);
          PointView pt;
          pt.q = q;
          pt.qi = static_cast<std::size_t>(tri.t) * 3 + static_cast<std::size_t>(q);
          pt.sin_t = sin_q_[tq];
          pt.cos_t = cos_q_[tq];
          pt.zeta = y0 + m.eta_[static_cast<std::size_t>(k)][static_cast<std::size_t>(q)] * dy;
          on_point(tri, pt);
        }
      }
    }
  }
}

// docs/model.md §3, §9: per triangle ∫a_x, ∫a_y and −∫N_a ψ with
//   a = φ h³/12μ,  ψ = Ū·φc∇h + ((U_1−U_2)/2)·σ∇φs + φc ∂h/∂t,
//   Ū = (u/2, −v_p/2), U_1 − U_2 = (−u, v_p), σ∇φs = (V_r1 − V_r2) Φs'(H) ∇h.
// μ is μ0 = fluid.viscosity: with a pressure-dependent law the unknown is the reduced
// pressure q, whose equation is this one (docs/theory.md, reduced pressure).
// Coupled film (docs/theory.md): h += δ (nodal, P1) with its gradient in the wedge terms.
void FilmWorkspace::assemble_inputs(const FilmModel& m, const FilmState& s, bool same_geometry) {
  const double u = s.sliding_velocity;
  const double v = s.axial_velocity;
  const bool deformed = m.elastic_ != nullptr;
  auto& inputs = fem_.inputs();
  TriangleField df;  // δ on the triangle
  TriangleField rf;  // the transient step's reference δ on the triangle
  const bool transient = deformed && inv_dt_ > 0.0;
  // same_geometry: only the velocities changed, so h, the flow factors and the element
  // stiffness are those of the last solve (cached per point); only the loads are rebuilt.
  for_each_point(
      m,
      [&](const TriangleView& tri) {
        auto& in = inputs[static_cast<std::size_t>(tri.t)];
        if (same_geometry) {
          in.f = {};
        } else {
          in = {};
        }
        if (deformed) df.gather(delta_, tri);
        if (transient) rf.gather(delta_ref_, tri);
      },
      [&](const TriangleView& tri, const PointView& pt) {
        fem::TriangleInput& in = inputs[static_cast<std::size_t>(tri.t)];
        const double st = pt.sin_t;
        const double ct = pt.cos_t;
        const double zeta = pt.zeta;
        const double ex = s.ecc_x_at(zeta);
        const double ey = s.ecc_y_at(zeta);
        double dhdt = -s.ecc_x_rate_at(zeta) * st - s.ecc_y_rate_at(zeta) * ct;
        double dhdx = (-ex * ct + ey * st) / m.radius_;
        double dhdy = -s.tilt_y * st + s.tilt_x * ct;
        const auto& bary = m.bary_[static_cast<std::size_t>(pt.q)];
        // Transient deformation (docs/theory.md): ∂δ/∂t at this point of the piston by the
        // backward-Euler step (δ − δ_ref)/(t − t_ref).
        if (transient) dhdt += (df.at(bary) - rf.at(bary)) * inv_dt_;
        if (deformed) {
          dhdx += df.dx;
          dhdy += df.dy;
        }
        if (!same_geometry) {
          double h = m.film_thickness(s, st, ct, zeta);
          if (deformed) h += df.at(bary);
          const double mu = m.viscosity_;
          const double inv12mu = 1.0 / (12.0 * mu);
          h_q_[pt.qi] = h;
          const double hf = std::max(h, m.h_floor_);
          double phi_x = 1.0;
          double phi_y = 1.0;
          double phi_c = 1.0;
          double dphis = 0.0;
          // Viscous shear on the piston (Patir–Cheng 1979, docs/model.md §6), per unit velocity
          // and pressure gradient; used by compute_loads(). Below H = 0.5, outside the fits,
          // the Couette stress is held at its H = 0.5 value (docs/theory.md).
          double couette = 1.0;  // (Φf − φfs)
          double fp = 1.0;       // Φfp
          double h_couette = hf;
          tribology::Factors dfac{};  // d/dH of the factors (the coupled Newton step's)
          if (!m.smooth_) {
            const double H = hf / m.sigma_;
            const tribology::Factors fac = deformed ? m.factors_.at(H, dfac) : m.factors_.at(H);
            phi_x = fac.phi_x;
            phi_y = fac.phi_y;
            phi_c = fac.phi_c;
            dphis = m.variance_diff_ * fac.dphi_s;
            // The shear fits' clamp; with the default floor (0.5 σ) H is above it already.
            const double H_shear = std::max(H, tribology::kShearFitMinH);
            const tribology::Factors shear = H_shear == H ? fac : m.factors_.at(H_shear);
            couette = shear.phi_f - m.variance_diff_ * shear.phi_fs;
            fp = shear.phi_fp;
            h_couette = H_shear * m.sigma_;
          }
          if (deformed) {
            // ∂/∂h of the Poiseuille coefficients and of φc, σ∂φs/∂H (the Newton step of the
            // coupled solve): the tables' own cubics' slopes in H, 0 on the floor.
            double dax = 0, day = 0, dphic = 0, ddphis = 0;
            if (h > m.h_floor_) {
              double dphix = 0, dphiy = 0;
              if (!m.smooth_) {
                const double inv = 1.0 / m.sigma_;  // dH/dh
                dphix = dfac.phi_x * inv;
                dphiy = dfac.phi_y * inv;
                dphic = dfac.phi_c * inv;
                ddphis = m.variance_diff_ * dfac.dphi_s * inv;
              }
              dax = (dphix * hf + 3.0 * phi_x) * hf * hf * inv12mu;
              day = (dphiy * hf + 3.0 * phi_y) * hf * hf * inv12mu;
            }
            dax_q_[pt.qi] = dax;
            day_q_[pt.qi] = day;
            dpsi_h_q_[pt.qi] = dphic;  // completed with the wedge terms below
            dpsi_g_q_[pt.qi] = ddphis;
          }
          phi_c_q_[pt.qi] = phi_c;
          dphis_q_[pt.qi] = dphis;
          shear_p_q_[pt.qi] = fp * 0.5 * hf;             // Φfp h_f / 2
          shear_v_q_[pt.qi] = mu * couette / h_couette;  // μ0 (Φf − φfs)/h_c
          const double h3 = hf * hf * hf * inv12mu;
          in.kx += tri.w * phi_x * h3;
          in.ky += tri.w * phi_y * h3;
        }
        const double phi_c = phi_c_q_[pt.qi];
        const double dphis = dphis_q_[pt.qi];
        const double psi = phi_c * (0.5 * u * dhdx - 0.5 * v * dhdy + dhdt) +
                           dphis * (-0.5 * u * dhdx + 0.5 * v * dhdy);
        for (int k = 0; k < 3; ++k) {
          in.f[static_cast<std::size_t>(k)] -= tri.w * m.bary_[pt.q][k] * psi;
        }
        if (deformed && !same_geometry) {
          // ∂ψ/∂δ[v] = c_h v + c_g (½u ∂v/∂x − ½v_p ∂v/∂y) at the point.
          const double w1 = 0.5 * u * dhdx - 0.5 * v * dhdy + dhdt;
          const double w2 = -0.5 * u * dhdx + 0.5 * v * dhdy;
          dpsi_h_q_[pt.qi] = dpsi_h_q_[pt.qi] * w1 + dpsi_g_q_[pt.qi] * w2;
          if (transient) dpsi_h_q_[pt.qi] += phi_c * inv_dt_;  // φc ∂(δ̇)/∂δ
          dpsi_g_q_[pt.qi] = phi_c - dphis;
        }
      });
}

// ∂(K p − F)/∂δ · v at the last assembly and solve (docs/theory.md, coupled solver): per
// triangle dK[v] p − dF[v] from the per-point derivatives of assemble_inputs().
void FilmWorkspace::residual_derivative(const FilmModel& m, const FilmState& s,
                                        const Eigen::VectorXd& v, Eigen::VectorXd& out) const {
  out.setZero();
  const auto& p = fem_.pressure();
  const double u = s.sliding_velocity;
  const double vp = s.axial_velocity;
  TriangleField vf;
  TriangleField pf;
  double dkx = 0, dky = 0;
  std::array<double, 3> df{};
  for_each_point(
      m,
      [&](const TriangleView& tri) {
        vf.gather(v, tri);
        pf.gather(p, tri);
        dkx = 0;
        dky = 0;
        df = {};
      },
      [&](const TriangleView& tri, const PointView& pt) {
        const auto& bary = m.bary_[static_cast<std::size_t>(pt.q)];
        const double vq = vf.at(bary);
        dkx += tri.w * dax_q_[pt.qi] * vq;
        dky += tri.w * day_q_[pt.qi] * vq;
        const double dpsi =
            dpsi_h_q_[pt.qi] * vq + dpsi_g_q_[pt.qi] * (0.5 * u * vf.dx - 0.5 * vp * vf.dy);
        for (std::size_t a = 0; a < 3; ++a) df[a] -= tri.w * bary[a] * dpsi;
        if (pt.q == 2) {
          for (std::size_t a = 0; a < 3; ++a) {
            out[tri.nodes[a]] +=
                dkx * tri.grad[0][a] * pf.dx + dky * tri.grad[1][a] * pf.dy - df[a];
          }
        }
      });
}

// residual_derivative() as element blocks: per triangle B[a][b] = ∂x_a·K_x[b] ∂_x p +
// ∂y_a·K_y[b] ∂_y p + Σ_q w N_a (c_h N_b + c_g (½u ∂x_b − ½v_p ∂y_b)), K_x[b] = Σ_q w
// ∂a_x/∂h N_b (and K_y), so that out_a += Σ_b B[a][b] v_b is residual_derivative()'s sum
// regrouped.
void FilmWorkspace::prepare_residual_derivative(const FilmModel& m, const FilmState& s) {
  const auto& p = fem_.pressure();
  const double u = s.sliding_velocity;
  const double vp = s.axial_velocity;
  TriangleField pf;
  std::array<double, 3> kx{};
  std::array<double, 3> ky{};
  std::array<double, 9> src{};
  dr_count_ = 0;
  for_each_point(
      m,
      [&](const TriangleView& tri) {
        pf.gather(p, tri);
        kx = {};
        ky = {};
        src = {};
      },
      [&](const TriangleView& tri, const PointView& pt) {
        const auto& bary = m.bary_[static_cast<std::size_t>(pt.q)];
        const double ax = tri.w * dax_q_[pt.qi];
        const double ay = tri.w * day_q_[pt.qi];
        const double ch = dpsi_h_q_[pt.qi];
        const double cg = dpsi_g_q_[pt.qi];
        for (std::size_t b = 0; b < 3; ++b) {
          kx[b] += ax * bary[b];
          ky[b] += ay * bary[b];
          const double col =
              ch * bary[b] + cg * (0.5 * u * tri.grad[0][b] - 0.5 * vp * tri.grad[1][b]);
          for (std::size_t a = 0; a < 3; ++a) src[3 * a + b] += tri.w * bary[a] * col;
        }
        if (pt.q == 2) {
          const auto i = static_cast<std::size_t>(dr_count_++);
          dr_nodes_[i] = tri.nodes;
          auto& blk = dr_block_[i];
          for (std::size_t a = 0; a < 3; ++a) {
            for (std::size_t b = 0; b < 3; ++b) {
              blk[3 * a + b] =
                  tri.grad[0][a] * pf.dx * kx[b] + tri.grad[1][a] * pf.dy * ky[b] + src[3 * a + b];
            }
          }
        }
      });
}

void FilmWorkspace::apply_residual_derivative(const Eigen::VectorXd& v,
                                              Eigen::VectorXd& out) const {
  out.setZero();
  for (std::size_t i = 0; i < static_cast<std::size_t>(dr_count_); ++i) {
    const auto& nd = dr_nodes_[i];
    const auto& blk = dr_block_[i];
    const double v0 = v[nd[0]];
    const double v1 = v[nd[1]];
    const double v2 = v[nd[2]];
    for (std::size_t a = 0; a < 3; ++a) {
      out[nd[a]] += blk[3 * a] * v0 + blk[3 * a + 1] * v1 + blk[3 * a + 2] * v2;
    }
  }
}

double FilmWorkspace::residual_derivative_block_error(const FilmModel& m, const FilmState& s,
                                                      const Eigen::VectorXd& v) {
  prepare_residual_derivative(m, s);
  Eigen::VectorXd by_blocks(v.size());
  Eigen::VectorXd by_quadrature(v.size());
  apply_residual_derivative(v, by_blocks);
  residual_derivative(m, s, v, by_quadrature);
  return (by_blocks - by_quadrature).cwiseAbs().maxCoeff() /
         std::max(by_quadrature.cwiseAbs().maxCoeff(), 1e-300);
}

// The FEM's unknown is the reduced pressure q (the pressure itself for a constant μ): the
// cavitation condition p ≥ p_cav is q ≥ Q(p_cav) (Q increasing), and p = P(q) node by node
// afterwards (docs/theory.md, reduced pressure).
void FilmWorkspace::solve_reynolds(const FilmModel& m) {
  const double p_cav = m.reduced_.reduced(m.case_.film.cavitation_pressure);
  switch (m.case_.film.cavitation) {
    case io::Cavitation::kNone:
      fem_.solve_linear();
      break;
    case io::Cavitation::kClip: {
      fem_.solve_linear();
      auto& p = fem_.pressure_mut();
      for (int n = 0; n < fem_.num_nodes(); ++n) {
        const bool clip = fem_.status(n) == fem::NodeStatus::kFree && p[n] < p_cav;
        clipped_[static_cast<std::size_t>(n)] = clip ? 1 : 0;
        if (clip) p[n] = p_cav;
      }
      break;
    }
    case io::Cavitation::kReynolds:
      fem_.solve_complementarity(p_cav, kCavitationMaxIterations);
      break;
  }
  if (!m.variable_viscosity_) return;
  const auto& q = fem_.pressure();
  for (int n = 0; n < fem_.num_nodes(); ++n) {
    p_[n] = m.reduced_.pressure(q[n]);
    q_slope_[n] = m.reduced_.slope_at(q[n], p_[n]);
  }
}

const FilmLoads& FilmWorkspace::solve(const FilmModel& m, const FilmState& s) {
  ++solve_count_;
  if (m.coupled()) return solve_coupled(m, s);
  // A state that differs from the last solved one only in its velocities has the same
  // mesh, film thickness and stiffness matrix (docs/model.md §8: the loads are affine in the
  // velocities); the per-point factors are then reused and the FEM reuses its factorisation.
  const bool same_geometry = geometry_valid_ && s.same_geometry(last_state_);
  geometry_valid_ = false;  // until this solve has completed
  if (!same_geometry) ++geometry_count_;
  if (!same_geometry && m.graded_columns_) place_columns(m, s);
  place_rows(m, s);
  assemble_inputs(m, s, same_geometry);
  fem_.assemble();
  solve_reynolds(m);
  last_state_ = s;
  compute_loads(m, s, same_geometry);
  geometry_valid_ = true;
  return loads_;
}

void FilmWorkspace::coupled_geometry(const FilmModel& m, const FilmState& s) {
  const int nt = fem_.n_theta();
  const auto& y = fem_.row_y();
  for (int i = 0; i < nt; ++i) {
    node_sin_[static_cast<std::size_t>(i)] = std::sin(theta_[static_cast<std::size_t>(i)]);
    node_cos_[static_cast<std::size_t>(i)] = std::cos(theta_[static_cast<std::size_t>(i)]);
  }
  for (int j = fem_.row_lo(); j <= fem_.row_hi(); ++j) {
    const double zeta = y[static_cast<std::size_t>(j)];
    const auto r = static_cast<std::size_t>(j - fem_.row_lo());
    rows_bore_[r] = zeta - s.outer_edge + s.bore_shift;  // the bushing's s (0 at z_case)
    rows_piston_[r] = zeta - m.body_start_;              // the piston's s (0 at its head end)
    for (int i = 0; i < nt; ++i) {
      h_rigid_node_[fem_.node(i, j)] = m.film_thickness(
          s, node_sin_[static_cast<std::size_t>(i)], node_cos_[static_cast<std::size_t>(i)], zeta);
    }
  }
  // Lumped nodal areas: a third of every triangle to each vertex (tri.w = area / 3).
  node_area_.setZero();
  for_each_point(
      m,
      [&](const TriangleView& tri) {
        for (const int n : tri.nodes) node_area_[n] += tri.w;
      },
      [](const TriangleView&, const PointView&) {});
}

// docs/model.md §6.
void FilmWorkspace::compute_loads(const FilmModel& m, const FilmState& s, bool same_geometry) {
  FilmLoads L;
  const auto& p = pressure();
  const bool variable_mu = m.variable_viscosity_;
  const double u = s.sliding_velocity;
  const double v = s.axial_velocity;
  const double ke = m.case_.surfaces.contact_modulus;
  const double mu_f = m.case_.surfaces.friction_coefficient;
  const auto f52_form = m.case_.surfaces.f52;
  const double speed = std::hypot(u, v);
  const bool componentwise =
      m.case_.surfaces.contact_friction == io::ContactFriction::kComponentwise;
  // Unit direction of the contact shear on the piston: along the bore's motion (u, −v_p).
  double cdir_x = 0.0;
  double cdir_y = 0.0;
  if (componentwise) {
    cdir_x = (u > 0) - (u < 0);
    cdir_y = -((v > 0) - (v < 0));
  } else if (speed > 0) {
    cdir_x = u / speed;
    cdir_y = -v / speed;
  }
  const bool clip_mode = m.case_.film.cavitation == io::Cavitation::kClip;
  double area = 0.0;
  double contact_area = 0.0;
  double cavitated_area = 0.0;
  double capped_area = 0.0;
  double shear_limited_area = 0.0;
  const double p_cap = m.reduced_pressure().cap_pressure();
  TriangleField pf;
  auto on_triangle = [&](const TriangleView& tri) {
    pf.gather(p, tri);
    for (int a = 0; a < 3; ++a) {
      const int node = tri.nodes[static_cast<std::size_t>(a)];
      if (fem_.status(node) == fem::NodeStatus::kCavitated ||
          (clip_mode && clipped_[static_cast<std::size_t>(node)])) {
        cavitated_area += tri.w;  // lumped: a third of the triangle per vertex
      }
      if (p[node] >= p_cap) capped_area += tri.w;
    }
  };
  auto on_point = [&](const TriangleView& tri, const PointView& pt) {
    const double w = tri.w;
    const double st = pt.sin_t;
    const double ct = pt.cos_t;
    const double zeta = pt.zeta;
    const double h = h_q_[pt.qi];
    const double pq = pf.at(m.bary_[static_cast<std::size_t>(pt.q)]);
    const double dpdx = pf.dx;
    const double dpdy = pf.dy;
    const double pc =
        same_geometry ? pc_q_[pt.qi] : tribology::asperity_pressure(h, m.sigma_, ke, f52_form);
    const double total = pq + pc;
    // Normal load: dF = −(p + p_c) n dA, n = (sin θ, cos θ, 0).
    L.force_x -= w * total * st;
    L.force_y -= w * total * ct;
    L.moment_x += w * total * zeta * ct;
    L.moment_y -= w * total * zeta * st;
    L.contact_force_x -= w * pc * st;
    L.contact_force_y -= w * pc * ct;
    L.contact_moment_x += w * pc * zeta * ct;
    L.contact_moment_y -= w * pc * zeta * st;
    // Viscous shear on the piston: its per-point factors come from assemble_inputs().
    if (!same_geometry) pc_q_[pt.qi] = pc;
    // The Couette shear with μ̂(p) at the point (μ0 in shear_v_q_).
    const double sv =
        variable_mu ? shear_v_q_[pt.qi] * (m.viscosity_at(pq) / m.viscosity_) : shear_v_q_[pt.qi];
    // The viscous shear, limited in magnitude by the oil's limiting shear stress when the
    // case asks for it (docs/model.md §13, shear limit).
    const tribology::LimitedShear limited = tribology::limit_shear(
        m.shear_limit_, sv * u - shear_p_q_[pt.qi] * dpdx, -sv * v - shear_p_q_[pt.qi] * dpdy, pq);
    const double tau_x = limited.tau_x;
    const double tau_y = limited.tau_y;
    if (limited.limited) shear_limited_area += w;
    const double tc = mu_f * pc;
    const double tc_x = tc * cdir_x;
    const double tc_y = tc * cdir_y;
    const double sx = tau_x + tc_x;
    const double sy = tau_y + tc_y;
    // Circumferential t(θ) = (cos θ, −sin θ, 0); axial ẑ.
    L.friction_force_x += w * sx * ct;
    L.friction_force_y -= w * sx * st;
    L.friction_axial_viscous += w * tau_y;
    L.friction_axial_contact += w * tc_y;
    // r × dF with r = ζ ẑ + R n: (τ_x ζ sin θ + τ_y R cos θ, τ_x ζ cos θ − τ_y R sin θ).
    L.friction_moment_x += w * (sx * zeta * st + sy * m.radius_ * ct);
    L.friction_moment_y += w * (sx * zeta * ct - sy * m.radius_ * st);
    // P_f = −∫ τ·V_rel dA, V_rel = (−u, v_p).
    L.power_loss_viscous += w * (tau_x * u - tau_y * v);
    L.power_loss_contact += w * (tc_x * u - tc_y * v);
    L.contact_force += w * pc;
    area += w;
    if (pc > 0) contact_area += w;
  };
  for_each_point(m, on_triangle, on_point);
  L.friction_force_axial = L.friction_axial_viscous + L.friction_axial_contact;
  L.contact_area_fraction = area > 0 ? contact_area / area : 0.0;
  L.cavitated_area_fraction = area > 0 ? cavitated_area / area : 0.0;
  L.viscosity_capped_area_fraction = area > 0 ? capped_area / area : 0.0;
  L.shear_limited_area_fraction = area > 0 ? shear_limited_area / area : 0.0;

  // Leakage (docs/model.md §6): Poiseuille by the consistent reaction, Couette by its formula.
  L.leakage_outer_poiseuille = -edge_poiseuille_flux(m, fem_.row_lo());
  L.leakage_inner_poiseuille = edge_poiseuille_flux(m, fem_.row_hi());
  const bool deformed = m.elastic_ != nullptr;
  const double gl_f[3] = {0.5 - 0.5 * std::sqrt(0.6), 0.5, 0.5 + 0.5 * std::sqrt(0.6)};
  auto couette_flux = [&](double zeta, int row) {
    double sum = 0.0;
    for (std::size_t g = 0; g < edge_w_.size(); ++g) {
      double h = m.film_thickness(s, edge_sin_[g], edge_cos_[g], zeta);
      if (deformed) {
        const int i = static_cast<int>(g / 3);
        const double f = gl_f[g % 3];
        h += (1.0 - f) * delta_[fem_.node(i, row)] + f * delta_[fem_.node(i + 1, row)];
      }
      double mean_gap = std::max(h, 0.0);
      if (!m.smooth_) {
        const double H = h / m.sigma_;
        mean_gap =
            m.sigma_ * (tribology::mean_gap_ratio(H) +
                        m.variance_diff_ * tribology::shear_flow(std::max(H, 0.0), *m.coeffs_));
      }
      sum += edge_w_[g] * mean_gap;
    }
    return -0.5 * v * sum;
  };
  L.leakage_outer_couette = couette_flux(s.outer_edge, fem_.row_lo());
  L.leakage_inner_couette = couette_flux(s.inner_edge, fem_.row_hi());

  // MOFT in closed form (h linear in ζ): c − max |e| over the two edges.
  const double eo_x = s.ecc_x_at(s.outer_edge);
  const double eo_y = s.ecc_y_at(s.outer_edge);
  const double ei_x = s.ecc_x_at(s.inner_edge);
  const double ei_y = s.ecc_y_at(s.inner_edge);
  const double eo = std::hypot(eo_x, eo_y);
  const double ei = std::hypot(ei_x, ei_y);
  const bool outer = eo >= ei;
  L.moft = m.clearance_ - std::max(eo, ei);
  double theta = outer ? std::atan2(eo_x, eo_y) : std::atan2(ei_x, ei_y);
  if (theta < 0) theta += kTwoPi;
  L.moft_theta = theta;
  L.moft_zeta = outer ? s.outer_edge : s.inner_edge;
  if (deformed) {
    // The deformed film's minimum is at a node (h is P1 in δ), not in closed form.
    double h_min = 1e300;
    for (int j = fem_.row_lo(); j <= fem_.row_hi(); ++j) {
      for (int i = 0; i < fem_.n_theta(); ++i) {
        const int n = fem_.node(i, j);
        const double h = h_rigid_node_[n] + delta_[n];
        if (h < h_min) {
          h_min = h;
          L.moft_theta = theta_[static_cast<std::size_t>(i)];
          L.moft_zeta = fem_.row_y()[static_cast<std::size_t>(j)];
        }
      }
    }
    L.moft = h_min;
  }

  double pmax = -1e300;
  for (int n = 0; n < fem_.num_nodes(); ++n) {
    if (fem_.status(n) != fem::NodeStatus::kInactive) pmax = std::max(pmax, p[n]);
  }
  L.pressure_max = pmax;
  L.viscosity_max = m.viscosity_at(std::max(pmax, 0.0));
  L.gap_length = s.inner_edge - s.outer_edge;
  L.factorizations = fem_.stats().factorizations;
  L.active_set_iterations = fem_.stats().active_set_iterations;
  loads_ = L;
}

// The Poiseuille flux out of the domain through a Dirichlet edge row (docs/model.md §6; with
// μ(p) the reduced pressure's flux, the same flux: φh³/12μ ∇p = φh³/12μ0 ∇q): the
// consistent FEM reaction Σ (K p − F)_i over the row's nodes, the weak form of
// ∮ w (A∇p)·n = ∫ ∇w·A∇p + ∫ w ∇·(A∇p) with w the row's hat functions. The identity
// replaces ∇·(A∇p) by the Reynolds source ψ, which holds only in the full film: in a
// cavitated region p = p_cav and the film carries no pressure flow. The element loads of
// triangles next to the row whose interior vertices are all cavitated (or clipped) are
// therefore left out; keeping them made the flux first order wherever the cavitated zone
// reaches the edge (docs/verification.md, cavitating-edge leakage).
double FilmWorkspace::edge_poiseuille_flux(const FilmModel& m, int row) const {
  double flux = fem_.row_reaction(row);
  if (m.case_.film.cavitation == io::Cavitation::kNone) return flux;
  const bool clip_mode = m.case_.film.cavitation == io::Cavitation::kClip;
  const int nt = fem_.n_theta();
  const int band = row == fem_.row_lo() ? row : row - 1;  // the band of triangles beside it
  const auto& inputs = fem_.inputs();
  for (int t = 2 * band * nt; t < 2 * (band + 1) * nt; ++t) {
    const auto& nodes = fem_.triangle_nodes(t);
    bool cavitated = true;
    for (const int n : nodes) {
      if (n / nt == row) continue;  // an edge vertex
      cavitated = cavitated && (fem_.status(n) == fem::NodeStatus::kCavitated ||
                                (clip_mode && clipped_[static_cast<std::size_t>(n)]));
    }
    if (!cavitated) continue;
    const auto& f = inputs[static_cast<std::size_t>(t)].f;
    for (std::size_t a = 0; a < 3; ++a) {
      if (nodes[a] / nt == row) flux += f[a];
    }
  }
  return flux;
}

// Per geometry (built on the first call after a new geometry, docs/model.md §8): the
// sensitivity sources ∂f/∂(velocity k), which depend on the film thickness only, the nodal
// weights of the nine load components that are linear in the pressure, and the integrals of
// the Couette shear and the asperity pressure that make the explicit v_p terms. With μ(p)
// the Couette shear μ̂(p) S U depends on the pressure too: its derivative μ̂'(p) S U enters
// the friction weights, and the weights are rebuilt after every solve (they depend on p).
void FilmWorkspace::build_derivative_weights(const FilmModel& m) {
  const FilmState& s = last_state_;
  for (auto& d : dsource_) d.setZero();
  for (auto& g : load_weight_) g.setZero();
  shear_vx_moments_ = {};
  shear_vy_moments_ = {};
  contact_moments_ = {};
  const double r = m.radius_;
  const bool deformed = m.elastic_ != nullptr;
  const bool variable_mu = m.variable_viscosity_;
  const bool shear_limit = m.shear_limit_.enabled;
  const double mu_cap = FilmModel::kMaxViscosityRatio * m.viscosity_;
  TriangleField df;  // δ: its axial gradient enters the v_p wedge term
  TriangleField pf;  // μ(p): the pressure
  for_each_point(
      m,
      [&](const TriangleView& tri) {
        if (deformed) df.gather(delta_, tri);
        if (variable_mu || shear_limit) pf.gather(pressure(), tri);
      },
      [&](const TriangleView& tri, const PointView& pt) {
        const double w = tri.w;
        const double st = pt.sin_t;
        const double ct = pt.cos_t;
        const double zeta = pt.zeta;
        // ∂h/∂t = −(ė_x + ζθ̇_y) sin θ − (ė_y − ζθ̇_x) cos θ.
        const double phi_c = phi_c_q_[pt.qi];
        const double dhdy = -s.tilt_y * st + s.tilt_x * ct + (deformed ? df.dy : 0.0);
        const double dpsi[kNumVelocities] = {-phi_c * st, -phi_c * ct, phi_c * zeta * ct,
                                             -phi_c * zeta * st,
                                             (-0.5 * phi_c + 0.5 * dphis_q_[pt.qi]) * dhdy};
        const double sp = shear_p_q_[pt.qi];
        // μ̂(p)/μ0 at the point and its derivative in p (0 above the cap).
        double ratio = 1.0;
        double dratio = 0.0;
        const double pq =
            variable_mu || shear_limit ? pf.at(m.bary_[static_cast<std::size_t>(pt.q)]) : 0.0;
        if (variable_mu) {
          const double mu = m.viscosity_law_.at(pq);
          ratio = std::min(mu, mu_cap) / m.viscosity_;
          dratio = mu < mu_cap ? m.viscosity_law_.derivative(pq) / m.viscosity_ : 0.0;
        }
        const double sv = shear_v_q_[pt.qi];
        // The shear limit at the point (docs/model.md §13): the limited shear's derivatives
        // in the viscous shear and in the pressure (the identity and 0 where it is not
        // reached). The per-node weights below are those of the viscous shear, mapped by
        // them.
        tribology::LimitedShear limited;
        if (shear_limit) {
          limited =
              tribology::limit_shear(m.shear_limit_, ratio * sv * s.sliding_velocity - sp * pf.dx,
                                     -ratio * sv * s.axial_velocity - sp * pf.dy, pq);
        }
        const double* jt = limited.d_dtau;
        for (int a = 0; a < 3; ++a) {
          const auto node = static_cast<Eigen::Index>(tri.nodes[static_cast<std::size_t>(a)]);
          const double wb =
              w * m.bary_[static_cast<std::size_t>(pt.q)][static_cast<std::size_t>(a)];
          for (int k = 0; k < kNumVelocities; ++k) {
            dsource_[static_cast<std::size_t>(k)][node] -= wb * dpsi[k];
          }
          // Normal load of the pressure at the point, −p n dA, and the shear of its gradient,
          // −Φfp (h_f/2) ∇p, in the components of compute_loads().
          double gx = -w * sp * tri.grad[0][static_cast<std::size_t>(a)];
          double gy = -w * sp * tri.grad[1][static_cast<std::size_t>(a)];
          if (variable_mu) {  // τ ∋ μ̂(p) S (u, −v_p)
            gx += wb * dratio * sv * s.sliding_velocity;
            gy -= wb * dratio * sv * s.axial_velocity;
          }
          if (limited.limited) {
            const double lx = jt[0] * gx + jt[1] * gy + wb * limited.d_dp[0];
            const double ly = jt[2] * gx + jt[3] * gy + wb * limited.d_dp[1];
            gx = lx;
            gy = ly;
          }
          load_weight_[kWeightForceX][node] -= wb * st;
          load_weight_[kWeightForceY][node] -= wb * ct;
          load_weight_[kWeightMomentX][node] += wb * zeta * ct;
          load_weight_[kWeightMomentY][node] -= wb * zeta * st;
          load_weight_[kWeightFrictionX][node] += gx * ct;
          load_weight_[kWeightFrictionY][node] -= gx * st;
          load_weight_[kWeightFrictionAxial][node] += gy;
          load_weight_[kWeightFrictionMomentX][node] += gx * zeta * st + gy * r * ct;
          load_weight_[kWeightFrictionMomentY][node] += gx * zeta * ct - gy * r * st;
        }
        // The shear's explicit v_p term, ∂τ/∂v_p = (0, −μ̂ S), through the limit.
        const double ex = -jt[1] * ratio * sv;
        const double ey = -jt[3] * ratio * sv;
        const double basis[5] = {w * ct, w * st, w, w * zeta * st, w * zeta * ct};
        for (int b = 0; b < 5; ++b) {
          shear_vx_moments_[static_cast<std::size_t>(b)] += ex * basis[b];
          shear_vy_moments_[static_cast<std::size_t>(b)] += ey * basis[b];
          contact_moments_[static_cast<std::size_t>(b)] += pc_q_[pt.qi] * basis[b];
        }
      });
  derivative_geometry_ = geometry_count_;
  derivative_solve_ = solve_count_;
}

const std::array<LoadDerivative, kNumVelocities>& FilmWorkspace::velocity_derivatives(
    const FilmModel& m) {
  const FilmState& s = last_state_;
  if (derivative_geometry_ != geometry_count_ ||
      ((m.variable_viscosity_ || m.shear_limit_.enabled) && derivative_solve_ != solve_count_)) {
    build_derivative_weights(m);
  }
  const bool clip_mode = m.case_.film.cavitation == io::Cavitation::kClip;
  std::array<LoadDerivative, kNumVelocities> d{};
  for (int k = 0; k < kNumVelocities; ++k) {
    auto& dp = dpressure_[static_cast<std::size_t>(k)];
    fem_.solve_sensitivity(dsource_[static_cast<std::size_t>(k)], dp);
    if (m.variable_viscosity_) dp.array() *= q_slope_.array();  // dp = P'(q) dq
    if (clip_mode) {
      for (int n = 0; n < fem_.num_nodes(); ++n) {
        if (clipped_[static_cast<std::size_t>(n)]) dp[n] = 0.0;
      }
    }
    LoadDerivative& dk = d[static_cast<std::size_t>(k)];
    dk.force_x = load_weight_[kWeightForceX].dot(dp);
    dk.force_y = load_weight_[kWeightForceY].dot(dp);
    dk.moment_x = load_weight_[kWeightMomentX].dot(dp);
    dk.moment_y = load_weight_[kWeightMomentY].dot(dp);
    dk.friction_force_x = load_weight_[kWeightFrictionX].dot(dp);
    dk.friction_force_y = load_weight_[kWeightFrictionY].dot(dp);
    dk.friction_force_axial = load_weight_[kWeightFrictionAxial].dot(dp);
    dk.friction_moment_x = load_weight_[kWeightFrictionMomentX].dot(dp);
    dk.friction_moment_y = load_weight_[kWeightFrictionMomentY].dot(dp);
  }
  // v_p also enters the shear explicitly: τ_y ∋ −μ v_p (Φf − φfs)/h_c, and with vector
  // contact friction the direction (u, −v_p)/|·| of μ_f p_c (docs/model.md §7).
  const double u = s.sliding_velocity;
  const double v = s.axial_velocity;
  const double speed = std::hypot(u, v);
  double ax = 0.0;  // ∂(contact shear x)/∂v_p per unit p_c
  double ay = 0.0;  // ∂(contact shear y)/∂v_p per unit p_c
  if (m.case_.surfaces.contact_friction == io::ContactFriction::kVector && speed > 0) {
    const double inv3 = 1.0 / (speed * speed * speed);
    ax = m.case_.surfaces.friction_coefficient * (-u * v * inv3);
    ay = m.case_.surfaces.friction_coefficient * (-u * u * inv3);
  }
  // ∫ ∂τ/∂v_p (explicit) × {cos θ, sin θ, 1, ζ sin θ, ζ cos θ}: without a shear limit
  // (0, −μ̂(Φf − φfs)/h_c) at every point.
  const auto& vx = shear_vx_moments_;
  const auto& vy = shear_vy_moments_;
  const auto& cm = contact_moments_;  // ∫ p_c × the same
  // Per point: sx ∋ ex + ax p_c, sy ∋ ey + ay p_c.
  LoadDerivative& da = d[kAxialVelocity];
  da.friction_force_x += vx[0] + ax * cm[0];
  da.friction_force_y -= vx[1] + ax * cm[1];
  da.friction_force_axial += vy[2] + ay * cm[2];
  da.friction_moment_x += vx[3] + ax * cm[3] + m.radius_ * (vy[0] + ay * cm[0]);
  da.friction_moment_y += vx[4] + ax * cm[4] - m.radius_ * (vy[1] + ay * cm[1]);
  derivatives_ = d;
  return derivatives_;
}

FilmFields FilmWorkspace::fields(const FilmModel& m) const {
  FilmFields f;
  const int nt = fem_.n_theta();
  f.n_theta = nt;
  f.n_rows = fem_.row_hi() - fem_.row_lo() + 1;
  f.theta.assign(theta_.begin(), theta_.end() - 1);
  for (int j = fem_.row_lo(); j <= fem_.row_hi(); ++j) {
    f.zeta.push_back(fem_.row_y()[static_cast<std::size_t>(j)]);
  }
  const bool clip_mode = m.case_.film.cavitation == io::Cavitation::kClip;
  for (int j = fem_.row_lo(); j <= fem_.row_hi(); ++j) {
    const double zeta = fem_.row_y()[static_cast<std::size_t>(j)];
    for (int i = 0; i < nt; ++i) {
      const int n = fem_.node(i, j);
      const double theta = theta_[static_cast<std::size_t>(i)];
      double h = m.film_thickness(last_state_, std::sin(theta), std::cos(theta), zeta);
      const bool deformed = m.elastic_ != nullptr;
      if (deformed) h += delta_[n];
      f.h.push_back(h);
      f.delta_bore.push_back(deformed ? response_bore_[n] : 0.0);
      f.delta_piston.push_back(deformed ? response_piston_[n] : 0.0);
      f.p.push_back(pressure()[n]);
      f.p_contact.push_back(tribology::asperity_pressure(
          h, m.sigma_, m.case_.surfaces.contact_modulus, m.case_.surfaces.f52));
      const bool cav = fem_.status(n) == fem::NodeStatus::kCavitated ||
                       (clip_mode && clipped_[static_cast<std::size_t>(n)]);
      f.cavitated.push_back(cav ? 1.0 : 0.0);
    }
  }
  return f;
}

const FilmLoads& solve(const FilmModel& model, FilmWorkspace& workspace, const FilmState& state) {
  workspace.check_model(model);
  return workspace.solve(model, state);
}

const std::array<LoadDerivative, kNumVelocities>& velocity_derivatives(const FilmModel& model,
                                                                       FilmWorkspace& workspace) {
  workspace.check_model(model);
  return workspace.velocity_derivatives(model);
}

FilmFields fields(const FilmModel& model, const FilmWorkspace& workspace) {
  workspace.check_model(model);
  return workspace.fields(model);
}

}  // namespace pg::film
