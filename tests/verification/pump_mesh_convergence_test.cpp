// Mesh convergence of the whole pump run (docs/model.md §9, pump-simulation issue): the baseline
// on its graded mapped mesh (rows towards the edges, columns towards the thin film) at 20 × 20,
// 40 × 40 and 80 × 80 elements, quasistatic model (equal to the dynamic one to 3e-4 on this
// case, docs/results-baseline.md), so that the three runs take about a minute in a release
// build. Too slow for the sanitizer build, which skips it (.ci/run).
//
// Integrator tolerances 1e-6 / 1e-5, tighter than the case's 1e-5 / 1e-4: at the case's, the
// integrator's path through the non-smooth loads moves the 40 × 40 means by up to 0.1 %
// (friction) and 0.25 % (minimum MOFT) when only round-off changes (a reordered sum in the
// factorisation: 142.54 -> 142.68 W), which is a twentieth of the bound but decides it, since
// the friction's mesh change is close to the bound. Here the mesh is measured, not the path.
//
// Asserted: mean leakage, minimum MOFT and mean friction power change by < 3 % from 40 × 40
// to 80 × 80 (the pump-simulation issue's bound; measured 0.06 %, 0.35 % and 2.91 %), and
// the mean friction power converges (each refinement moves it by less than 0.6 times the
// previous move). The friction is the tight one: a uniform mesh and the clearance-tied film
// floor alone give 6.2 %; the column grading towards the flanks of the contact patches and
// the roughness-tied floor bring it below 3 % (docs/results-baseline.md, mesh study). It is the
// contact friction that moves (123.1 -> 119.2 W): at a fixed deep-contact pose the contact force is
// converged at 40 × 40, the hydrodynamic force near the penetrated edge is not (14 % from the 320 ×
// 320 value, second order), so the pose that balances them shifts.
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
       "dynamics.relative_tolerance=1e-6", "dynamics.absolute_tolerance=1e-5"});
  EXPECT_EQ(m.result.status, pg::RunStatus::kConverged)
      << n << " × " << n << ": " << m.result.failure;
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
  // The bound: leakage 0.06 %, MOFT 0.35 %, friction 2.91 % measured.
  constexpr double kMeshTol = 0.03;
  EXPECT_LT(rel(m40.leakage, m80.leakage), kMeshTol);
  EXPECT_LT(rel(m40.moft_min, m80.moft_min), kMeshTol);
  EXPECT_LT(rel(m40.friction_power, m80.friction_power), kMeshTol);
  // Friction converges: measured contraction 0.34 (11.9 W, then 4.0 W); 0.6 leaves room for
  // rounding and fails if refinement stops reducing the change.
  constexpr double kContraction = 0.6;
  EXPECT_LT(std::abs(m80.friction_power - m40.friction_power),
            kContraction * std::abs(m40.friction_power - m20.friction_power));
}
