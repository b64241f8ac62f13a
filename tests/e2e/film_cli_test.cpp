// `pistongap film` end to end: outputs, their contents, and bad pose files.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "e2e/run_cli.hpp"

using pg::testing::baseline_case;
using pg::testing::quoted;
using pg::testing::read_file;
using pg::testing::run_cli;
using pg::testing::scratch_dir;

namespace {
const std::filesystem::path kPose = pg::testing::source_dir() / "cases" / "example_pose.toml";
}  // namespace

TEST(FilmCli, ExamplePoseWritesJsonCsvAndVtu) {
  const auto dir = scratch_dir("film-out");
  const auto out = dir / "result";
  const auto r = run_cli("film " + quoted(baseline_case()) + " " + quoted(kPose) + " --out " +
                             quoted(out) + " --json " + quoted(dir / "r.json"),
                         dir);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  for (const char* f : {"results.json", "fields.csv", "film_unwrapped.vtu", "film_wrapped.vtu",
                        "case.resolved.toml", "pose.toml", "command.txt"}) {
    EXPECT_TRUE(std::filesystem::exists(out / f)) << f;
  }
  const auto j = nlohmann::json::parse(read_file(dir / "r.json"));
  EXPECT_EQ(j, nlohmann::json::parse(read_file(out / "results.json")));
  // Every key the issue lists, each with a unit.
  for (const char* key : {"force_x",
                          "force_y",
                          "moment_x",
                          "moment_y",
                          "friction_force_x",
                          "friction_force_y",
                          "friction_force_axial",
                          "friction_axial_viscous",
                          "friction_axial_contact",
                          "friction_moment_x",
                          "friction_moment_y",
                          "leakage_outer_poiseuille",
                          "leakage_outer_couette",
                          "leakage_inner_poiseuille",
                          "leakage_inner_couette",
                          "power_loss_viscous",
                          "power_loss_contact",
                          "moft",
                          "moft_theta",
                          "moft_zeta",
                          "contact_force",
                          "contact_area_fraction",
                          "cavitated_area_fraction",
                          "pressure_max",
                          "gap_length"}) {
    ASSERT_TRUE(j["results"].contains(key)) << key;
    EXPECT_TRUE(j["results"][key].is_number()) << key;
    EXPECT_TRUE(j["units"].contains(key)) << key;
  }
  EXPECT_EQ(j["units"]["force_x"], "N");
  EXPECT_EQ(j["units"]["leakage_outer_poiseuille"], "m^3/s");
  // The example pose: 37° after ODC, the ILE at the piston end (33 mm), p_DC = 16 MPa.
  EXPECT_NEAR(j["state"]["inner_edge"].get<double>(), 0.033, 1e-12);
  EXPECT_NEAR(j["state"]["chamber_pressure"].get<double>(), 16e6, 1e-6);
  // MOFT in closed form: e at the ILE = (2, −4 − 33e-3·1e-4·1e6) µm = (2, −7.3) µm.
  EXPECT_NEAR(j["results"]["moft"].get<double>(), 15e-6 - std::hypot(2e-6, 7.3e-6), 1e-12);
  // Couette leakage −πDcv/2 at the concentric-equivalent mean gap (h_T → h for H ≳ 3).
  const double v = j["state"]["axial_velocity"].get<double>();
  EXPECT_NEAR(j["results"]["leakage_outer_couette"].get<double>(), -M_PI * 16e-3 * 15e-6 * v / 2,
              1e-3 * 3e-7);
  // CSV: header with units, one row per gap node.
  const std::string csv = read_file(out / "fields.csv");
  EXPECT_EQ(csv.substr(0, csv.find('\n')),
            "theta [rad],zeta [m],h [m],p [Pa],p_contact [Pa],p_total [Pa],cavitated [1],"
            "delta_bore [m],delta_piston [m]");
  const int rows = j["solver"]["rows_in_gap"].get<int>();
  const int around = j["solver"]["elements_circumferential"].get<int>();
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 1 + rows * around);
  // VTU: the arrays named in the docs.
  const std::string vtu = read_file(out / "film_unwrapped.vtu");
  for (const std::string& name :
       std::vector<std::string>{"Name=\"h\"", "Name=\"p\"", "Name=\"p_contact\"",
                                "Name=\"p_total\"", "Name=\"cavitated\"",
                                "NumberOfPoints=\"" + std::to_string(rows * (around + 1)) + "\""}) {
    EXPECT_NE(vtu.find(name), std::string::npos) << name;
  }
  EXPECT_NE(r.out.find("MOFT"), std::string::npos);
}

TEST(FilmCli, PoseOverridesAndCaseOverrides) {
  const auto dir = scratch_dir("film-override");
  pg::testing::write_file(
      dir / "pose.toml",
      "[pose]\nshaft_angle = \"90 deg\"\nouter_edge = \"-10 mm\"\ninner_edge = \"20 mm\"\n"
      "axial_velocity = \"0 m/s\"\nsliding_velocity = \"0 m/s\"\nchamber_pressure = \"10 MPa\"\n");
  const auto r = run_cli(
      "film " + quoted(baseline_case()) + " " + quoted(dir / "pose.toml") +
          " --set 'surfaces.piston_roughness=\"0 um\"' --set surfaces.bore_roughness=\"0 um\"" +
          " --json " + quoted(dir / "r.json"),
      dir);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(read_file(dir / "r.json"));
  EXPECT_DOUBLE_EQ(j["results"]["gap_length"].get<double>(), 0.030);
  // Concentric Poiseuille: Q = π D c³ Δp / (12 μ L), exact for this mesh (docs/verification.md).
  const double expected = M_PI * 16e-3 * std::pow(15e-6, 3) * 10e6 / (12 * 0.03 * 0.030);
  EXPECT_NEAR(j["results"]["leakage_outer_poiseuille"].get<double>(), expected, 1e-9 * expected);
}

TEST(FilmCli, BadPoseFilesAreRejected) {
  const auto dir = scratch_dir("film-bad");
  struct Bad {
    std::string text;
    std::string expected;
  };
  const Bad bad[] = {
      {"[pose]\neccentricity_x = \"1 um\"\n", "pose.shaft_angle: missing required key"},
      {"[pose]\nshaft_angle = 37\n", "pose.shaft_angle: 37 has no unit"},
      {"[pose]\nshaft_angle = \"37 deg\"\neccentricity_x = \"2 deg\"\n",
       "pose.eccentricity_x: \"2 deg\" is an angle, but pose.eccentricity_x is a length"},
      {"[pose]\nshaft_angle = \"37 deg\"\neccentricty_x = \"2 um\"\n",
       "pose.eccentricty_x: unknown key; did you mean \"pose.eccentricity_x\"?"},
      {"[pose]\nshaft_angle = \"37 deg\"\nouter_edge = \"-50 mm\"\n",
       "pose.outer_edge, pose.inner_edge: the edges"},
      {"[pose]\nshaft_angle = \"37 deg\"\neccentricity_x = \"1 m\"\n",
       "pose.eccentricity_x, pose.eccentricity_y, pose.tilt_x, pose.tilt_y: the piston axis lies"},
      {"[pose]\nshaft_angle = \"37 deg\"\nchamber_pressure = \"1e300 MPa\"\n",
       "pose.chamber_pressure: value out of range"},
      {"[pose]\nshaft_angle = \"37 deg\"\nouter_edge = \"1e308 km\"\n",
       "pose.outer_edge: value out of range"},
      {"shaft_angle = \"37 deg\"\n", "missing [pose] table"},
      {"[pose\n", "TOML syntax error"},
  };
  for (const auto& b : bad) {
    pg::testing::write_file(dir / "pose.toml", b.text);
    const auto r = run_cli("film " + quoted(baseline_case()) + " " + quoted(dir / "pose.toml") +
                               " --out " + quoted(dir / "o"),
                           dir);
    EXPECT_EQ(r.exit_code, 3) << b.text << r.err;
    EXPECT_NE(r.err.find(b.expected), std::string::npos)
        << "expected: " << b.expected << "\ngot: " << r.err;
    EXPECT_FALSE(std::filesystem::exists(dir / "o")) << "no results may be written for bad input";
  }
  const auto missing =
      run_cli("film " + quoted(baseline_case()) + " " + quoted(dir / "none.toml"), dir);
  EXPECT_EQ(missing.exit_code, 3);
  EXPECT_NE(missing.err.find("cannot open pose file"), std::string::npos);
}

// The result-folder contract holds for `film --out` too (docs/user-guide.md): a second
// write into the folder is refused, --overwrite replaces it whole.
TEST(FilmCli, OutFolderIsRefusedThenReplacedWithOverwrite) {
  const auto dir = scratch_dir("film-overwrite");
  const auto out = dir / "film";
  const std::string args =
      "film " + quoted(baseline_case()) + " " + quoted(kPose) + " --out " + quoted(out);
  ASSERT_EQ(run_cli(args, dir).exit_code, 0);
  pg::testing::write_file(out / "stale.txt", "of an older run\n");
  const auto refused = run_cli(args, dir);
  EXPECT_EQ(refused.exit_code, 3);
  EXPECT_NE(refused.err.find("already holds a result; pass --overwrite"), std::string::npos)
      << refused.err;
  EXPECT_TRUE(refused.out.empty()) << "nothing printed before the refusal: " << refused.out;
  EXPECT_TRUE(std::filesystem::exists(out / "stale.txt"));
  const auto replaced = run_cli(args + " --overwrite", dir);
  EXPECT_EQ(replaced.exit_code, 0) << replaced.err;
  EXPECT_FALSE(std::filesystem::exists(out / "stale.txt")) << "replaced whole";
  EXPECT_TRUE(std::filesystem::exists(out / "results.json"));
}

namespace {
// The rows of a path.csv (after its header), each split at the commas.
std::vector<std::vector<double>> csv_rows(const std::string& csv) {
  std::vector<std::vector<double>> rows;
  std::istringstream in(csv);
  std::string line;
  std::getline(in, line);  // header
  while (std::getline(in, line)) {
    std::vector<double> row;
    std::istringstream cells(line);
    std::string cell;
    while (std::getline(cells, cell, ',')) row.push_back(std::stod(cell));
    rows.push_back(row);
  }
  return rows;
}

std::string pose_37deg(const std::string& ex, const std::string& ey, const std::string& ey_rate) {
  return "[pose]\nshaft_angle = \"37 deg\"\neccentricity_x = \"" + ex + "\"\neccentricity_y = \"" +
         ey + "\"\ntilt_x = \"1e-4 rad\"\neccentricity_y_rate = \"" + ey_rate + "\"\n";
}
}  // namespace

// `film --from A --steps N B`: N + 1 solves on the line from A to B. Every row is the film of
// its pose: a rigid film solve is a direct one, so a row matches a separate `film` of the
// interpolated pose to round-off (1e−9 relative allows the sums' order); the last row is the
// folder's results.json.
TEST(FilmCli, PathFromAPoseSolvesEveryStepOnTheLineToTheOther) {
  const auto dir = scratch_dir("film-path");
  pg::testing::write_file(dir / "a.toml", pose_37deg("2 um", "-4 um", "0 m/s"));
  pg::testing::write_file(dir / "b.toml", pose_37deg("6 um", "-8 um", "-2e-3 m/s"));
  pg::testing::write_file(dir / "mid.toml", pose_37deg("4 um", "-6 um", "-1e-3 m/s"));
  const auto out = dir / "path";
  const auto r =
      run_cli("film " + quoted(baseline_case()) + " " + quoted(dir / "b.toml") + " --from " +
                  quoted(dir / "a.toml") + " --steps 4 --out " + quoted(out),
              dir);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("film path from"), std::string::npos) << r.out;
  const std::string csv = read_file(out / "path.csv");
  EXPECT_EQ(csv.substr(0, csv.find('\n')),
            "step,lambda,solves,force_x [N],force_y [N],moment_x [N m],moment_y [N m],"
            "friction_moment_x [N m],friction_moment_y [N m],pressure_max [Pa],moft [m],"
            "piston_deformation_min [m],piston_deformation_max [m],bore_deformation_max [m]");
  const auto rows = csv_rows(csv);
  ASSERT_EQ(rows.size(), 5U);
  for (std::size_t k = 0; k < rows.size(); ++k) {
    EXPECT_EQ(rows[k][0], static_cast<double>(k));
    EXPECT_DOUBLE_EQ(rows[k][1], 0.25 * static_cast<double>(k));
  }
  auto single = [&](const char* pose) {
    const auto s = run_cli("film " + quoted(baseline_case()) + " " + quoted(dir / pose) +
                               " --json " + quoted(dir / "single.json"),
                           dir);
    EXPECT_EQ(s.exit_code, 0) << s.err;
    return nlohmann::json::parse(read_file(dir / "single.json"))["results"];
  };
  const auto end = nlohmann::json::parse(read_file(out / "results.json"));
  EXPECT_EQ(end["path"]["completed"], 4);
  const struct {
    std::size_t row;
    nlohmann::json results;
  } checks[] = {{0, single("a.toml")}, {2, single("mid.toml")}, {4, end["results"]}};
  for (const auto& c : checks) {
    const int column = 3;  // force_x, then force_y, moment_x, moment_y
    const char* names[] = {"force_x", "force_y", "moment_x", "moment_y"};
    for (int i = 0; i < 4; ++i) {
      const double expected = c.results[names[i]].get<double>();
      EXPECT_NEAR(rows[c.row][static_cast<std::size_t>(column + i)], expected,
                  1e-9 * std::abs(expected) + 1e-12)
          << "row " << c.row << " " << names[i];
    }
  }
  // Rows differ: the path moves (the film force grows with e_y and the squeeze rate).
  EXPECT_GT(std::abs(rows[4][4] - rows[0][4]), 1.0);
  EXPECT_TRUE(std::filesystem::exists(out / "from_pose.toml"));
  // --steps needs --from (usage, exit 2).
  EXPECT_EQ(
      run_cli("film " + quoted(baseline_case()) + " " + quoted(dir / "b.toml") + " --steps 3", dir)
          .exit_code,
      2);
}

// A path whose step fails ends the command (exit 1), naming the step; the folder keeps the
// completed rows and says "failed". With a budget of three evaluations per coupled solve the
// local bed's start pose converges (3) and the loaded end (e_y = −12 µm, squeezing) does not.
TEST(FilmCli, AFailedPathStepEndsTheCommandAndKeepsTheCompletedRows) {
  const auto dir = scratch_dir("film-path-fail");
  pg::testing::write_file(dir / "a.toml", pose_37deg("2 um", "-4 um", "0 m/s"));
  pg::testing::write_file(dir / "b.toml", pose_37deg("6 um", "-12 um", "-2e-3 m/s"));
  const auto out = dir / "path";
  const auto r =
      run_cli("film " + quoted(baseline_case()) + " " + quoted(dir / "b.toml") + " --from " +
                  quoted(dir / "a.toml") + " --steps 3 --out " + quoted(out) +
                  " --set 'elastic.model=\"local\"'" + " --set elastic.max_iterations=3",
              dir);
  EXPECT_EQ(r.exit_code, 1) << r.err;
  const auto j = nlohmann::json::parse(read_file(out / "results.json"));
  EXPECT_EQ(j["status"], "failed");
  const int completed = j["path"]["completed"].get<int>();
  EXPECT_GE(completed, 1) << "the start pose converges in three evaluations";
  EXPECT_LT(completed, 3);
  EXPECT_NE(r.err.find("step " + std::to_string(completed) + " of 3 (lambda = "), std::string::npos)
      << r.err;
  EXPECT_NE(r.err.find("failed: coupled film solve"), std::string::npos) << r.err;
  EXPECT_EQ(csv_rows(read_file(out / "path.csv")).size(), static_cast<std::size_t>(completed));
  EXPECT_FALSE(std::filesystem::exists(out / "fields.csv")) << "no fields of an unsolved film";
}
