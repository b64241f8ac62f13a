// `pistongap film` end to end: outputs, their contents, and bad pose files.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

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
