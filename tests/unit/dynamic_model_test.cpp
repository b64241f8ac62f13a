// The multibody model's Jacobians (docs/model.md §8): the constraint Jacobian Φ_q and the
// right-hand side's Jacobian ∂f/∂y that the stiff integrator is given, both against central
// finite differences.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <random>

#include "dynamics/dynamic_model.hpp"
#include "dynamics/quasistatic_model.hpp"
#include "film/film_solver.hpp"
#include "io/loader.hpp"
#include "test_support.hpp"

namespace dyn = pg::dynamics;

namespace {

pg::io::Case coarse_baseline() {
  return pg::io::load_case(pg::testing::baseline_case(),
                           {"film.elements_circumferential=24", "film.elements_axial=16"})
      .value;
}

}  // namespace

TEST(DynamicModel, ConstraintJacobianMatchesFiniteDifferences) {
  const pg::io::Case c = coarse_baseline();
  const dyn::DynamicModel model(c, std::make_shared<const pg::film::FilmModel>(c));
  std::mt19937 gen(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const double t = 0.011;  // s, about 100° of shaft angle
  for (int trial = 0; trial < 5; ++trial) {
    dyn::Vec6 q{};
    for (auto& v : q) v = 0.05 * u(gen);
    const auto& phi_q = model.constraint_jacobian();
    for (std::size_t j = 0; j < 6; ++j) {
      const double h = 1e-4;
      dyn::Vec6 qp = q;
      dyn::Vec6 qm = q;
      qp[j] += h;
      qm[j] -= h;
      const auto fp = model.constraints(t, qp);
      const auto fm = model.constraints(t, qm);
      for (std::size_t a = 0; a < 2; ++a) {
        // Both constraints are linear in q, so the central difference is exact up to the
        // round-off of Φ (values of order 0.1 m differenced over 2e-4): 1e-9 absolute.
        EXPECT_NEAR((fp[a] - fm[a]) / (2 * h), phi_q[a][j], 1e-9) << "row " << a << ", q_" << j;
      }
    }
  }
  // The constraints hold on the nominal motion: head on the plate, φ = ωt.
  const double phi = model.omega() * t;
  const double r = c.pump.pitch_radius;
  const dyn::Vec6 nominal = {r * std::sin(phi),
                             r * std::cos(phi),
                             c.piston.head_to_com - r * std::tan(c.pump.tilt) * std::cos(phi),
                             0.0,
                             0.0,
                             phi};
  const auto f = model.constraints(t, nominal);
  EXPECT_NEAR(f[0], 0.0, 1e-15);  // m
  EXPECT_NEAR(f[1], 0.0, 1e-15);  // rad
}

// The Jacobian at (t, y) against central differences (steps `step` of the state scales) of
// the right-hand side: per column, the largest difference relative to the column's largest
// entry must stay within `tolerance`. Columns in `neglected` (a model's deliberately
// approximated ones) are held to `tolerance` of the Jacobian's largest column instead, both
// scaled by their state scales (the effect on ẏ of a perturbation of one scale). Returns the
// worst ratio over the other columns. N: the state's size.
namespace {
template <std::size_t N>
double check_jacobian(const dyn::MicroMotionModel& model, dyn::MotionWorkspace& ws, double t,
                      const std::array<double, N>& y, double tolerance, double step = 1e-3,
                      std::initializer_list<std::size_t> neglected = {}) {
  std::array<double, N * N> jac{};
  model.jacobian(t, y.data(), jac.data(), ws);
  std::array<double, N> scale{};
  model.state_scales(scale.data());
  std::array<double, N> norm{};
  std::array<double, N> err{};
  for (std::size_t j = 0; j < N; ++j) {
    const double h = step * scale[j];
    std::array<double, N> yp = y;
    std::array<double, N> ym = y;
    yp[j] += h;
    ym[j] -= h;
    std::array<double, N> fp{};
    std::array<double, N> fm{};
    model.rhs(t, yp.data(), fp.data(), ws);
    model.rhs(t, ym.data(), fm.data(), ws);
    for (std::size_t i = 0; i < N; ++i) {
      const double fd = (fp[i] - fm[i]) / (2 * h);
      norm[j] = std::max(norm[j], std::abs(fd));
      err[j] = std::max(err[j], std::abs(fd - jac[i + N * j]));
    }
  }
  double largest = 0.0;
  for (std::size_t j = 0; j < N; ++j) largest = std::max(largest, norm[j] * scale[j]);
  double worst = 0.0;
  for (std::size_t j = 0; j < N; ++j) {
    if (std::find(neglected.begin(), neglected.end(), j) != neglected.end()) {
      EXPECT_LE(err[j] * scale[j], tolerance * largest) << "neglected column " << j;
      std::printf("column %zu (approximated): error %.2e of the largest scaled column\n", j,
                  err[j] * scale[j] / largest);
      continue;
    }
    EXPECT_LE(err[j], tolerance * norm[j] + 1e-12) << "column " << j << ": max |FD| " << norm[j];
    std::printf("column %zu: error %.2e of the column's %.3e\n", j, err[j] / (norm[j] + 1e-300),
                norm[j]);
    worst = std::max(worst, err[j] / (norm[j] + 1e-300));
  }
  return worst;
}
}  // namespace

TEST(DynamicModel, JacobianMatchesFiniteDifferencesOfTheRightHandSide) {
  // A full-film state in the pumping stroke (no cavitation, no contact), so that the loads
  // are smooth in the state: the Jacobian's velocity columns come from the film's
  // sensitivities, its position columns from forward differences of film solves, and the
  // constraint terms from Φ_q; all against central differences of the right-hand side.
  const pg::io::Case c = coarse_baseline();
  const dyn::DynamicModel model(c, std::make_shared<const pg::film::FilmModel>(c));
  const auto ws = model.make_workspace();
  const double t = 60.0 * std::numbers::pi / 180.0 / model.omega();
  std::array<double, 12> y{};
  model.state_from_micro({1.5e-6, -2.5e-6, 3e-5, -2e-5}, {2e-4, -1e-4, 2e-3, 1e-3}, y.data());
  const auto& base = model.evaluate(t, y.data(), *ws);
  ASSERT_EQ(base.loads.cavitated_area_fraction, 0.0);
  ASSERT_EQ(base.loads.contact_force, 0.0);
  // Relative to the column's largest entry. The velocity columns are exact at a fixed
  // active set (affine loads); the position columns are forward differences with a step of
  // 1e-4 of the scale against central ones with 1e-3, so they agree to the curvature of the
  // loads over that step: 1e-3 of the column (measured 2.5e-4).
  const double worst = check_jacobian(model, *ws, t, y, 1e-3);
  std::printf("worst column error, relative to the column: %.2e\n", worst);
}

TEST(DynamicModel, CoupledFilmJacobianMatchesFiniteDifferencesOfTheRightHandSide) {
  // The same check with a deformable (local, 40 nm/MPa per body) gap and a Barus oil: the
  // velocity columns are then forward differences of coupled solves (the film's
  // back-substitutions would hold δ and μ fixed), and must still match central differences
  // of the right-hand side. The coupled solves converge to 1e−10, far below the steps.
  const pg::io::Case c =
      pg::io::load_case(
          pg::testing::baseline_case(),
          {"film.elements_circumferential=16", "film.elements_axial=12", "elastic.model=\"local\"",
           "elastic.bore_compliance=40 nm/MPa", "elastic.piston_compliance=40 nm/MPa",
           "elastic.tolerance=1e-10", "fluid.viscosity_law=\"barus\""})
          .value;
  const dyn::DynamicModel model(c, std::make_shared<const pg::film::FilmModel>(c));
  const auto ws = model.make_workspace();
  const double t = 60.0 * std::numbers::pi / 180.0 / model.omega();
  std::array<double, 12> y{};
  model.state_from_micro({1.5e-6, -2.5e-6, 3e-5, -2e-5}, {2e-4, -1e-4, 2e-3, 1e-3}, y.data());
  const auto& base = model.evaluate(t, y.data(), *ws);
  ASSERT_EQ(base.loads.cavitated_area_fraction, 0.0);
  ASSERT_GT(base.loads.coupled_iterations, 1);
  // Forward differences (steps 1e−4 of the scale for positions, 1e−3 for rates) against
  // central ones (1e−3): they agree to the loads' curvature over the step, 1e−3 of the
  // column as in the rigid test (the rates' columns measured within 9e−4). The φ columns
  // come from the eccentricities' by the chain rule (measured 7.6e−5 and 4.1e−5); the film's
  // dependence on z and ż is neglected (docs/theory.md): within 1e−3 of the largest scaled
  // column (measured 4.8e−5 and 1.2e−5; the film's share of those columns is 0.43 and 0.65
  // of them, so a test that held them to their own size would fail).
  check_jacobian(model, *ws, t, y, 1e-3, 1e-3, {2, 8});
}

// The quasistatic model with a coupled film gives the integrator its own Jacobian ∂v/∂e
// (forward differences of force balances at steps of 1e−3 of the state scales), because
// the integrator's difference steps of √ε |e| are below a coupled film's load noise
// (docs/theory.md, quasistatic model with a coupled film). Against central differences
// of the right-hand side (steps 1e−4): local bodies of 40 nm/MPa and a Barus oil, the
// coupled solves and the balance converged far below the steps (elastic.tolerance 1e−10).
TEST(QuasistaticModel, CoupledFilmJacobianMatchesCentralDifferencesOfTheRightHandSide) {
  const pg::io::Case c =
      pg::io::load_case(pg::testing::baseline_case(),
                        {"film.elements_circumferential=16", "film.elements_axial=12",
                         "elastic.model=\"local\"", "elastic.bore_compliance=40 nm/MPa",
                         "elastic.piston_compliance=40 nm/MPa", "elastic.tolerance=1e-10",
                         "fluid.viscosity_law=\"barus\"", "dynamics.model=\"quasistatic\""})
          .value;
  const dyn::QuasistaticModel model(c, std::make_shared<const pg::film::FilmModel>(c));
  ASSERT_TRUE(model.has_jacobian());
  const auto ws = model.make_workspace();
  const double t = 60.0 * std::numbers::pi / 180.0 / model.omega();
  const std::array<double, 4> y = {1.5e-6, -2.5e-6, 3e-5, -2e-5};
  const auto& base = model.evaluate(t, y.data(), *ws);
  ASSERT_GT(base.loads.coupled_iterations, 1);
  // The forward step's truncation error against central differences at 1e−4: v(e) is
  // curved near contact (measured 1.4 % and 1.6 % of the e_x and e_y columns, 9e−4 of the
  // tilts; it scales with the step, 0.15 % at 1e−4), so 3 % of the column; a Jacobian of
  // the frozen film or of the wrong sign is off by O(1).
  check_jacobian(model, *ws, t, y, 3e-2, 1e-4);
}
