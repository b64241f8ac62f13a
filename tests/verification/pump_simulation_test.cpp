// The pump simulation on the baseline case at a coarse mesh (MODEL.md §8): periodicity,
// constraint residual, dynamic against quasistatic, integrator-tolerance sensitivity.
// Coarse (16 × 10) so that the suite stays within CI time; the 20/40/80 mesh study is in
// pump_mesh_convergence_test.cpp.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "io/loader.hpp"
#include "pump_run_means.hpp"
#include "test_support.hpp"

namespace {

using Means = pg::testing::RunMeans;

Means run(std::vector<std::string> extra) {
  std::vector<std::string> o = {"film.elements_circumferential=16", "film.elements_axial=10"};
  o.insert(o.end(), extra.begin(), extra.end());
  return pg::testing::run_baseline_means(o);
}

double rel(double a, double b) { return std::abs(a - b) / std::abs(b); }

}  // namespace

TEST(PumpSimulation, DynamicModelIsPeriodicAndKeepsTheConstraint) {
  const Means d = run({});
  ASSERT_EQ(d.result.status, "converged") << d.result.failure;
  EXPECT_LT(d.result.history.back().change, 0.01);  // periodic to ε (MODEL.md §8)
  EXPECT_EQ(d.result.samples.size(), 720u);
  // The swash-plate constraint is linear in q and enforced at the acceleration level with
  // Baumgarte terms from a consistent start: it holds to round-off (measured 1e-17 m); the
  // bound 1e-12 m is 1e-7 of the clearance.
  EXPECT_LT(d.constraint_max, 1e-12);
}

TEST(PumpSimulation, DynamicAndQuasistaticModelsAgree) {
  const Means d = run({});
  const Means q = run({"dynamics.model=\"quasistatic\""});
  ASSERT_EQ(d.result.status, "converged");
  ASSERT_EQ(q.result.status, "converged");
  // They differ by the micro-motion inertia only; the issue asks for 5 %; measured 1e-4.
  constexpr double kModelTol = 0.05;
  EXPECT_LT(rel(d.friction_power, q.friction_power), kModelTol);
  EXPECT_LT(rel(d.leakage, q.leakage), kModelTol);
  EXPECT_LT(rel(d.moft_min, q.moft_min), kModelTol);
  std::printf(
      "dynamic vs quasistatic: friction power %.3e, leakage %.3e, min MOFT %.3e (relative)\n",
      rel(d.friction_power, q.friction_power), rel(d.leakage, q.leakage),
      rel(d.moft_min, q.moft_min));
}

TEST(PumpSimulation, HalvingTheIntegratorTolerancesChangesTheMeansLittle) {
  const Means a = run({});
  // Half the defaults, whatever they are.
  const auto defaults = pg::io::load_case(pg::testing::baseline_case(), {}).value.dynamics;
  char rtol[64];
  char atol[64];
  std::snprintf(rtol, sizeof rtol, "dynamics.relative_tolerance=%.17g",
                0.5 * defaults.relative_tolerance);
  std::snprintf(atol, sizeof atol, "dynamics.absolute_tolerance=%.17g",
                0.5 * defaults.absolute_tolerance);
  const Means b = run({rtol, atol});
  ASSERT_EQ(b.result.status, "converged");
  constexpr double kToleranceSensitivity = 0.005;  // the 0.5 %
  EXPECT_LT(rel(a.friction_power, b.friction_power), kToleranceSensitivity);
  EXPECT_LT(rel(a.leakage, b.leakage), kToleranceSensitivity);
  EXPECT_LT(rel(a.moft_min, b.moft_min), kToleranceSensitivity);
  std::printf("tolerances halved: friction power %.3e, leakage %.3e, min MOFT %.3e (relative)\n",
              rel(a.friction_power, b.friction_power), rel(a.leakage, b.leakage),
              rel(a.moft_min, b.moft_min));
}
