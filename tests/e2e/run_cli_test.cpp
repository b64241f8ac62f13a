// `pistongap run` end to end on the baseline at a coarse mesh: outputs, their columns,
// partial results on failure, and bad input.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "e2e/run_cli.hpp"

using pg::testing::baseline_case;
using pg::testing::quoted;
using pg::testing::read_file;
using pg::testing::run_cli;
using pg::testing::scratch_dir;

namespace {
// A coarse mesh keeps the e2e runs to seconds; the physics is checked in verification/.
const std::string kCoarse =
    " --set film.elements_circumferential=12 --set film.elements_axial=8 --quiet";

int count_lines(const std::string& s) {
  return static_cast<int>(std::count(s.begin(), s.end(), '\n'));
}
}  // namespace

TEST(RunCli, WritesTimeSeriesSummarySnapshotsAndProvenance) {
  const auto dir = scratch_dir("run-out");
  const auto out = dir / "baseline";
  const auto r = run_cli("run " + quoted(baseline_case()) + kCoarse +
                             " --set 'dynamics.model=\"quasistatic\"' --set "
                             "'periodic.start=\"coarse\"' --out " +
                             quoted(out),
                         dir);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::string csv = read_file(out / "timeseries.csv");
  // The columns of the output table (docs/outputs.md), spelled out: a rename must show here.
  EXPECT_EQ(csv.substr(0, csv.find('\n')),
            "shaft_angle [deg],time [s],gap_length [m],outer_edge [m],inner_edge [m],"
            "axial_velocity [m/s],sliding_velocity [m/s],chamber_pressure [Pa],"
            "eccentricity_x [m],eccentricity_y [m],eccentricity_x_outer [m],"
            "eccentricity_y_outer [m],eccentricity_x_inner [m],eccentricity_y_inner [m],"
            "tilt_x [rad],tilt_y [rad],moft [m],moft_theta [rad],moft_zeta [m],force_x [N],"
            "force_y [N],moment_x [N m],moment_y [N m],contact_force_x [N],"
            "contact_force_y [N],contact_moment_x [N m],contact_moment_y [N m],"
            "friction_force_x [N],friction_force_y [N],friction_force_axial [N],"
            "friction_axial_viscous [N],friction_axial_contact [N],friction_moment_x [N m],"
            "friction_moment_y [N m],power_loss_viscous [W],power_loss_contact [W],"
            "power_loss_total [W],leakage_outer_couette [m^3/s],"
            "leakage_outer_poiseuille [m^3/s],leakage_total [m^3/s],"
            "leakage_inner_couette [m^3/s],leakage_inner_poiseuille [m^3/s],"
            "contact_force [N],contact_area_fraction [1],cavitated_area_fraction [1],"
            "pressure_max [Pa],bore_deformation_max [m],piston_deformation_max [m],"
            "piston_deformation_min [m],viscosity_max [Pa s],viscosity_capped_area_fraction [1],"
            "coupled_iterations [1],swash_reaction [N],constraint_residual [m],"
            "integrator_steps [1]");
  EXPECT_EQ(count_lines(csv), 1 + 720);  // one row per 0.5° of the converged revolution
  const auto s = nlohmann::json::parse(read_file(out / "summary.json"));
  EXPECT_EQ(s["status"], "converged");
  EXPECT_GE(s["revolutions"].get<int>(), 2);
  EXPECT_LT(s["periodic_convergence"]["history"].back()["change"].get<double>(), 0.01);
  // The coarse start was asked for, but the mesh is the coarse start's own: the run starts
  // concentric and says why.
  EXPECT_EQ(s["periodic_convergence"]["start"]["kind"], "concentric");
  EXPECT_EQ(s["periodic_convergence"]["start"]["coarse_run"]["used"], false);
  EXPECT_NE(
      s["periodic_convergence"]["start"]["coarse_run"]["note"].get<std::string>().find("not finer"),
      std::string::npos);
  for (const char* k :
       {"moft", "force_y", "leakage_total", "power_loss_contact", "swash_reaction"}) {
    EXPECT_TRUE(s["statistics"].contains(k)) << k;
    EXPECT_LE(s["statistics"][k]["min"].get<double>(), s["statistics"][k]["mean"].get<double>())
        << k;
    EXPECT_LE(s["statistics"][k]["mean"].get<double>(), s["statistics"][k]["max"].get<double>())
        << k;
  }
  EXPECT_TRUE(s["mixed_lubrication_intervals_deg"].is_array());
  for (const char* k : {"steps", "rhs_evaluations", "jacobian_evaluations", "film_solves",
                        "steps_per_revolution", "film_factorizations", "restarts"}) {
    EXPECT_TRUE(s["solver"].contains(k)) << k;
  }
  EXPECT_GT(s["solver"]["film_solves"].get<long>(), 0);
  EXPECT_GT(s["solver"]["film_factorizations"].get<long>(), 0);
  EXPECT_TRUE(s["solver"]["restarts"].is_array());
  EXPECT_GT(s["wall_time_s"].get<double>(), 0.0);
  EXPECT_EQ(s["pistongap"]["version"], "0.1.0");
  for (const char* f : {"case.resolved.toml", "command.txt", "snapshots/film_0deg.csv",
                        "snapshots/film_90deg_unwrapped.vtu", "snapshots/film_270deg_wrapped.vtu",
                        "snapshots/film_min_moft.csv", "snapshots/film_unwrapped.pvd"}) {
    EXPECT_TRUE(std::filesystem::exists(out / f)) << f;
  }
  // The resolved case reproduces the run's inputs, overrides included.
  const std::string resolved = read_file(out / "case.resolved.toml");
  EXPECT_NE(resolved.find("model = \"quasistatic\""), std::string::npos);
  EXPECT_NE(resolved.find("elements_circumferential = 12"), std::string::npos);
}

TEST(RunCli, NotPeriodicKeepsResultsAndExitsNonZero) {
  const auto dir = scratch_dir("run-notperiodic");
  const auto out = dir / "o";
  const auto r = run_cli(
      "run " + quoted(baseline_case()) + kCoarse +
          " --set 'dynamics.model=\"quasistatic\"' --set periodic.max_revolutions=1 --out " +
          quoted(out),
      dir);
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("not periodic"), std::string::npos) << r.err;
  const auto s = nlohmann::json::parse(read_file(out / "summary.json"));
  EXPECT_EQ(s["status"], "not periodic");
  EXPECT_NE(s["failure"].get<std::string>().find("within 1 revolutions"), std::string::npos);
  EXPECT_EQ(count_lines(read_file(out / "timeseries.csv")), 1 + 720);
  // The diagnosis names what it saw, and the last revolutions are kept.
  EXPECT_TRUE(s["periodic"]["diagnosis"]["kind"].is_string());
  EXPECT_FALSE(s["periodic"]["diagnosis"]["text"].get<std::string>().empty());
  EXPECT_EQ(count_lines(read_file(out / "last_revolutions.csv")), 1 + 720);
}

// The coarse start's mesh is a case key (a mesh study starts its fine run from the coarser
// run's periodic state): the coarse run is on that mesh, its state is used, and the summary
// says so; with periodic.max_revolutions = 1, the fine mesh's one revolution from the coarse
// orbit.
TEST(RunCli, CoarseStartRunsOnTheConfiguredMesh) {
  const auto dir = scratch_dir("run-coarse-mesh");
  const auto out = dir / "o";
  const auto r = run_cli("run " + quoted(baseline_case()) + kCoarse +
                             " --set 'dynamics.model=\"quasistatic\"' --set "
                             "'periodic.start=\"coarse\"' --set "
                             "periodic.coarse_elements_circumferential=8 --set "
                             "periodic.coarse_elements_axial=4 --set "
                             "periodic.max_revolutions=1 --out " +
                             quoted(out),
                         dir);
  // One revolution of the case's mesh: not periodic (exit 1), its samples written.
  ASSERT_EQ(r.exit_code, 1) << r.err;
  const auto s = nlohmann::json::parse(read_file(out / "summary.json"));
  EXPECT_EQ(s["status"], "not periodic");
  EXPECT_EQ(s["revolutions"], 1);
  const auto& cr = s["periodic_convergence"]["start"]["coarse_run"];
  EXPECT_EQ(s["periodic_convergence"]["start"]["kind"], "coarse");
  EXPECT_EQ(cr["used"], true) << cr.dump(2);
  EXPECT_EQ(cr["elements_circumferential"], 8);
  EXPECT_EQ(cr["elements_axial"], 4);
  // periodic.max_revolutions bounds the case's own mesh: the coarse run still became
  // periodic (it needs 2 or more revolutions from the concentric start).
  EXPECT_EQ(cr["status"], "converged") << cr.dump(2);
  EXPECT_GE(cr["revolutions"].get<int>(), 2);
}

TEST(RunCli, ShootingPrintsAndWritesMethodWorkMultipliersAndVerdict) {
  const auto dir = scratch_dir("run-shooting");
  const auto out = dir / "o";
  const std::string coarse = " --set film.elements_circumferential=12 --set film.elements_axial=8";
  const auto r = run_cli("run " + quoted(baseline_case()) + coarse +
                             " --set 'periodic.method=\"shooting\"' --out " + quoted(out),
                         dir);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("periodic: shooting"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("Newton iterations"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("Floquet multipliers of the monodromy matrix"), std::string::npos) << r.out;
  const auto s = nlohmann::json::parse(read_file(out / "summary.json"));
  const auto& p = s["periodic"];
  EXPECT_EQ(p["method"], "shooting");
  EXPECT_GE(p["newton_iterations"].get<int>(), 1);
  EXPECT_EQ(p["sensitivity_revolutions"].get<int>(), s["revolutions"].get<int>());
  EXPECT_EQ(p["stability"]["source"], "monodromy");
  EXPECT_EQ(p["stability"]["multipliers"].size(), 12u);  // the dynamic model's 12 states
  // Sorted by modulus, and the verdict follows the largest (docs/theory.md).
  const auto& m = p["stability"]["multipliers"];
  for (std::size_t i = 1; i < m.size(); ++i) {
    EXPECT_LE(m[i]["modulus"].get<double>(), m[i - 1]["modulus"].get<double>());
  }
  const double top = m[0]["modulus"].get<double>();
  EXPECT_EQ(p["stability"]["verdict"], top < 0.99   ? "stable"
                                       : top > 1.01 ? "unstable"
                                                    : "marginal");
  EXPECT_EQ(s["status"], top > 1.01 ? "periodic unstable" : "converged");
}

TEST(RunCli, FailureMidwayKeepsWhatWasComputedAndSaysWhere) {
  const auto dir = scratch_dir("run-fail");
  const auto out = dir / "o";
  // The paper's MEBDF minimum step is too large for CVODE's start from the concentric pose.
  const auto r = run_cli("run " + quoted(baseline_case()) + kCoarse +
                             " --set dynamics.min_step=\"1e-7 s\" --out " + quoted(out),
                         dir);
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("failed"), std::string::npos) << r.err;
  const auto s = nlohmann::json::parse(read_file(out / "summary.json"));
  EXPECT_EQ(s["status"], "failed");
  EXPECT_NE(s["failure"].get<std::string>().find("shaft angle"), std::string::npos) << s["failure"];
  EXPECT_GE(count_lines(read_file(out / "timeseries.csv")), 2);  // the samples it had
}

TEST(RunCli, BadInputWritesNothing) {
  const auto dir = scratch_dir("run-bad");
  const auto r = run_cli("run " + quoted(baseline_case()) +
                             " --set bore.clearance=\"-1 um\" --out " + quoted(dir / "o"),
                         dir);
  EXPECT_EQ(r.exit_code, 3);
  EXPECT_NE(r.err.find("bore.clearance"), std::string::npos);
  EXPECT_FALSE(std::filesystem::exists(dir / "o"));
}

TEST(BenchCli, PrintsPerRevolutionCounts) {
  const auto dir = scratch_dir("bench");
  const auto r = run_cli("bench " + quoted(baseline_case()) +
                             " --set film.elements_circumferential=12 --set film.elements_axial=8"
                             " --set 'dynamics.model=\"quasistatic\"'",
                         dir);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  for (const char* k : {"steps per revolution", "film solves per revolution", "time per film solve",
                        "time per revolution", "converged"}) {
    EXPECT_NE(r.out.find(k), std::string::npos) << k << "\n" << r.out;
  }
}

// --rigid-reference times the same case again with rigid bodies, constant viscosity and a
// Newtonian shear and prints the ratios (the issue-17 speed bound is stated against that
// run). A Roelands case, so that the reference's overrides change something.
TEST(BenchCli, RigidReferencePrintsTheRatios) {
  const auto dir = scratch_dir("bench-ref");
  const auto r = run_cli("bench " + quoted(baseline_case()) +
                             " --set film.elements_circumferential=12 --set film.elements_axial=8"
                             " --set 'dynamics.model=\"quasistatic\"'"
                             " --set 'fluid.viscosity_law=\"roelands\"' --rigid-reference",
                         dir);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto ref = r.out.find("rigid reference in the same sitting");
  ASSERT_NE(ref, std::string::npos) << r.out;
  EXPECT_NE(r.out.find("fluid.viscosity_law=\"constant\"", ref), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("converged", ref), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("case / rigid reference     wall time"), std::string::npos) << r.out;
  // A bad override is refused before anything is timed.
  const auto bad = run_cli(
      "bench " + quoted(baseline_case()) + " --set bore.clearance=\"-1 um\" --rigid-reference",
      dir);
  EXPECT_EQ(bad.exit_code, 3);
  EXPECT_NE(bad.err.find("bore.clearance"), std::string::npos);
  EXPECT_EQ(bad.out.find("status"), std::string::npos) << bad.out;
}

// The quasistatic model with a coupled film (local bodies): its force balance is closed to
// elastic.tolerance, the accuracy of the coupled film's loads, not to the rigid film's 1e-8
// (with that, the balance stalled at 1.4e-7 of the load scale and the run failed at 0°).
// The run does not complete a revolution yet (issue 17: the coupled film solve itself
// fails near 100° at 40 × 40, docs/results-ehd.md); it must get past the first 30°.
TEST(RunCli, QuasistaticCoupledFilmClosesItsBalanceToTheCoupledTolerance) {
  const auto dir = scratch_dir("run-qs-coupled");
  const auto out = dir / "o";
  const auto r = run_cli("run " + quoted(baseline_case()) + kCoarse +
                             " --set 'dynamics.model=\"quasistatic\"' --set "
                             "'elastic.model=\"local\"' --set periodic.max_revolutions=1 --out " +
                             quoted(out),
                         dir);
  const auto s = nlohmann::json::parse(read_file(out / "summary.json"));
  const int rows = count_lines(read_file(out / "timeseries.csv")) - 1;
  EXPECT_GE(rows, 61) << s.dump(2);  // 0° to 30° at 0.5°
  // The coupled solves' counts (docs/user-guide.md, summary.json → solver.coupled): every
  // solve takes at least one evaluation; the local bed has no secant predictor.
  const auto& counts = s["solver"]["coupled"];
  ASSERT_TRUE(counts.is_object()) << s["solver"].dump(2);
  const auto solves = counts["solves"].get<long>();
  const auto evaluations = counts["evaluations"].get<long>();
  EXPECT_GT(solves, 0);
  EXPECT_GE(evaluations, solves);
  EXPECT_DOUBLE_EQ(counts["evaluations_per_solve"].get<double>(),
                   static_cast<double>(evaluations) / static_cast<double>(solves));
  EXPECT_EQ(counts["predicted"].get<long>(), 0);
  if (r.exit_code != 0) {
    EXPECT_EQ(s["status"], "failed");
    EXPECT_NE(s["failure"].get<std::string>().find("deg"), std::string::npos);
  }
}
