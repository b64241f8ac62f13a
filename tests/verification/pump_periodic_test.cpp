// Periodic orbits of the pump (docs/verification.md "Periodic orbits"): the monodromy matrix
// from the variational equations against differences of whole revolutions, and the
// periodic-orbit methods against each other on the baseline (coarse mesh, CI time).
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include "dynamics/micro_motion.hpp"
#include "dynamics/periodic_orbit.hpp"
#include "film/film_model.hpp"
#include "io/loader.hpp"
#include "pump_run_means.hpp"
#include "sim/revolution_map.hpp"
#include "test_support.hpp"

namespace {

const std::vector<std::string> kCoarse = {"film.elements_circumferential=16",
                                          "film.elements_axial=10"};

std::vector<std::string> with(std::vector<std::string> extra) {
  std::vector<std::string> o = kCoarse;
  o.insert(o.end(), extra.begin(), extra.end());
  return o;
}

// One revolution map of a case, with its own model and workspace.
struct Pump {
  pg::io::Case c;
  std::shared_ptr<const pg::film::FilmModel> film;
  std::unique_ptr<pg::dynamics::MicroMotionModel> model;
  std::unique_ptr<pg::dynamics::MotionWorkspace> ws;
  std::unique_ptr<pg::sim::RevolutionMap> map;
  explicit Pump(const std::vector<std::string>& overrides)
      : c(pg::io::load_case(pg::testing::baseline_case(), overrides).value),
        film(std::make_shared<const pg::film::FilmModel>(c)),
        model(pg::dynamics::make_micro_motion_model(c, film)),
        ws(model->make_workspace()),
        map(std::make_unique<pg::sim::RevolutionMap>(c, *model, *ws)) {}
  // Revolution `rev` from y (restarted there).
  std::vector<double> revolution(int rev, std::vector<double> y, double* monodromy = nullptr) {
    const double t0 = (rev - 1) * map->period();
    if (monodromy) {
      map->restart_with_sensitivities(t0, y.data());
    } else {
      map->restart(t0, y.data());
    }
    map->advance(rev, y, {});
    if (monodromy) map->monodromy(monodromy);
    return y;
  }
};

}  // namespace

TEST(PumpPeriodic, MonodromyFromSensitivitiesMatchesCentralDifferencesOfRevolutions) {
  // Tight integrator tolerances for both, so that the differences see the map and not the
  // integration error: rtol 1e-7, positions 1e-6 and rates 1e-5 of their scales.
  for (const char* model : {"dynamic", "quasistatic"}) {
    SCOPED_TRACE(model);
    Pump p(
        with({std::string("dynamics.model=\"") + model + "\"", "dynamics.relative_tolerance=1e-7",
              "dynamics.absolute_tolerance=1e-6", "dynamics.rate_absolute_tolerance=1e-5"}));
    const int n = p.map->state_size();
    std::vector<double> y(static_cast<std::size_t>(n));
    p.model->initial_state(y.data());
    y = p.revolution(1, y);  // near the orbit: the linearisation the solvers use
    std::vector<double> m(static_cast<std::size_t>(n * n));
    const std::vector<double> base = p.revolution(2, y, m.data());
    std::vector<double> scales(static_cast<std::size_t>(n));
    p.model->state_scales(scales.data());
    // Central differences with steps of 3e-3 of each state's scale: truncation ~1e-5 of the
    // column (the map is smooth at this size), integration error ~3e-4 of it.
    double worst = 0;
    for (int j = 0; j < n; ++j) {
      const double h = 3e-3 * scales[static_cast<std::size_t>(j)];
      std::vector<double> yp = y, ym = y;
      yp[static_cast<std::size_t>(j)] += h;
      ym[static_cast<std::size_t>(j)] -= h;
      const auto gp = p.revolution(2, yp);
      const auto gm = p.revolution(2, ym);
      // Column j in scaled states, against the largest entry of the whole matrix (a column
      // of a strongly damped direction is ~0 and would make relative errors meaningless).
      for (int i = 0; i < n; ++i) {
        const auto ui = static_cast<std::size_t>(i);
        const double fd =
            (gp[ui] - gm[ui]) / (2 * h) * scales[static_cast<std::size_t>(j)] / scales[ui];
        const double se = m[static_cast<std::size_t>(i + n * j)] *
                          scales[static_cast<std::size_t>(j)] / scales[ui];
        worst = std::max(worst, std::abs(fd - se));
      }
    }
    double mmax = 0;
    for (int j = 0; j < n; ++j) {
      for (int i = 0; i < n; ++i) {
        mmax = std::max(mmax, std::abs(m[static_cast<std::size_t>(i + n * j)] *
                                       scales[static_cast<std::size_t>(j)] /
                                       scales[static_cast<std::size_t>(i)]));
      }
    }
    std::printf("[ measured ] %s: max |M_sens − M_fd| = %.3g (scaled), max |M| = %.3g\n", model,
                worst, mmax);
    // Tolerance: 2 % of the largest entry. The sensitivities ride on the state's steps
    // without their own error test (sim/revolution_map.cpp), and the film's Jacobian holds
    // its active set: measured 1.1 % (dynamic) and 1.5 % (quasistatic) here.
    EXPECT_LT(worst, 0.02 * mmax);
  }
}

TEST(PumpPeriodic, BaselineMethodsAgreeAndTheMultipliersMatchTheIterationsContraction) {
  using pg::testing::run_baseline_means;
  const auto it = run_baseline_means(with({"periodic.method=\"iterate\""}));
  const auto an = run_baseline_means(with({"periodic.method=\"anderson\""}));
  const auto sh = run_baseline_means(with({"periodic.method=\"shooting\""}));
  for (const auto* m : {&it, &an, &sh}) {
    ASSERT_EQ(m->result.status, pg::RunStatus::kConverged) << m->result.failure;
  }
  // The same revolution within ε: the eccentricities of the final states within 2ε of c
  // (each is within ε of the orbit, in the convergence test's measure), the means within 1 %
  // (each run is periodic to ε = 0.01, which moves the means by less than that).
  Pump p(with({}));
  for (const auto* m : {&an, &sh}) {
    const auto pi = p.model->micro_position(0.0, it.result.final_state.data());
    const auto pm = p.model->micro_position(0.0, m->result.final_state.data());
    EXPECT_LT(std::abs(pi[0] - pm[0]) / p.c.bore.clearance, 2 * p.c.periodic.tolerance);
    EXPECT_LT(std::abs(pi[1] - pm[1]) / p.c.bore.clearance, 2 * p.c.periodic.tolerance);
    EXPECT_NEAR(m->friction_power, it.friction_power, 0.01 * it.friction_power);
    EXPECT_NEAR(m->leakage, it.leakage, 0.01 * it.leakage);
  }
  // Shooting: the Floquet multipliers of the monodromy; the orbit iteration converged to is
  // stable, so the largest is below 1. The iteration's contraction (change ratio of its
  // last two revolutions) is what the dominant multiplier allows: asymptotically |μ_1|, and
  // from the concentric start it was measured at 0.22 against |μ_1| = 0.39 (16 × 10);
  // the bound 1.5 |μ_1| says the two are of one map.
  ASSERT_TRUE(sh.result.periodic.stability);
  const auto& st = *sh.result.periodic.stability;
  EXPECT_EQ(st.source, "monodromy");
  EXPECT_EQ(st.verdict, pg::dynamics::FloquetVerdict::kStable);
  const auto& h = it.result.history;
  ASSERT_GE(h.size(), 3u);
  const double ratio = h.back().change / h[h.size() - 2].change;
  std::printf("[ measured ] iteration change ratio %.3f, |mu_1| = %.3f, shooting %d revolutions\n",
              ratio, st.multipliers.front().modulus, sh.result.revolutions);
  EXPECT_LT(ratio, 1.5 * st.multipliers.front().modulus);
  EXPECT_LE(sh.result.revolutions, it.result.revolutions);
}
