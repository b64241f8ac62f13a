// Mesh convergence of the whole pump run (MODEL.md §9, pump-simulation issue): the baseline
// on its graded mapped mesh (rows towards the edges, columns towards the thin film) at 20 × 20, 40
// × 40 and 80 × 80 elements, quasistatic model (equal to the dynamic one to 3e-4 on this case,
// docs/results-baseline.md) at integrator tolerances 1e-5 / 1e-4 (which move these means by ≤ 0.1
// %, docs/performance.md), so that the three runs take about a minute in a release build. Too slow
// for the sanitizer build, which skips it (.ci/run).
//
// Asserted: mean leakage, minimum MOFT and mean friction power change by < 3 % from 40 × 40
// to 80 × 80 (the pump-simulation issue's bound; measured 0.06 %, 0.36 % and 2.82 %), and
// the mean friction power converges (each refinement moves it by less than 0.6 times the
// previous move). The friction is the tight one: 6.2 % on the session-4 mesh and floor; the
// column grading towards the flanks of the contact patches and the roughness-tied film
// floor brought it below 3 % (docs/results-baseline.md, mesh study).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "pump_run_means.hpp"

namespace {

using Means = pg::testing::RunMeans;

Means run(int n) {
  Means m = pg::testing::run_baseline_means(
      {"film.elements_circumferential=" + std::to_string(n),
       "film.elements_axial=" + std::to_string(n), "dynamics.model=\"quasistatic\"",
       "dynamics.relative_tolerance=1e-5", "dynamics.absolute_tolerance=1e-4"});
  EXPECT_EQ(m.result.status, "converged") << n << " × " << n << ": " << m.result.failure;
  return m;
}

double rel(double a, double b) { return std::abs(a - b) / std::abs(b); }

}  // namespace

TEST(PumpMeshConvergence, GradedMeshFrom20To80Elements) {
  const Means m20 = run(20);
  const Means m40 = run(40);
  const Means m80 = run(80);
  for (const auto& [n, m] : {std::pair{20, m20}, std::pair{40, m40}, std::pair{80, m80}}) {
    std::printf("%2d × %-2d: friction power %.3f W, leakage %.5e m^3/s, min MOFT %.4f um\n", n, n,
                m.friction_power, m.leakage, m.moft_min * 1e6);
  }
  std::printf("40 → 80: friction %.2f %%, leakage %.2f %%, MOFT %.2f %%\n",
              100 * rel(m40.friction_power, m80.friction_power),
              100 * rel(m40.leakage, m80.leakage), 100 * rel(m40.moft_min, m80.moft_min));
  // The bound: leakage 0.06 %, MOFT 0.36 %, friction 2.82 % measured.
  constexpr double kMeshTol = 0.03;
  EXPECT_LT(rel(m40.leakage, m80.leakage), kMeshTol);
  EXPECT_LT(rel(m40.moft_min, m80.moft_min), kMeshTol);
  EXPECT_LT(rel(m40.friction_power, m80.friction_power), kMeshTol);
  // Friction converges: measured contraction 0.33 (11.9 W, then 3.9 W); 0.6 leaves room for
  // rounding and fails if refinement stops reducing the change.
  constexpr double kContraction = 0.6;
  EXPECT_LT(std::abs(m80.friction_power - m40.friction_power),
            kContraction * std::abs(m40.friction_power - m20.friction_power));
}
