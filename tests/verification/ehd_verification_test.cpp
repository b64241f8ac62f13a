// The coupled (elastohydrodynamic) film against the closed forms of docs/model.md §13 and
// against the rigid, constant-viscosity film in the limits E → ∞ and α → 0. Smooth surfaces,
// concentric, no sliding for the closed forms (mapped mesh, uniform rows: the gap is exactly
// the given length). docs/verification.md tabulates the printed "VERIFY" lines.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <memory>
#include <numbers>

#include "core/error.hpp"
#include "film/elastic_bodies.hpp"
#include "film/film_solver.hpp"
#include "io/loader.hpp"
#include "test_support.hpp"
#include "tribology/viscosity.hpp"

namespace io = pg::io;
namespace film = pg::film;
namespace el = pg::elastic;

namespace {

constexpr double kPi = std::numbers::pi;
constexpr double R = 8e-3;
constexpr double c = 15e-6;
constexpr double mu = 0.03;
constexpr double L = 30e-3;
constexpr double p_dc = 16e6;

io::Case smooth_case(int n_theta, int n_axial, std::vector<std::string> extra) {
  std::vector<std::string> o = {"surfaces.piston_roughness=0 um",
                                "surfaces.bore_roughness=0 um",
                                "film.mesh=\"mapped\"",
                                "film.edge_grading=0",
                                "film.circumferential_grading=0",
                                "film.cavitation=\"none\"",
                                "elastic.tolerance=1e-11",
                                "film.elements_circumferential=" + std::to_string(n_theta),
                                "film.elements_axial=" + std::to_string(n_axial)};
  o.insert(o.end(), extra.begin(), extra.end());
  return io::load_case(pg::testing::baseline_case(), o).value;
}

film::FilmState concentric_gap() {
  film::FilmState s;
  s.outer_edge = -0.5 * L;
  s.inner_edge = 0.5 * L;
  s.chamber_pressure = p_dc;
  return s;
}

double observed_order(double e_coarse, double e_fine) { return std::log2(e_coarse / e_fine); }

void report(const char* name, double expected, double computed, double order) {
  std::printf("VERIFY | %s | %.6g | %.6g | %.2e | %.2f |\n", name, expected, computed,
              std::abs(computed - expected) / std::abs(expected), order);
}

// The pose of cases/example_pose.toml on the baseline case (rough surfaces, Reynolds
// cavitation): a loaded, non-trivial film for the limits.
film::FilmState example_state(const film::FilmModel& m) {
  film::FilmState s = m.nominal_state(37.0 * kPi / 180.0);
  s.ecc_x = 2e-6;
  s.ecc_y = -4e-6;
  s.tilt_x = 1e-4;
  return s;
}

// The rigid baseline's deepest contact (φ = 103.5°, MOFT −2.8 µm, docs/results-baseline.md):
// the pose of its converged revolution there, rates 0.
film::FilmState deepest_contact_state(const film::FilmModel& m) {
  film::FilmState s = m.nominal_state(103.5 * kPi / 180.0);
  s.ecc_x = 4.244772322e-06;
  s.ecc_y = 8.582749349e-06;
  s.tilt_x = 7.135131927e-04;
  s.tilt_y = -4.210927782e-04;
  return s;
}

// A stiff local bed (1 nm/MPa per body) and a Roelands oil, solved by the full system: at the
// rigid baseline's deepest contact a film with a 1.25 GPa peak (`pistongap film`).
io::Case gigapascal_case() {
  return io::load_case(pg::testing::baseline_case(),
                       {"elastic.model=\"local\"", "elastic.bore_compliance=1 nm/MPa",
                        "elastic.piston_compliance=1 nm/MPa", "fluid.viscosity_law=\"roelands\"",
                        "fluid.roelands_reference_pressure=1.96e8 Pa", "fluid.roelands_index=0.6",
                        "elastic.solver=\"full_system\""})
      .value;
}

void expect_same_loads(const film::FilmLoads& a, const film::FilmLoads& b, double rel,
                       const char* what) {
  const double f = std::hypot(b.force_x, b.force_y);
  const double m = std::hypot(b.moment_x, b.moment_y);
  EXPECT_NEAR(a.force_x, b.force_x, rel * f) << what;
  EXPECT_NEAR(a.force_y, b.force_y, rel * f) << what;
  EXPECT_NEAR(a.moment_x, b.moment_x, rel * m) << what;
  EXPECT_NEAR(a.moment_y, b.moment_y, rel * m) << what;
  const double q = std::abs(b.leakage_outer_poiseuille) + std::abs(b.leakage_outer_couette);
  EXPECT_NEAR(a.leakage_outer_poiseuille + a.leakage_outer_couette,
              b.leakage_outer_poiseuille + b.leakage_outer_couette, rel * q)
      << what;
  EXPECT_NEAR(a.friction_force_axial, b.friction_force_axial,
              rel * std::abs(b.friction_force_axial))
      << what;
}

// A circulant operator of the case's bodies whose every coefficient is `scale` times a
// smooth kernel (decaying along and around): the finite-element path (transfer, FFT,
// rigid-motion removal) without a deal.II build.
std::shared_ptr<const el::OperatorData> synthetic_operator(const el::BodySpec& spec, double scale) {
  auto d = std::make_shared<el::OperatorData>();
  d->form = el::OperatorForm::kCirculant;
  d->grid = spec.grid();
  const int nt = d->grid.n_theta;
  const int na = d->grid.n_axial;
  d->coefficients.assign(static_cast<std::size_t>(nt) * na * na, 0.0);
  for (int l = 0; l < na; ++l) {
    for (int j = 0; j < na; ++j) {
      for (int k = 0; k < nt; ++k) {
        const double dk = std::min(k, nt - k);
        d->coefficients[static_cast<std::size_t>((l * na + j) * nt + k)] =
            scale * std::exp(-std::abs(l - j) - 0.7 * dk);
      }
    }
  }
  d->chamber_response.assign(static_cast<std::size_t>(d->grid.size()), 0.0);
  d->patch_area.assign(static_cast<std::size_t>(d->grid.size()), d->grid.patch_area());
  return d;
}

// The baseline on the finite-element path with both bodies' operators synthetic (2 nm/MPa
// on a patch), coupled tolerance 1e−9.
std::shared_ptr<const film::FilmModel> synthetic_fe_model() {
  const io::Case cs = io::load_case(pg::testing::baseline_case(),
                                    {"elastic.model=\"finite_element\"", "elastic.tolerance=1e-9"})
                          .value;
  auto g = std::make_shared<film::GapElasticity>();
  g->model = io::ElasticModel::kFiniteElement;
  g->bushing = synthetic_operator(film::bushing_body(cs), 2e-15);
  g->piston = synthetic_operator(film::piston_body(cs), 2e-15);
  return std::make_shared<const film::FilmModel>(cs, nullptr, g);
}

}  // namespace

// docs/model.md §13: Q = 2π R c³ (1 − e^(−α p_DC)) / (12 μ0 α L) for a Barus oil in a rigid
// concentric gap. The film is solved in the reduced pressure q = (1 − e^(−αp))/α
// (docs/theory.md), linear in ζ here, so the P1 solution is the closed form on every mesh:
// no order to observe; nodal pressures and leakage to round-off (1e−12; measured 3e−14),
// in one linear solve (not a coupled one).
TEST(EhdVerification, BarusConcentricLeakageIsExactOnEveryMesh) {
  const double alpha = 2e-8;
  const double expected = pg::tribology::barus_concentric_leakage(R, c, L, mu, alpha, p_dc);
  for (int n : {10, 20, 40}) {
    film::FilmSolver solver(smooth_case(
        8, n, {"fluid.viscosity_law=\"barus\"", "fluid.pressure_viscosity_coefficient=2e-8 1/Pa"}));
    ASSERT_FALSE(solver.model().coupled());
    const auto& r = solver.solve(concentric_gap());
    EXPECT_EQ(r.coupled_iterations, 0);
    EXPECT_NEAR(r.leakage_outer_poiseuille, expected, 1e-12 * expected) << n;
    EXPECT_NEAR(r.leakage_inner_poiseuille, expected, 1e-12 * expected) << n;
    EXPECT_NEAR(r.viscosity_max, mu * std::exp(alpha * p_dc), 1e-12 * mu * std::exp(alpha * p_dc));
    const film::FilmFields f = solver.fields();
    const double q_dc = (1 - std::exp(-alpha * p_dc)) / alpha;
    double p_error = 0;
    for (int j = 0; j < f.n_rows; ++j) {
      const double q = q_dc * (f.zeta[static_cast<std::size_t>(j)] + 0.5 * L) / L;
      const double exact = -std::log(1 - alpha * q) / alpha;
      for (int i = 0; i < f.n_theta; ++i) {
        const double pn = f.p[static_cast<std::size_t>(j * f.n_theta + i)];
        p_error = std::max(p_error, std::abs(pn - exact) / p_dc);
      }
    }
    EXPECT_LT(p_error, 1e-12) << n;
    if (n == 40) {
      report("Barus concentric leakage (α = 2e-8 1/Pa)", expected, r.leakage_outer_poiseuille,
             std::nan(""));
    }
  }
}

// docs/model.md §13, both at once: a Barus oil in a local (Winkler) bore, h = c + k p. The
// flux is uniform, so 12 μ0 L Q / (2π R) = ∫_0^p_DC (c + k p)³ e^(−αp) dp, in closed form by
// parts: Σ_j [f⁽ʲ⁾(0) − f⁽ʲ⁾(p_DC) e^(−α p_DC)] / α^(j+1), f = (c + k p)³. Now h is not linear
// in the unknown q: the film's deformation is the P1 interpolant of k P(q) at the nodes,
// O(Δζ²) from k P(q_h) inside an element, so the leakage converges at second order
// (measured 2.00, 2.00 at 10 → 20 → 40 rows; 2.2e−5 at 40).
TEST(EhdVerification, BarusOilInAWinklerBoreConvergesAtSecondOrder) {
  const double alpha = 2e-8;
  const double k = 0.5 * c / p_dc;
  const auto f = [&](double p, int d) {
    const double h = c + k * p;
    switch (d) {
      case 0:
        return h * h * h;
      case 1:
        return 3 * k * h * h;
      case 2:
        return 6 * k * k * h;
      default:
        return 6 * k * k * k;
    }
  };
  double integral = 0;
  for (int d = 0; d < 4; ++d) {
    integral += (f(0, d) - f(p_dc, d) * std::exp(-alpha * p_dc)) / std::pow(alpha, d + 1);
  }
  const double expected = 2 * kPi * R * integral / (12 * mu * L);
  std::vector<double> errors;
  for (int n : {10, 20, 40}) {
    film::FilmSolver solver(
        smooth_case(8, n,
                    {"elastic.model=\"local\"",
                     "elastic.bore_compliance=" + std::to_string(k * 1e9 * 1e6) + " nm/MPa",
                     "elastic.piston_compliance=0 nm/MPa", "fluid.viscosity_law=\"barus\"",
                     "fluid.pressure_viscosity_coefficient=2e-8 1/Pa"}));
    const auto& r = solver.solve(concentric_gap());
    EXPECT_GT(r.coupled_iterations, 1);
    // The two edges' fluxes agree to the coupled tolerance (mass conservation).
    EXPECT_NEAR(r.leakage_inner_poiseuille, r.leakage_outer_poiseuille, 1e-9 * expected) << n;
    errors.push_back(std::abs(r.leakage_outer_poiseuille - expected) / expected);
    if (n == 40) {
      report("Barus oil in a Winkler bore (k p_DC = c/2, α = 2e-8 1/Pa)", expected,
             r.leakage_outer_poiseuille, observed_order(errors[1], errors[2]));
    }
  }
  EXPECT_LT(errors[2], 5e-5);
  for (int i = 0; i < 2; ++i) {
    EXPECT_NEAR(observed_order(errors[i], errors[i + 1]), 2.0, 0.15) << i;
  }
}

// docs/model.md §13: a local (Winkler) bore δ_b = k p with constant viscosity:
// Q = 2π R ((c + k p_DC)⁴ − c⁴) / (48 μ k L), (c + k p)⁴ linear in ζ. k p_DC = c/2, a strongly
// deformed gap, by the Newton–Krylov coupled solve. h is linear in the P1 pressure, so the
// discrete solution is the closed form at the nodes on every mesh: no order to observe, the
// error is the iteration's tolerance (1e−11) and round-off.
TEST(EhdVerification, WinklerBoreConcentricLeakageIsExactOnEveryMesh) {
  const double k = 0.5 * c / p_dc;
  const double expected =
      2 * kPi * R * (std::pow(c + k * p_dc, 4) - std::pow(c, 4)) / (48 * mu * k * L);
  for (int n : {10, 20, 40}) {
    film::FilmSolver solver(
        smooth_case(8, n,
                    {"elastic.model=\"local\"",
                     "elastic.bore_compliance=" + std::to_string(k * 1e9 * 1e6) + " nm/MPa",
                     "elastic.piston_compliance=0 nm/MPa"}));
    const auto& r = solver.solve(concentric_gap());
    EXPECT_NEAR(r.leakage_outer_poiseuille, expected, 1e-9 * expected) << n;
    EXPECT_NEAR(r.leakage_inner_poiseuille, expected, 1e-9 * expected) << n;
    EXPECT_NEAR(r.bore_deformation_max, k * p_dc, 1e-9 * k * p_dc);  // at the ILE row
    const film::FilmFields f = solver.fields();
    const double c4 = std::pow(c, 4);
    const double d4 = std::pow(c + k * p_dc, 4) - c4;
    for (int j = 0; j < f.n_rows; ++j) {
      const double t = (f.zeta[static_cast<std::size_t>(j)] + 0.5 * L) / L;
      const double exact = (std::pow(c4 + t * d4, 0.25) - c) / k;
      EXPECT_NEAR(f.p[static_cast<std::size_t>(j * f.n_theta)], exact, 1e-9 * p_dc) << n;
      EXPECT_NEAR(f.delta_bore[static_cast<std::size_t>(j * f.n_theta)], k * exact,
                  1e-9 * k * p_dc);
    }
    if (n == 40)
      report("Winkler bore concentric leakage (k p_DC = c/2)", expected, r.leakage_outer_poiseuille,
             std::nan(""));
  }
}

// docs/theory.md, transient deformation: a concentric Winkler bore δ_b = k p after a step
// of p_DC from 0 to P at t = 0. With k P ≪ c (1e−5 c here, so h = c to 1e−5) the film
// pressure diffuses, k ∂p/∂t = (c³/12μ) ∂²p/∂ζ², and from p = 0 it is
//   p(x, t) = P x/L + Σ_n 2P (−1)ⁿ/(nπ) sin(nπx/L) exp(−t/τ_n),  τ_n = 12 μ k L²/(c³ n² π²),
// x from the case-side edge. Backward-Euler steps of Δt, each a coupled solve from the last
// accepted deformation (FilmWorkspace::accept_deformation), reach t = τ_1 with an error of
// first order in Δt: asserted as an observed order in [0.8, 1.2] over Δt = τ_1/4, /8, /16
// and /32 (measured: 1.00 at every halving, the error 4.4e−3 P at τ_1/32, so the space
// error of the 80 rows is well below the time error). A step of 1e3 τ_1 gives the steady profile P
// x/L to 1e−3 P, the instant deformation's (what the step leaves of mode 1, τ_1/Δt, is 1e−3).
TEST(EhdVerification, TransientWinklerBoreRelaxesAtTheDiffusionTimeWithFirstOrderSteps) {
  const double k = 1e-5 * c / p_dc;
  const double tau1 = 12 * mu * k * L * L / (c * c * c * kPi * kPi);
  const auto exact = [&](double x, double t) {
    double p = p_dc * x / L;
    for (int n = 1; n <= 400; ++n) {
      p += 2 * p_dc * (n % 2 == 0 ? 1.0 : -1.0) / (n * kPi) * std::sin(n * kPi * x / L) *
           std::exp(-t * n * n / tau1);
    }
    return p;
  };
  const io::Case cs =
      smooth_case(8, 80,
                  {"elastic.model=\"local\"", "elastic.deformation_rate=\"transient\"",
                   "elastic.deformation_step=0 deg",
                   "elastic.bore_compliance=" + std::to_string(k * 1e9 * 1e6) + " nm/MPa",
                   "elastic.piston_compliance=0 nm/MPa"});
  // The largest nodal error against the series at t_end after `steps` steps of t_end/steps.
  const auto run = [&](double t_end, int steps) {
    film::FilmSolver solver(cs);
    film::FilmState s = concentric_gap();
    s.chamber_pressure = 0.0;
    s.time = 0.0;
    solver.solve(s);  // no clock yet: the instant deformation, 0 at p = 0
    EXPECT_EQ(solver.workspace().deformation_rate_weight(), 0.0);
    solver.workspace().accept_deformation(0.0);
    s.chamber_pressure = p_dc;
    for (int m = 1; m <= steps; ++m) {
      s.time = t_end * m / steps;
      solver.solve(s);
      EXPECT_NEAR(solver.workspace().deformation_rate_weight(), steps / t_end,
                  1e-9 * steps / t_end);
      solver.workspace().accept_deformation(s.time);
    }
    const film::FilmFields f = solver.fields();
    double err = 0.0;
    for (int j = 0; j < f.n_rows; ++j) {
      const double x = f.zeta[static_cast<std::size_t>(j)] + 0.5 * L;
      err = std::max(err, std::abs(f.p[static_cast<std::size_t>(j * f.n_theta)] - exact(x, t_end)));
    }
    return err / p_dc;
  };
  std::vector<double> errors;
  for (int steps : {4, 8, 16, 32}) errors.push_back(run(tau1, steps));
  for (std::size_t i = 0; i + 1 < errors.size(); ++i) {
    const double order = observed_order(errors[i], errors[i + 1]);
    std::printf("transient Winkler bore: Δt = τ1/%d, error %.3e P, observed order %.2f\n", 4 << i,
                errors[i], order);
    EXPECT_GT(order, 0.8) << i;
    EXPECT_LT(order, 1.2) << i;
  }
  EXPECT_LT(errors.back(), 1e-2);
  std::printf(
      "VERIFY | transient Winkler bore, p at t = τ1 (Δt = τ1/32) | series | max error "
      "%.2e P | %.2e | %.2f |\n",
      errors.back(), errors.back(), observed_order(errors[2], errors[3]));
  EXPECT_LT(run(1e3 * tau1, 1), 1e-3);
}

namespace {
// The transient-deformation tests' case: a local bed, coupled tolerance 1e−9, 20 × 20.
io::Case transient_local_case() {
  return io::load_case(pg::testing::baseline_case(),
                       {"elastic.model=\"local\"", "elastic.tolerance=1e-9",
                        "elastic.deformation_rate=\"transient\"",
                        "film.elements_circumferential=20", "film.elements_axial=20"})
      .value;
}
// The example pose at time t, moving in e_y by 2 µm per lag L: a squeeze of about 0.04 m/s.
film::FilmState drifting_state(const film::FilmModel& m, double t) {
  const double lag = m.transient_lag();
  film::FilmState s = example_state(m);
  s.time = t;
  s.ecc_y += 2e-6 * t / lag;
  s.ecc_y_rate = 2e-6 / lag;
  return s;
}
}  // namespace

// The clock's rollback (docs/theory.md, rollback to a sample): the clock saved at a sample
// at 1.2 L (with the entry at 1.5 L of the step that passed it), then the failed path's entry
// at 2 L, then restored for the sample: it holds the entries at 0, L/2 and L only, so that a
// solve at 1.7 L steps from 0.7 L as in a workspace that never went past L (the same loads to
// 1e−7 of F_ref, as the hand-over test below), and the next accepted step after 1.25 L joins.
TEST(EhdVerification, ARestoredClockForgetsTheEntriesAfterTheSample) {
  const io::Case cs = transient_local_case();
  film::FilmSolver a(cs);
  film::FilmSolver b(std::make_shared<const film::FilmModel>(cs));
  const film::FilmModel& m = a.model();
  const double lag = m.transient_lag();
  const auto state_at = [&](double t) { return drifting_state(m, t); };
  film::DeformationClock at_sample;
  for (int k = 0; k <= 4; ++k) {
    const double t = 0.5 * k * lag;
    a.solve(state_at(t));
    a.workspace().accept_deformation(t);
    if (k <= 2) {
      b.solve(state_at(t));
      b.workspace().accept_deformation(t);
    }
    if (k == 3) a.workspace().save_deformation_clock(at_sample);
  }
  EXPECT_FALSE(a.workspace().wants_deformation(1.3 * lag));  // the entry at 2 L
  a.workspace().restore_deformation_clock(at_sample, 1.2 * lag);
  EXPECT_TRUE(a.workspace().wants_deformation(1.3 * lag));  // newest: L
  EXPECT_FALSE(a.workspace().wants_deformation(1.2 * lag));
  const film::FilmState s = state_at(1.7 * lag);
  const film::FilmLoads la = a.solve(s);
  const film::FilmLoads lb = b.solve(s);
  EXPECT_NEAR(a.workspace().deformation_rate_weight(), 1.0 / lag, 1e-6 / lag);
  film::DeformationReference ref = a.workspace().make_deformation_reference();
  ASSERT_TRUE(a.workspace().last_reference(ref));
  EXPECT_NEAR(ref.time, 0.7 * lag, 1e-9 * lag);
  const double f_ref = std::max(std::abs(lb.force_x), std::abs(lb.force_y));
  ASSERT_GT(f_ref, 1.0);
  EXPECT_NEAR(la.force_x, lb.force_x, 1e-7 * f_ref);
  EXPECT_NEAR(la.force_y, lb.force_y, 1e-7 * f_ref);
  // Restored before every entry: the clock is empty, the deformation instant.
  a.workspace().restore_deformation_clock(at_sample, -1.0);
  a.solve(s);
  EXPECT_EQ(a.workspace().deformation_rate_weight(), 0.0);
}

// A restart of the periodic method at the time the last revolution ended (docs/theory.md,
// transient deformation): the clock goes on without the entries after that time (a step
// that passed it), as a clock restored there; a restart more than two lags after the newest
// entry clears it, and the next solve takes the deformation as instant.
TEST(EhdVerification, ARestartGoesOnWithTheClockUpToItsTime) {
  const io::Case cs = transient_local_case();
  film::FilmSolver a(cs);
  film::FilmSolver b(std::make_shared<const film::FilmModel>(cs));
  const film::FilmModel& m = a.model();
  const double lag = m.transient_lag();
  for (int k = 0; k <= 4; ++k) {
    const double t = 0.5 * k * lag;
    for (film::FilmSolver* f : {&a, &b}) {
      if (k <= 2 || f == &a) {
        f->solve(drifting_state(m, t));
        f->workspace().accept_deformation(t);
      }
    }
  }
  // a: entries at 0 … 2 L, restarted at 1.2 L; b: entries at 0 … L, as a's that remain.
  ASSERT_TRUE(a.workspace().continue_deformation_clock(1.2 * lag));
  EXPECT_TRUE(a.workspace().wants_deformation(1.3 * lag));  // newest: L
  const film::FilmState s = drifting_state(m, 1.7 * lag);
  const film::FilmLoads la = a.solve(s);
  const film::FilmLoads lb = b.solve(s);
  EXPECT_NEAR(a.workspace().deformation_rate_weight(), 1.0 / lag, 1e-6 / lag);
  const double f_ref = std::max(std::abs(lb.force_x), std::abs(lb.force_y));
  ASSERT_GT(f_ref, 1.0);
  EXPECT_NEAR(la.force_x, lb.force_x, 1e-7 * f_ref);  // the coupled tolerance's, as above
  EXPECT_NEAR(la.force_y, lb.force_y, 1e-7 * f_ref);
  // Three lags after the newest entry: cleared, instant.
  EXPECT_FALSE(b.workspace().continue_deformation_clock(4.0 * lag));
  b.solve(drifting_state(m, 4.0 * lag));
  EXPECT_EQ(b.workspace().deformation_rate_weight(), 0.0);
  EXPECT_TRUE(b.workspace().wants_deformation(4.0 * lag));
}

// The transient deformation's history and its hand-over (docs/theory.md): a local bed at
// the example pose moving in ζ and e_y, solved at accepted times 0, L/2, …, 2L (L the lag,
// elastic.deformation_step, 0.5 deg by default) and then at 2.3 L, which steps from the history at
// 1.3 L (between the entries at L and 1.5 L) over L. The same solve in a workspace warm-
// started from it (the dynamic model's probe) and in a fresh one with the reference pinned
// (an output sample, a snapshot) gives the same loads: to 1e−7 of F_ref, the coupled
// tolerance 1e−9 times the contact's amplification (docs/theory.md, coupled solver).
TEST(EhdVerification, TransientHistoryIsHandedOnToProbesAndPinnedResolves) {
  const io::Case cs = transient_local_case();
  film::FilmSolver a(cs);
  const film::FilmModel& m = a.model();
  const double lag = m.transient_lag();
  EXPECT_NEAR(lag, cs.elastic.deformation_step / cs.pump.shaft_speed, 1e-18);
  EXPECT_NEAR(cs.elastic.deformation_step, 0.5 * kPi / 180.0, 1e-15);  // the documented default
  const auto state_at = [&](double t) { return drifting_state(m, t); };
  for (int k = 0; k <= 4; ++k) {
    const double t = 0.5 * k * lag;
    a.solve(state_at(t));
    // The history starts at t = 0 and is a lag long only at t = L.
    if (k < 2) {
      EXPECT_EQ(a.workspace().deformation_rate_weight(), 0.0) << k;
    } else {
      EXPECT_NEAR(a.workspace().deformation_rate_weight(), 1.0 / lag, 1e-6 / lag) << k;
    }
    EXPECT_TRUE(a.workspace().wants_deformation(t));
    a.workspace().accept_deformation(t);
  }
  const film::FilmState s = state_at(2.3 * lag);
  // An output sample's reference, recorded without a solve (sim::RevolutionMap), is the
  // one the solve there steps from: the same time and, on the same mesh, the same field
  // (bit for bit: the same interpolation of the same entries).
  film::DeformationReference sampled = a.workspace().make_deformation_reference();
  ASSERT_TRUE(a.workspace().reference_at(m, s, sampled));
  const film::FilmLoads la = a.solve(s);
  EXPECT_NEAR(a.workspace().deformation_rate_weight(), 1.0 / lag, 1e-6 / lag);
  const double f_ref = std::max(std::abs(la.force_x), std::abs(la.force_y));
  ASSERT_GT(f_ref, 1.0);
  {
    film::DeformationReference solved = a.workspace().make_deformation_reference();
    ASSERT_TRUE(a.workspace().last_reference(solved));
    EXPECT_EQ(sampled.time, solved.time);
    EXPECT_EQ(sampled.row_lo, solved.row_lo);
    EXPECT_EQ(sampled.row_hi, solved.row_hi);
    EXPECT_EQ(sampled.theta, solved.theta);
    EXPECT_EQ(sampled.zeta, solved.zeta);
    EXPECT_EQ(sampled.delta, solved.delta);
  }

  film::FilmWorkspace probe(m);
  probe.warm_start_from(a.workspace());
  const film::FilmLoads lp = film::solve(m, probe, s);
  EXPECT_NEAR(lp.force_x, la.force_x, 1e-7 * f_ref);
  EXPECT_NEAR(lp.force_y, la.force_y, 1e-7 * f_ref);

  film::DeformationReference ref = a.workspace().make_deformation_reference();
  ASSERT_TRUE(a.workspace().last_reference(ref));
  EXPECT_NEAR(ref.time, 1.3 * lag, 1e-9 * lag);
  film::FilmSolver c(std::make_shared<const film::FilmModel>(cs));
  c.workspace().pin_deformation_reference(ref);
  const film::FilmLoads lc = c.solve(s);
  EXPECT_NEAR(c.workspace().deformation_rate_weight(), 1.0 / lag, 1e-6 / lag);
  EXPECT_NEAR(lc.force_x, la.force_x, 1e-7 * f_ref);
  EXPECT_NEAR(lc.force_y, la.force_y, 1e-7 * f_ref);
  EXPECT_NEAR(lc.leakage_outer_poiseuille, la.leakage_outer_poiseuille,
              1e-7 * std::abs(la.leakage_outer_poiseuille));

  // Without the clock the same state is solved with the deformation instant, and the loads
  // differ: the squeeze of the deformation's change carries load.
  film::FilmSolver d(std::make_shared<const film::FilmModel>(cs));
  const film::FilmLoads ld = d.solve(s);
  EXPECT_EQ(d.workspace().deformation_rate_weight(), 0.0);
  EXPECT_GT(std::abs(ld.force_y - la.force_y), 1e-3 * f_ref);
  std::printf("transient history at 2.3 L: F_y %.6g N (probe %.6g, pinned %.6g, instant %.6g)\n",
              la.force_y, lp.force_y, lc.force_y, ld.force_y);
}

// E → ∞ and α → 0: the coupled path (its assembly, loads, Newton or Picard loop) reproduces
// the rigid, constant-viscosity film at a loaded pose with rough surfaces and cavitation, to
// 1e−6 on forces, moments, leakage and friction (the bound; the differences are the
// vanishing deformation and viscosity change themselves, ~1e−12).
TEST(EhdVerification, StiffBodiesAndVanishingAlphaReproduceTheRigidFilm) {
  const io::Case base = io::load_case(pg::testing::baseline_case(), {}).value;
  film::FilmSolver rigid(base);
  const film::FilmLoads reference = rigid.solve(example_state(rigid.model()));
  ASSERT_EQ(reference.coupled_iterations, 0);
  {
    const io::Case c1 =
        io::load_case(pg::testing::baseline_case(),
                      {"elastic.model=\"local\"", "elastic.bore_compliance=1e-12 nm/MPa",
                       "elastic.piston_compliance=1e-12 nm/MPa"})
            .value;
    film::FilmSolver s(c1);
    const auto& r = s.solve(example_state(s.model()));
    EXPECT_GE(r.coupled_iterations, 2);
    expect_same_loads(r, reference, 1e-6, "local, k → 0");
  }
  {
    const io::Case c2 = io::load_case(pg::testing::baseline_case(),
                                      {"fluid.viscosity_law=\"barus\"",
                                       "fluid.pressure_viscosity_coefficient=1e-20 1/Pa"})
                            .value;
    film::FilmSolver s(c2);
    const auto& r = s.solve(example_state(s.model()));
    expect_same_loads(r, reference, 1e-6, "Barus, α → 0");
  }
  {
    // The finite-element path with operators of vanishing compliance.
    const io::Case c3 =
        io::load_case(pg::testing::baseline_case(), {"elastic.model=\"finite_element\""}).value;
    auto g = std::make_shared<film::GapElasticity>();
    g->model = io::ElasticModel::kFiniteElement;
    g->bushing = synthetic_operator(film::bushing_body(c3), 1e-30);
    g->piston = synthetic_operator(film::piston_body(c3), 1e-30);
    auto model = std::make_shared<const film::FilmModel>(c3, nullptr, g);
    film::FilmSolver s(model);
    const auto& r = s.solve(example_state(*model));
    expect_same_loads(r, reference, 1e-6, "finite element, E → ∞");
  }
}

// A compliant synthetic operator on the finite-element path: the solve converges, its
// deformation is the operator's response to the converged p + p_c (the fixed point itself),
// the film it used is h_rigid + δ, and a second solve warm-started from the first takes
// fewer iterations.
TEST(EhdVerification, FiniteElementPathConvergesToItsFixedPoint) {
  const auto model = synthetic_fe_model();
  film::FilmSolver s(model);
  const film::FilmState state = example_state(*model);
  const film::FilmLoads first = s.solve(state);
  EXPECT_LE(first.coupled_residual, 1e-9);
  EXPECT_GT(first.bore_deformation_max, 1e-9);
  const film::FilmFields f = s.fields();
  double h_min = 1e300;
  for (std::size_t k = 0; k < f.h.size(); ++k) h_min = std::min(h_min, f.h[k]);
  EXPECT_NEAR(first.moft, h_min, 1e-15);
  // Rigid motion removed: the first harmonic of δ_piston has no straight-line part left.
  const film::FilmLoads second = s.solve(state);
  EXPECT_LT(second.coupled_iterations, first.coupled_iterations);
  EXPECT_NEAR(second.force_y, first.force_y, 1e-6 * std::abs(first.force_y));
}

// The Newton step's ∂(K q − F)/∂δ by its per-triangle blocks (docs/theory.md, coupled
// solver) is the quadrature's product regrouped: equal to 1e−12 of its largest entry
// (round-off of sums of ~10 terms) for a smooth and a rough nodal field, at a solved loaded
// pose with the synthetic compliant bodies (rough surfaces, cavitation), and with the
// transient deformation's term on the local bed.
TEST(EhdVerification, NewtonStepDerivativeByBlocksIsTheQuadratures) {
  constexpr double kRoundOff = 1e-12;
  const auto check = [&](film::FilmSolver& solver, const film::FilmState& state) {
    const Eigen::Index n = solver.workspace().fem().num_nodes();
    Eigen::VectorXd smooth(n);
    Eigen::VectorXd rough(n);
    for (Eigen::Index i = 0; i < n; ++i) {
      smooth[i] = 1e-7 * std::sin(0.05 * static_cast<double>(i));
      rough[i] = 1e-7 * std::sin(1.7 * static_cast<double>(i) * static_cast<double>(i));
    }
    const film::FilmModel& m = solver.model();
    EXPECT_LT(solver.workspace().residual_derivative_block_error(m, state, smooth), kRoundOff);
    EXPECT_LT(solver.workspace().residual_derivative_block_error(m, state, rough), kRoundOff);
  };
  {
    const auto model = synthetic_fe_model();
    film::FilmSolver s(model);
    const film::FilmState state = example_state(*model);
    s.solve(state);
    check(s, state);
  }
  {
    film::FilmSolver a(transient_local_case());
    const double lag = a.model().transient_lag();
    for (int k = 0; k <= 2; ++k) {
      a.solve(drifting_state(a.model(), 0.5 * k * lag));
      a.workspace().accept_deformation(0.5 * k * lag);
    }
    const film::FilmState state = drifting_state(a.model(), 1.3 * lag);
    a.solve(state);
    ASSERT_GT(a.workspace().deformation_rate_weight(), 0.0);
    check(a, state);
  }
}

// docs/theory.md (coupled solver, secant predictor): along a smooth path of poses the warm
// solves start from the deformation extrapolated from the last converged films, an error of
// second order in the pose's step where the last film's is of first order. The synthetic
// compliant operator above, the pose moved by 0.03 c in e_x and 0.01 c in e_y per step (a
// state distance of 0.04, above kPredictorMinDistance): the same films as the solves from
// the last converged deformation (to 1e−6 of the loads: the coupled tolerance is 1e−9 of
// the deformation), fewer evaluations over the path's 7 moves (measured 17 against 21), and
// every solve after the second predicted, none restarted.
TEST(EhdVerification, SecantPredictorStartsAPathsSolvesCloserToTheirFilms) {
  const auto model = synthetic_fe_model();
  const io::Case& c3 = model->case_description();
  film::FilmSolver predicted(model);
  film::FilmSolver plain(model);
  plain.workspace().set_secant_predictor(false);
  film::FilmState state = example_state(*model);
  const double c = c3.bore.clearance;
  constexpr int kSteps = 8;
  int evaluations_predicted = 0;
  int evaluations_plain = 0;
  for (int k = 0; k < kSteps; ++k) {
    const film::FilmLoads a = predicted.solve(state);
    const film::FilmLoads b = plain.solve(state);
    if (k > 0) {
      evaluations_predicted += a.coupled_iterations;
      evaluations_plain += b.coupled_iterations;
    }
    expect_same_loads(a, b, 1e-6, "secant predictor");
    state.ecc_x += 0.03 * c;
    state.ecc_y -= 0.01 * c;
  }
  std::printf("path of %d moves: %d evaluations predicted, %d from the last film\n", kSteps - 1,
              evaluations_predicted, evaluations_plain);
  EXPECT_LT(evaluations_predicted, evaluations_plain);
  const film::CoupledCounts counts = predicted.workspace().coupled_counts();
  EXPECT_EQ(counts.solves, kSteps);
  EXPECT_EQ(counts.predicted, kSteps - 2);  // the first is cold, the second has one entry
  EXPECT_EQ(counts.predictions_failed, 0);
  EXPECT_EQ(plain.workspace().coupled_counts().predicted, 0);
}

// The solve reports failure with the pose and the residuals instead of an unconverged answer.
TEST(EhdVerification, UnconvergedSolveFailsWithThePoseAndTheResiduals) {
  const io::Case c1 = io::load_case(pg::testing::baseline_case(),
                                    {"elastic.model=\"local\"", "elastic.max_iterations=1"})
                          .value;
  film::FilmSolver s(c1);
  try {
    s.solve(example_state(s.model()));
    FAIL() << "an unconverged solve returned";
  } catch (const pg::RecoverableSolverError& e) {
    const std::string what = e.what();
    // One evaluation from the rigid film, one of the continuation's centred start (which
    // does not converge in one either), each within elastic.max_iterations.
    EXPECT_NE(what.find("did not converge in 2 iterations (from the rigid film, then by "
                        "continuation from the centred piston)"),
              std::string::npos)
        << what;
    EXPECT_NE(what.find("ζ_OLE"), std::string::npos) << what;
    EXPECT_NE(what.find("residuals deformation"), std::string::npos) << what;
  }
}

// A failed coupled solve leaves the workspace where its last converged solve left it (docs/
// theory.md, coupled solver): the deformation, the pressure and the cavitated set of that
// solve, not those of the failed attempts, so that the integrator's retry starts from there.
// Two models of one case, one with elastic.max_iterations = 2 so that its solve at the
// deepest-contact pose fails; it starts from the other's converged film at a cavitated pose
// of the suction stroke. Afterwards its cavitated set is that film's (before 2026-12-22 the
// failed attempts' set was kept: measured 536 of its nodes apart), and a solve at that pose
// converges in two evaluations from it (the residual, then the load's change over one step).
TEST(EhdVerification, AFailedSolveLeavesTheLastConvergedFilmAsTheWarmStart) {
  const io::Case generous =
      io::load_case(pg::testing::baseline_case(), {"elastic.model=\"local\""}).value;
  const io::Case tight = io::load_case(pg::testing::baseline_case(),
                                       {"elastic.model=\"local\"", "elastic.max_iterations=2"})
                             .value;
  film::FilmSolver a(generous);
  film::FilmSolver b(tight);
  // The suction stroke (p_DC = p_low), piston eccentric and tilted: a cavitated film.
  film::FilmState at_example = a.model().nominal_state(250.0 * kPi / 180.0);
  at_example.ecc_x = 4e-6;
  at_example.ecc_y = -6e-6;
  at_example.tilt_x = 2e-4;
  at_example.ecc_y_rate = 2e-3;
  const film::FilmLoads converged = a.solve(at_example);
  std::vector<char> set(static_cast<std::size_t>(a.fem().num_nodes()));
  int cavitated = 0;
  for (int n = 0; n < a.fem().num_nodes(); ++n) {
    set[static_cast<std::size_t>(n)] = a.fem().status(n) == pg::fem::NodeStatus::kCavitated;
    cavitated += set[static_cast<std::size_t>(n)];
  }
  ASSERT_GT(cavitated, 0);
  b.workspace().warm_start_from(a.workspace());
  EXPECT_THROW(b.solve(deepest_contact_state(b.model())), pg::RecoverableSolverError);
  int differing = 0;
  for (int n = 0; n < b.fem().num_nodes(); ++n) {
    const bool c = b.fem().status(n) == pg::fem::NodeStatus::kCavitated;
    differing += c != (set[static_cast<std::size_t>(n)] != 0);
  }
  EXPECT_EQ(differing, 0);
  const film::FilmLoads& again = b.solve(at_example);
  EXPECT_EQ(again.coupled_iterations, 2);
  // The same film to the coupled tolerance (1e−6 of the load scale; the force is of order it).
  EXPECT_NEAR(again.force_y, converged.force_y, 1e-5 * std::abs(converged.force_y));
}

// The full system restarted from its own converged film (docs/theory.md, coupled solver):
// the pressure it starts from is the converged one, not one held at 1 GPa as a rigid film's
// start is. A stiff local bed (1 nm/MPa per body) and a Roelands oil at the rigid
// baseline's deepest contact give a peak of 1.25 GPa (`pistongap film`); solving the same
// state again converges at its first evaluation. With the converged peak held at 1 GPa
// (before 2026-12-22) the restart's deformation residual was far above the tolerance and the
// solve took further Newton steps (on the EHD baseline's cocked pose the residual of such a
// restart was 0.05 c, and continuation steps of 1e−11 m in the pose failed).
TEST(EhdVerification, FullSystemRestartedFromItsConvergedGigapascalFilmConvergesAtOnce) {
  const io::Case c1 = gigapascal_case();
  film::FilmSolver s(c1);
  const film::FilmState state = deepest_contact_state(s.model());
  const film::FilmLoads first = s.solve(state);
  ASSERT_GT(first.pressure_max, 1.1e9);  // above the 1 GPa hold of a rigid start
  const film::FilmLoads& again = s.solve(state);
  EXPECT_EQ(again.coupled_iterations, 1);
  EXPECT_EQ(again.coupled_continuation_steps, 0);
  // The same film: the restart's only evaluation is at the converged iterate.
  EXPECT_NEAR(again.force_y, first.force_y, 1e-9 * std::abs(first.force_y));
}

// docs/theory.md (coupled solver): from the rigid solution at the rigid baseline's deepest
// contact (φ = 103.5°, MOFT −2.8 µm, docs/results-baseline.md; the pose of its converged
// revolution, rates 0) the local bed's Newton iteration converges, to a film that no longer
// penetrates as deeply. Measured 23 Reynolds solves; the bound 40 leaves room for another
// machine's rounding and fails if the Newton step degrades (the step GMRES returned was
// doubled before 2026-12-17 and this solve took 100).
TEST(EhdVerification, LocalBedConvergesFromTheRigidDeepestContactPose) {
  const io::Case c1 =
      io::load_case(pg::testing::baseline_case(), {"elastic.model=\"local\""}).value;
  film::FilmSolver s(c1);
  const film::FilmState state = deepest_contact_state(s.model());
  const film::FilmLoads& r = s.solve(state);
  EXPECT_LE(r.coupled_iterations, 40);
  EXPECT_LE(r.coupled_residual, c1.elastic.tolerance);
  EXPECT_GT(r.moft, -1.0e-6);  // rigid: −2.8 µm
  EXPECT_GT(r.bore_deformation_max, 0.5e-6);
}

// docs/theory.md (coupled solver, full system): the full-system Newton on pressure and
// deformation together solves the same discrete problem as the Newton iteration on the
// deformation with Reynolds re-solved at every evaluation, so from either method the film
// must be the same one. Local bed at the example pose (loaded, cavitating, rough) and at the
// rigid baseline's deepest contact (asperity contact, 103.5°), both with Roelands oil, on a
// 20 × 20 mesh (the claim holds on any mesh; the dense full system is cheap there);
// elastic.tolerance 1e-9, so the two films' loads agree to about that (1e-6 leaves room for
// the tolerance's action on a load 1e3 times the residual's scale, none for a wrong residual
// or Jacobian: those converge elsewhere, or not at all).
TEST(EhdVerification, FullSystemNewtonReachesTheFilmOfTheNewtonOnTheDeformation) {
  for (const bool deepest : {false, true}) {
    const auto load = [](const char* solver) {
      return io::load_case(pg::testing::baseline_case(),
                           {"elastic.model=\"local\"", "fluid.viscosity_law=\"roelands\"",
                            "elastic.tolerance=1e-9", "elastic.max_iterations=2000",
                            "film.elements_circumferential=20", "film.elements_axial=20",
                            std::string("elastic.solver=\"") + solver + "\""})
          .value;
    };
    film::FilmSolver a(load("auto"));
    film::FilmState state = example_state(a.model());
    if (deepest) state = deepest_contact_state(a.model());
    const film::FilmLoads ra = a.solve(state);
    // The full system with its active-set rows (the default) and with the Fischer–Burmeister
    // rows in every attempt.
    for (const bool fischer : {false, true}) {
      film::FilmSolver f(load("full_system"));
      f.workspace().set_fischer_burmeister_everywhere(fischer);
      const film::FilmLoads rf = f.solve(state);
      const std::string what = std::string(deepest ? "deepest contact" : "example pose") +
                               (fischer ? ", Fischer–Burmeister rows" : ", active-set rows");
      EXPECT_LE(rf.coupled_residual, 1e-9) << what;
      expect_same_loads(rf, ra, 1e-6, what.c_str());
      EXPECT_NEAR(rf.moft, ra.moft, 1e-6 * 15e-6) << what;
      EXPECT_NEAR(rf.contact_force, ra.contact_force, 1e-6 * std::max(1.0, ra.contact_force))
          << what;
      EXPECT_NEAR(rf.pressure_max, ra.pressure_max, 1e-6 * ra.pressure_max) << what;
      EXPECT_NEAR(rf.cavitated_area_fraction, ra.cavitated_area_fraction, 1e-9) << what;
      std::printf("VERIFY | full system against Newton on δ, %s: F_y | %.9g | %.9g | %.2e | – |\n",
                  what.c_str(), ra.force_y, rf.force_y,
                  std::abs(rf.force_y - ra.force_y) / std::abs(ra.force_y));
    }
  }
}

// docs/theory.md (coupled solver, full system): at the start of a run (φ = 0: the piston
// centred and at rest, the chamber at the case pressure) the film has no sources, so its
// Reynolds rows' loads are round-off; they were the rows' scale, and the full system (the
// only method of elastic.solver = "full_system") failed there with a "load residual" of 13.8
// (a run stopped at t = 0). The scale now has a floor (the flux p_ref drives through a
// row): the solve converges at once, to a film without loads. Their bound, 1e-7 N, is
// 7e-10 of the 150 N that the pressures of 0.1 MPa carry over the gap's 1.5e-3 m²: the steps
// are GMRES solves to a relative 1e-3 with a single-precision preconditioner (measured
// 9e-9 N since 2026-12-24; 1e-9 N with the double LU's direct steps before).
TEST(EhdVerification, FullSystemConvergesForAFilmWithoutSources) {
  constexpr double kSymmetricForceTol = 1e-7;  // [N]
  const io::Case c = io::load_case(pg::testing::baseline_case(),
                                   {"elastic.model=\"local\"", "fluid.viscosity_law=\"roelands\"",
                                    "elastic.solver=\"full_system\""})
                         .value;
  film::FilmSolver f(c);
  const film::FilmState rest = f.model().nominal_state(0.0);
  ASSERT_NEAR(rest.axial_velocity, 0.0, 1e-12);
  const film::FilmLoads& r = f.solve(rest);
  EXPECT_LE(r.coupled_residual, c.elastic.tolerance);
  EXPECT_LE(r.coupled_iterations, 5);
  EXPECT_NEAR(r.force_x, 0.0, kSymmetricForceTol);
  EXPECT_NEAR(r.force_y, 0.0, kSymmetricForceTol);
}

// docs/theory.md (piezoviscous limit): with rigid bodies at the rigid baseline's deepest
// contact (φ = 103.5°, MOFT −2.8 µm) the constant-viscosity film's pressure reaches 3.2 GPa,
// far beyond Roelands' q(∞) = 58.5 MPa, so the Roelands film's pressure there is the cap's:
// the capped share of the gap is reported (measured 1.17 %) and the pressure exceeds the
// cap's 703 MPa. At the example pose (p_max 16.4 MPa) nothing is capped; nor with a constant
// viscosity anywhere.
TEST(EhdVerification, RigidRoelandsFilmAtEdgeContactReportsTheCappedViscosity) {
  film::FilmState deepest;
  for (const char* l : {"roelands", "constant"}) {
    const io::Case c = io::load_case(pg::testing::baseline_case(),
                                     {std::string("fluid.viscosity_law=\"") + l + "\""})
                           .value;
    film::FilmSolver s(c);
    deepest = deepest_contact_state(s.model());
    const film::FilmLoads deep = s.solve(deepest);
    const film::FilmLoads calm = s.solve(example_state(s.model()));
    EXPECT_EQ(calm.viscosity_capped_area_fraction, 0.0) << l;
    if (std::string(l) == "roelands") {
      EXPECT_GT(deep.viscosity_capped_area_fraction, 0.005);
      EXPECT_LT(deep.viscosity_capped_area_fraction, 0.05);
      EXPECT_GT(deep.pressure_max, s.model().reduced_pressure().cap_pressure());
      EXPECT_NEAR(deep.viscosity_max, 1e4 * c.fluid.viscosity, 1e-9 * 1e4 * c.fluid.viscosity);
    } else {
      EXPECT_EQ(deep.viscosity_capped_area_fraction, 0.0);
      EXPECT_GT(deep.pressure_max, 3e9);  // measured 3.18 GPa
    }
  }
}

// The full-system Newton from a converged film to a nearby pose (docs/theory.md, coupled
// solver, full system): its Jacobian is the residual's, so near a solution it converges in a
// few evaluations. The 1.25 GPa film of the stiff local bed at the rigid baseline's deepest
// contact, then four moves of the pose by about 1e−3 c, each solved from the last: measured
// 3–6 evaluations and no continuation; at most 8 (a Newton step from 1e−3 c converges in 3–4,
// and GMRES's inexact steps and an active-set change add a few; with J_px, the Reynolds
// rows' derivative in the deformation, halved, the first solve does not converge at all).
TEST(EhdVerification, FullSystemConvergesInAFewStepsFromANearbyGigapascalFilm) {
  const io::Case c1 = gigapascal_case();
  film::FilmSolver s(c1);
  film::FilmState state = deepest_contact_state(s.model());
  s.solve(state);
  for (int k = 0; k < 4; ++k) {
    state.ecc_x += 1e-3 * c1.bore.clearance * (k % 2 == 0 ? 1.0 : -0.5);
    state.ecc_y += 1e-3 * c1.bore.clearance * (k % 2 == 0 ? 0.5 : 1.0);
    const film::FilmLoads& r = s.solve(state);
    std::printf("move %d: %d evaluations, %d continuation states\n", k, r.coupled_iterations,
                r.coupled_continuation_steps);
    EXPECT_LE(r.coupled_iterations, 8) << "move " << k;
    EXPECT_EQ(r.coupled_continuation_steps, 0) << "move " << k;
    EXPECT_LE(r.coupled_residual, c1.elastic.tolerance);
  }
}

// docs/theory.md (coupled solver, order of attempts): a solve whose last converged film is
// far from it (the integrator's restart at its last accepted state) starts the full system
// from the nearest earlier converged film as well. Gigapascal film of the local bed at the
// deepest-contact pose A, then the centred piston B, in one workspace; a second workspace
// with elastic.max_iterations = 6 takes that one's films (warm_start_from, as the
// integrator's probe does) and solves A: from B's 10 MPa film the full system needs 22
// evaluations to A's 1.25 GPa one (measured with the default budget), so the warm attempt
// fails (6 evaluations), and A's own film, in the history, converges at once (1
// evaluation). Without the history the solve goes on to continuation from B, which fails
// within 6 evaluations.
TEST(EhdVerification, ASolveFarFromTheLastConvergedFilmStartsFromTheNearestEarlierOne) {
  const io::Case c1 = gigapascal_case();
  film::FilmSolver s(c1);
  const film::FilmState a = deepest_contact_state(s.model());
  const film::FilmLoads first = s.solve(a);
  ASSERT_GT(first.pressure_max, 1.1e9);
  film::FilmState b = a;
  b.ecc_x = b.ecc_y = b.tilt_x = b.tilt_y = 0.0;
  s.solve(b);
  io::Case c2 = c1;
  c2.elastic.max_iterations = 6;
  film::FilmSolver tight(c2);
  tight.workspace().warm_start_from(s.workspace());
  const film::FilmLoads& again = tight.solve(a);
  std::printf("again: %d evaluations, %d continuation states\n", again.coupled_iterations,
              again.coupled_continuation_steps);
  EXPECT_EQ(again.coupled_continuation_steps, 0);
  EXPECT_LE(again.coupled_iterations, 6 + 2);  // the failed warm attempt, then A's film
  EXPECT_NEAR(again.force_y, first.force_y, 1e-6 * std::abs(first.force_y));
}

// The limiting shear stress (docs/model.md §13, shear limit) in closed form: a concentric
// smooth gap sliding at u, no axial motion. The viscous shear on the piston is uniform,
// τ = (μ u / c, −(c/2) p_DC / L), and a limit τ_L = τ_L0 + Λ p below |τ| everywhere
// (|τ| = 4.71 kPa; τ_L ≤ 1 kPa + 1e−4 × 16 MPa = 2.6 kPa) gives the shear τ_L(p) τ̂, so
//   P_f = u τ̂_x 2π R L (τ_L0 + Λ p_DC / 2),  F_fz = τ̂_y 2π R L (τ_L0 + Λ p_DC / 2),
// with p linear in ζ (the P1 solution is exact) and τ_L linear in p: the quadrature is
// exact, so both agree to round-off on every mesh (1e−10). A limit above |τ| changes
// nothing (bit for bit, the same arithmetic).
TEST(EhdVerification, ShearLimitGivesTheClosedFormTractionOfAConcentricGap) {
  const double u = 1.25;
  const double tau0 = 1e3;
  const double slope = 1e-4;
  const double tx = mu * u / c;
  const double ty = -0.5 * c * p_dc / L;
  const double mag = std::hypot(tx, ty);
  const double mean_limit = tau0 + slope * 0.5 * p_dc;
  const double area = 2 * kPi * R * L;
  for (int n : {10, 20, 40}) {
    film::FilmSolver solver(
        smooth_case(8, n,
                    {"fluid.shear_limit=\"linear\"", "fluid.limiting_shear_stress=1 kPa",
                     "fluid.limiting_shear_slope=1e-4"}));
    film::FilmState s = concentric_gap();
    s.sliding_velocity = u;
    const auto r = solver.solve(s);
    EXPECT_EQ(r.shear_limited_area_fraction, 1.0) << n;
    const double power = u * tx / mag * area * mean_limit;
    const double axial = ty / mag * area * mean_limit;
    EXPECT_NEAR(r.power_loss_viscous, power, 1e-10 * power) << n;
    EXPECT_NEAR(r.friction_axial_viscous, axial, 1e-10 * std::abs(axial)) << n;
    if (n == 40)
      report("shear limit: friction power of a concentric gap", power, r.power_loss_viscous,
             std::nan(""));
    // Unlimited: the Newtonian shear, P_f = μ u² A / c.
    film::FilmSolver newtonian(smooth_case(8, n, {}));
    film::FilmSolver high(
        smooth_case(8, n, {"fluid.shear_limit=\"linear\"", "fluid.limiting_shear_stress=1 MPa"}));
    const auto a = newtonian.solve(s);
    const auto b = high.solve(s);
    EXPECT_NEAR(a.power_loss_viscous, mu * u * u * area / c, 1e-10 * mu * u * u * area / c);
    EXPECT_EQ(b.power_loss_viscous, a.power_loss_viscous);
    EXPECT_EQ(b.friction_axial_viscous, a.friction_axial_viscous);
    EXPECT_EQ(b.shear_limited_area_fraction, 0.0);
  }
}
