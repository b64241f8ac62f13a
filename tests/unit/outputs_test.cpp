// The output table (sim/outputs.hpp) and the files generated from it.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <memory>
#include <numbers>
#include <set>
#include <string>

#include <nlohmann/json.hpp>

#include "core/error.hpp"
#include "core/run_status.hpp"
#include "film/film_solver.hpp"
#include "io/loader.hpp"
#include "sim/outputs.hpp"
#include "sim/recorder.hpp"
#include "sim/simulation.hpp"
#include "test_support.hpp"

namespace sim = pg::sim;

TEST(Outputs, DocsAndPythonSchemaAreGeneratedFromTheTable) {
  // docs/outputs.md and the plotting package's outputs.json are regenerated
  // (pistongap output-reference [--json]) whenever the table changes.
  EXPECT_EQ(pg::testing::read_file(pg::testing::source_dir() / "docs" / "outputs.md"),
            sim::outputs_markdown())
      << "run: ./build/release/pistongap output-reference > docs/outputs.md";
  EXPECT_EQ(
      pg::testing::read_file(pg::testing::source_dir() / "python" / "pistongap" / "outputs.json"),
      sim::outputs_json())
      << "run: ./build/release/pistongap output-reference --json > "
         "python/pistongap/outputs.json";
}

TEST(Outputs, NamesAreUniqueAndEveryQuantityAppearsSomewhere) {
  std::set<std::string> names;
  for (const auto& q : sim::output_quantities()) {
    EXPECT_TRUE(names.insert(std::string(q.name)).second) << "duplicate name " << q.name;
    EXPECT_NE(q.uses, 0u) << q.name << " appears nowhere";
    EXPECT_FALSE(q.unit.empty()) << q.name;
    EXPECT_FALSE(q.description.empty()) << q.name;
    // A sweep index statistic is one of summary.json's statistics, which exist only for the
    // time-series quantities.
    if (q.uses & (sim::kIndexMin | sim::kIndexMean | sim::kIndexMax)) {
      EXPECT_TRUE(q.uses & sim::kTimeSeries) << q.name;
    }
  }
  EXPECT_THROW(sim::output_quantity("ecc_x_com"), std::out_of_range);  // renamed
  EXPECT_EQ(sim::output_quantity("leakage_total").unit, "m^3/s");
}

TEST(Outputs, AccessorsReadTheFieldsTheyName) {
  pg::film::FilmState s;
  s.outer_edge = -0.01;
  s.inner_edge = 0.02;
  s.ecc_x = 1e-6;
  s.tilt_y = 1e-4;
  pg::film::FilmLoads l;
  l.leakage_outer_couette = 2.0;
  l.leakage_outer_poiseuille = 3.0;
  l.power_loss_viscous = 5.0;
  l.power_loss_contact = 7.0;
  const auto snap = sim::film_snapshot(s, l);
  EXPECT_EQ(sim::output_quantity("leakage_total").value(snap), 5.0);
  EXPECT_EQ(sim::output_quantity("power_loss_total").value(snap), 12.0);
  // e_x(ζ) = e_x + ζ θ_y at the outer edge: 1e-6 − 0.01 · 1e-4 = 0.
  EXPECT_NEAR(sim::output_quantity("eccentricity_x_outer").value(snap), 0.0, 1e-20);
  EXPECT_NEAR(sim::output_quantity("eccentricity_x_inner").value(snap), 3e-6, 1e-20);
}

TEST(Outputs, RunStatusesRoundTrip) {
  for (const pg::RunStatus s : pg::kAllRunStatuses) {
    EXPECT_EQ(pg::parse_run_status(pg::to_string(s)), s);
  }
  EXPECT_FALSE(pg::parse_run_status("convergd").has_value());
  const auto j = nlohmann::json::parse(sim::outputs_json());
  EXPECT_EQ(j["exit_codes"]["invalid_input"], pg::kExitInvalidInput);
  EXPECT_EQ(j["run_statuses"].size(), pg::kAllRunStatuses.size());
}

// A field snapshot whose film solve fails (a cold coupled solve can, where the run's warm
// ones converged: the 80 × 80 EHD baseline's minimum-MOFT pose, 2026-12-24) is recorded in
// the summary with the reason; the time series and the rest of the folder stay. Until then
// the exception reached the folder's commit, which kept a failure record without samples.
// Here the coupled solve is allowed one iteration (elastic.max_iterations = 1), which a
// cold solve of a loaded pose cannot converge in.
TEST(Outputs, ASnapshotWhoseFilmSolveFailsIsRecordedAndTheTimeSeriesKept) {
  const pg::io::Case c =
      pg::io::load_case(pg::testing::baseline_case(),
                        {"elastic.model=\"local\"", "fluid.viscosity_law=\"roelands\"",
                         "elastic.max_iterations=1", "output.snapshot_angles=[]"})
          .value;
  const auto model = std::make_shared<const pg::film::FilmModel>(c);
  sim::RunResult r;
  r.status = pg::RunStatus::kConverged;
  r.revolutions = 1;
  for (int k = 0; k < 2; ++k) {
    pg::dynamics::PistonSnapshot snap;
    snap.shaft_angle = (90.0 + k) * std::numbers::pi / 180.0;
    snap.film = model->nominal_state(snap.shaft_angle);
    snap.film.ecc_x = 6e-6;
    snap.film.ecc_y = -8e-6;
    snap.film.tilt_x = 2e-4;
    snap.loads.moft = k == 0 ? 2e-6 : 1e-6;  // the minimum MOFT at the second sample
    r.samples.push_back(snap);
  }
  const auto dir = pg::testing::scratch_dir("failed-snapshot");
  nlohmann::ordered_json summary;
  ASSERT_NO_THROW(summary = sim::write_run_folder(dir, c, r, model, {"case.toml", "run"}));
  EXPECT_EQ(summary["status"], "converged");
  ASSERT_EQ(summary["snapshots"].size(), 1u);
  EXPECT_EQ(summary["snapshots"][0]["label"], "min_moft");
  EXPECT_NE(summary["snapshots"][0]["error"].get<std::string>().find("did not converge"),
            std::string::npos);
  EXPECT_NE(summary["snapshots_note"].get<std::string>().find("1 of 1"), std::string::npos);
  const std::string series = pg::testing::read_file(dir / "timeseries.csv");
  EXPECT_EQ(std::count(series.begin(), series.end(), '\n'), 3);  // header and both samples
  EXPECT_FALSE(std::filesystem::exists(dir / "snapshots" / "film_min_moft.csv"));
  std::filesystem::remove_all(dir);
}
