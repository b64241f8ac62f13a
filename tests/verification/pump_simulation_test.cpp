// The pump simulation on the baseline case at a coarse mesh (docs/model.md §8): periodicity,
// constraint residual, dynamic against quasistatic, integrator-tolerance sensitivity.
// Coarse (16 × 10) so that the suite stays within CI time; the 20/40/80 mesh study is in
// pump_mesh_convergence_test.cpp.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <string>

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
  ASSERT_EQ(d.result.status, pg::RunStatus::kConverged) << d.result.failure;
  EXPECT_LT(d.result.history.back().change, 0.01);  // periodic to ε (docs/model.md §8)
  EXPECT_EQ(d.result.samples.size(), 720u);
  // The swash-plate constraint is linear in q and enforced at the acceleration level with
  // Baumgarte terms from a consistent start: it holds to round-off (measured 1e-17 m); the
  // bound 1e-12 m is 1e-7 of the clearance.
  EXPECT_LT(d.constraint_max, 1e-12);
}

TEST(PumpSimulation, DynamicAndQuasistaticModelsAgree) {
  const Means d = run({});
  const Means q = run({"dynamics.model=\"quasistatic\""});
  ASSERT_EQ(d.result.status, pg::RunStatus::kConverged);
  ASSERT_EQ(q.result.status, pg::RunStatus::kConverged);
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
  auto halved = [](const char* key, double value) {
    char text[96];
    std::snprintf(text, sizeof text, "%s=%.17g", key, 0.5 * value);
    return std::string(text);
  };
  const Means b =
      run({halved("dynamics.relative_tolerance", defaults.relative_tolerance),
           halved("dynamics.absolute_tolerance", defaults.absolute_tolerance),
           halved("dynamics.rate_absolute_tolerance", defaults.rate_absolute_tolerance)});
  ASSERT_EQ(b.result.status, pg::RunStatus::kConverged);
  constexpr double kToleranceSensitivity = 0.005;  // the 0.5 %
  EXPECT_LT(rel(a.friction_power, b.friction_power), kToleranceSensitivity);
  EXPECT_LT(rel(a.leakage, b.leakage), kToleranceSensitivity);
  EXPECT_LT(rel(a.moft_min, b.moft_min), kToleranceSensitivity);
  std::printf("tolerances halved: friction power %.3e, leakage %.3e, min MOFT %.3e (relative)\n",
              rel(a.friction_power, b.friction_power), rel(a.leakage, b.leakage),
              rel(a.moft_min, b.moft_min));
}

TEST(PumpSimulation, RateToleranceLoosensOnlyTheDynamicModelsRates) {
  // dynamics.rate_absolute_tolerance applies to the dynamic model's six rate states: a
  // tighter one takes more steps (measured 16 × 10: see the printout); the quasistatic
  // model, whose four states are positions, is untouched, bit for bit.
  const Means loose = run({"dynamics.rate_absolute_tolerance=1e-3"});
  const Means tight = run({"dynamics.rate_absolute_tolerance=1e-4"});
  ASSERT_EQ(loose.result.status, pg::RunStatus::kConverged) << loose.result.failure;
  ASSERT_EQ(tight.result.status, pg::RunStatus::kConverged) << tight.result.failure;
  const double steps_loose = static_cast<double>(loose.result.integrator.steps);
  const double steps_tight = static_cast<double>(tight.result.integrator.steps);
  std::printf("rate tolerance 1e-3: %.0f steps, 1e-4: %.0f steps\n", steps_loose, steps_tight);
  EXPECT_LT(steps_loose, steps_tight);
  const Means qs_loose =
      run({"dynamics.model=\"quasistatic\"", "dynamics.rate_absolute_tolerance=1e-2"});
  const Means qs_tight =
      run({"dynamics.model=\"quasistatic\"", "dynamics.rate_absolute_tolerance=1e-5"});
  EXPECT_EQ(qs_loose.result.integrator.steps, qs_tight.result.integrator.steps);
  EXPECT_EQ(qs_loose.friction_power, qs_tight.friction_power);
}

TEST(PumpSimulation, CoarseStartReachesThePeriodicStateInFewerRevolutions) {
  // A short cylinder (α_L = 0.5, 38.5 mm), which needs several revolutions from the
  // concentric state and converges slowly (the change shrinks by about 0.67 per revolution),
  // on a mesh finer than the coarse start's 16 × 10.
  const std::vector<std::string> o = {"film.elements_circumferential=24", "film.elements_axial=16",
                                      "dynamics.model=\"quasistatic\"",
                                      "bore.cylinder_length=\"38.5 mm\""};
  auto with = [&](const char* start, const char* tolerance) {
    auto v = o;
    v.push_back(std::string("periodic.start=\"") + start + "\"");
    v.push_back(std::string("periodic.tolerance=") + tolerance);
    return pg::testing::run_baseline_means(v);
  };
  const Means coarse = with("coarse", "0.01");
  const Means concentric = with("concentric", "0.01");
  const Means reference = with("concentric", "0.002");  // nearer the periodic orbit
  ASSERT_EQ(coarse.result.status, pg::RunStatus::kConverged) << coarse.result.failure;
  ASSERT_EQ(concentric.result.status, pg::RunStatus::kConverged) << concentric.result.failure;
  ASSERT_EQ(reference.result.status, pg::RunStatus::kConverged) << reference.result.failure;
  EXPECT_TRUE(coarse.result.coarse_start.used) << coarse.result.coarse_start.note;
  EXPECT_EQ(coarse.result.coarse_start.elements_circumferential, 16);
  EXPECT_FALSE(concentric.result.coarse_start.used);
  // Measured: 3 revolutions against 7.
  EXPECT_LT(coarse.result.revolutions, concentric.result.revolutions);
  // Periodic to ε = 0.01 with a contraction of about 0.67 per revolution (measured
  // 0.64–0.69 from revolution 2 on) leaves the state about ε·0.67/(1 − 0.67) ≈ 2 ε of the
  // clearance from the orbit, which moves these means by up to 2.5 % (measured against the
  // ε = 0.002 run, on friction power and minimum MOFT: coarse start 1.6 % and 1.5 %,
  // concentric start 1.8 % and 1.8 %; a binary that differed by round-off only gave
  // 2.2/2.0 % and 1.1/1.0 %). Both starts must be that close: the coarse start saves
  // revolutions, not accuracy.
  constexpr double kPeriodicAccuracy = 0.025;
  for (const Means* m : {&coarse, &concentric}) {
    EXPECT_LT(rel(m->friction_power, reference.friction_power), kPeriodicAccuracy);
    EXPECT_LT(rel(m->leakage, reference.leakage), kPeriodicAccuracy);
    EXPECT_LT(rel(m->moft_min, reference.moft_min), kPeriodicAccuracy);
    std::printf(
        "start after %d revolutions: friction power %.3e, leakage %.3e, min MOFT %.3e "
        "(relative to the eps = 0.002 run)\n",
        m->result.revolutions, rel(m->friction_power, reference.friction_power),
        rel(m->leakage, reference.leakage), rel(m->moft_min, reference.moft_min));
  }
}

TEST(PumpSimulation, CoarseStartIsSkippedOnACoarseMesh) {
  // 16 × 10: nothing coarser to start from.
  const Means m = run({"dynamics.model=\"quasistatic\"", "periodic.start=\"coarse\""});
  ASSERT_EQ(m.result.status, pg::RunStatus::kConverged);
  EXPECT_FALSE(m.result.coarse_start.used);
  EXPECT_NE(m.result.coarse_start.note.find("not finer"), std::string::npos);
}

// A transient deformation (docs/theory.md) through the whole run: the integrator's steps one
// by one, the history accepted at its steps, each sample's reference recorded as the run
// passes it and its film solved from it afterwards. With
// bodies 1e6 times stiffer than steel (a local bed of 1e−6 nm/MPa: δ ~ 1e−14 m) it must
// reproduce the same bodies with the deformation instant: the same revolutions and the
// means to 1e−3 (both runs stop at the periodic tolerance 0.01, which leaves the means
// uncertain at that level, cf. HalvingTheIntegratorTolerancesChangesTheMeansLittle;
// measured 3.7e−4, 1.2e−4 and 1.7e−5). (Against the rigid run the min MOFT differs by 2.6 %,
// at 100° instead of 83°, for either: two near-equal minima and the same periodic
// tolerance, not the transient term.) The kept revolution's samples step from a history
// (their references are valid), the one at 90° and the first a lag back.
TEST(PumpSimulation, TransientDeformationOfStiffBodiesReproducesTheInstantOne) {
  const std::vector<std::string> stiff = {"elastic.model=\"local\"",
                                          "elastic.bore_compliance=1e-6 nm/MPa",
                                          "elastic.piston_compliance=1e-6 nm/MPa"};
  std::vector<std::string> transient = stiff;
  transient.push_back("elastic.deformation_rate=\"transient\"");
  const Means r = run(stiff);
  const Means t = run(transient);
  ASSERT_EQ(r.result.status, pg::RunStatus::kConverged) << r.result.failure;
  ASSERT_EQ(t.result.status, pg::RunStatus::kConverged) << t.result.failure;
  EXPECT_EQ(t.result.revolutions, r.result.revolutions);
  constexpr double kPeriodicTol = 1e-3;
  EXPECT_LT(rel(t.friction_power, r.friction_power), kPeriodicTol);
  EXPECT_LT(rel(t.leakage, r.leakage), kPeriodicTol);
  EXPECT_LT(rel(t.moft_min, r.moft_min), kPeriodicTol);
  ASSERT_EQ(t.result.samples.size(), 720u);
  ASSERT_EQ(t.result.sample_references.size(), 720u);
  EXPECT_TRUE(r.result.sample_references.empty());
  const auto& ref90 = t.result.sample_references[180];
  ASSERT_TRUE(ref90.valid);
  // elastic.deformation_step's default, 0.5°, at 1500 rpm.
  const double lag = 0.5 * std::numbers::pi / 180.0 / (1500.0 * 2 * std::numbers::pi / 60.0);
  EXPECT_NEAR(t.result.samples[180].time - ref90.time, lag, 1e-9);
  // The kept revolution is not the first, and its start (a restart of the periodic method or
  // the last revolution's end) steps from the history too, a lag back (docs/theory.md).
  ASSERT_GT(t.result.revolutions, 1);
  ASSERT_TRUE(t.result.sample_references[0].valid);
  EXPECT_NEAR(t.result.samples[0].time - t.result.sample_references[0].time, lag, 1e-9);
  std::printf(
      "transient against instant, stiff bodies: friction power %.3e, leakage %.3e, min "
      "MOFT %.3e\n",
      rel(t.friction_power, r.friction_power), rel(t.leakage, r.leakage),
      rel(t.moft_min, r.moft_min));
}
