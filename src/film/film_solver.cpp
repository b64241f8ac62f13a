#include "film/film_solver.hpp"

#include <algorithm>
#include <cmath>
#include <complex>
#include <numbers>

#include <fmt/format.h>

#include "core/error.hpp"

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
  for (const int h : m.expected_band_heights()) fem_.prepare_band(h);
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
  fem_.set_band(lo, hi, s.case_pressure, s.chamber_pressure);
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
void FilmWorkspace::assemble_inputs(const FilmModel& m, const FilmState& s, bool same_geometry) {
  const double u = s.sliding_velocity;
  const double v = s.axial_velocity;
  const double inv12mu = 1.0 / (12.0 * m.viscosity_);
  auto& inputs = fem_.inputs();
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
      },
      [&](const TriangleView& tri, const PointView& pt) {
        fem::TriangleInput& in = inputs[static_cast<std::size_t>(tri.t)];
        const double st = pt.sin_t;
        const double ct = pt.cos_t;
        const double zeta = pt.zeta;
        const double ex = s.ecc_x_at(zeta);
        const double ey = s.ecc_y_at(zeta);
        const double dhdt = -s.ecc_x_rate_at(zeta) * st - s.ecc_y_rate_at(zeta) * ct;
        const double dhdx = (-ex * ct + ey * st) / m.radius_;
        const double dhdy = -s.tilt_y * st + s.tilt_x * ct;
        if (!same_geometry) {
          const double h = m.film_thickness(s, st, ct, zeta);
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
          if (!m.smooth_) {
            const double H = hf / m.sigma_;
            const tribology::Factors fac = m.factors_.at(H);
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
          phi_c_q_[pt.qi] = phi_c;
          dphis_q_[pt.qi] = dphis;
          shear_p_q_[pt.qi] = fp * 0.5 * hf;                       // Φfp h_f / 2
          shear_v_q_[pt.qi] = m.viscosity_ * couette / h_couette;  // μ (Φf − φfs)/h_c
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
      });
}

const FilmLoads& FilmWorkspace::solve(const FilmModel& m, const FilmState& s) {
  ++solve_count_;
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
  const double p_cav = m.case_.film.cavitation_pressure;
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
  last_state_ = s;
  compute_loads(m, s, same_geometry);
  geometry_valid_ = true;
  return loads_;
}

// docs/model.md §6.
void FilmWorkspace::compute_loads(const FilmModel& m, const FilmState& s, bool same_geometry) {
  FilmLoads L;
  const auto& p = fem_.pressure();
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
  TriangleField pf;
  auto on_triangle = [&](const TriangleView& tri) {
    pf.gather(p, tri);
    for (int a = 0; a < 3; ++a) {
      const int node = tri.nodes[static_cast<std::size_t>(a)];
      if (fem_.status(node) == fem::NodeStatus::kCavitated ||
          (clip_mode && clipped_[static_cast<std::size_t>(node)])) {
        cavitated_area += tri.w;  // lumped: a third of the triangle per vertex
      }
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
    const double tau_x = shear_v_q_[pt.qi] * u - shear_p_q_[pt.qi] * dpdx;
    const double tau_y = -shear_v_q_[pt.qi] * v - shear_p_q_[pt.qi] * dpdy;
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

  // Leakage (docs/model.md §6): Poiseuille by the consistent reaction, Couette by its formula.
  L.leakage_outer_poiseuille = -edge_poiseuille_flux(m, fem_.row_lo());
  L.leakage_inner_poiseuille = edge_poiseuille_flux(m, fem_.row_hi());
  auto couette_flux = [&](double zeta) {
    double sum = 0.0;
    for (std::size_t g = 0; g < edge_w_.size(); ++g) {
      const double h = m.film_thickness(s, edge_sin_[g], edge_cos_[g], zeta);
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
  L.leakage_outer_couette = couette_flux(s.outer_edge);
  L.leakage_inner_couette = couette_flux(s.inner_edge);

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

  double pmax = -1e300;
  for (int n = 0; n < fem_.num_nodes(); ++n) {
    if (fem_.status(n) != fem::NodeStatus::kInactive) pmax = std::max(pmax, p[n]);
  }
  L.pressure_max = pmax;
  L.gap_length = s.inner_edge - s.outer_edge;
  L.factorizations = fem_.stats().factorizations;
  L.active_set_iterations = fem_.stats().active_set_iterations;
  loads_ = L;
}

// The Poiseuille flux out of the domain through a Dirichlet edge row (docs/model.md §6): the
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
// the Couette shear and the asperity pressure that make the explicit v_p terms.
void FilmWorkspace::build_derivative_weights(const FilmModel& m) {
  const FilmState& s = last_state_;
  for (auto& d : dsource_) d.setZero();
  for (auto& g : load_weight_) g.setZero();
  shear_v_moments_ = {};
  contact_moments_ = {};
  const double r = m.radius_;
  for_each_point(
      m, [](const TriangleView&) {},
      [&](const TriangleView& tri, const PointView& pt) {
        const double w = tri.w;
        const double st = pt.sin_t;
        const double ct = pt.cos_t;
        const double zeta = pt.zeta;
        // ∂h/∂t = −(ė_x + ζθ̇_y) sin θ − (ė_y − ζθ̇_x) cos θ.
        const double phi_c = phi_c_q_[pt.qi];
        const double dhdy = -s.tilt_y * st + s.tilt_x * ct;
        const double dpsi[kNumVelocities] = {-phi_c * st, -phi_c * ct, phi_c * zeta * ct,
                                             -phi_c * zeta * st,
                                             (-0.5 * phi_c + 0.5 * dphis_q_[pt.qi]) * dhdy};
        const double sp = shear_p_q_[pt.qi];
        for (int a = 0; a < 3; ++a) {
          const auto node = static_cast<Eigen::Index>(tri.nodes[static_cast<std::size_t>(a)]);
          const double wb =
              w * m.bary_[static_cast<std::size_t>(pt.q)][static_cast<std::size_t>(a)];
          for (int k = 0; k < kNumVelocities; ++k) {
            dsource_[static_cast<std::size_t>(k)][node] -= wb * dpsi[k];
          }
          // Normal load of the pressure at the point, −p n dA, and the shear of its gradient,
          // −Φfp (h_f/2) ∇p, in the components of compute_loads().
          const double gx = -w * sp * tri.grad[0][static_cast<std::size_t>(a)];
          const double gy = -w * sp * tri.grad[1][static_cast<std::size_t>(a)];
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
        const double basis[5] = {w * ct, w * st, w, w * zeta * st, w * zeta * ct};
        for (int b = 0; b < 5; ++b) {
          shear_v_moments_[static_cast<std::size_t>(b)] += shear_v_q_[pt.qi] * basis[b];
          contact_moments_[static_cast<std::size_t>(b)] += pc_q_[pt.qi] * basis[b];
        }
      });
  derivative_geometry_ = geometry_count_;
}

const std::array<LoadDerivative, kNumVelocities>& FilmWorkspace::velocity_derivatives(
    const FilmModel& m) {
  const FilmState& s = last_state_;
  if (derivative_geometry_ != geometry_count_) build_derivative_weights(m);
  const bool clip_mode = m.case_.film.cavitation == io::Cavitation::kClip;
  std::array<LoadDerivative, kNumVelocities> d{};
  for (int k = 0; k < kNumVelocities; ++k) {
    auto& dp = dpressure_[static_cast<std::size_t>(k)];
    fem_.solve_sensitivity(dsource_[static_cast<std::size_t>(k)], dp);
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
  const auto& sv = shear_v_moments_;  // ∫ μ(Φf − φfs)/h_c × {cos θ, sin θ, 1, ζ sin θ, ζ cos θ}
  const auto& cm = contact_moments_;  // ∫ p_c × the same
  // Per point: sx ∋ ax p_c, sy ∋ −shear_v + ay p_c.
  LoadDerivative& da = d[kAxialVelocity];
  da.friction_force_x += ax * cm[0];
  da.friction_force_y -= ax * cm[1];
  da.friction_force_axial += -sv[2] + ay * cm[2];
  da.friction_moment_x += ax * cm[3] + m.radius_ * (-sv[0] + ay * cm[0]);
  da.friction_moment_y += ax * cm[4] - m.radius_ * (-sv[1] + ay * cm[1]);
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
      const double h = m.film_thickness(last_state_, std::sin(theta), std::cos(theta), zeta);
      f.h.push_back(h);
      f.p.push_back(fem_.pressure()[n]);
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
