// The catalogue of bad input: each kind of mistake gets a message that names the key and the
// reason, exit code 3 (invalid input), and nothing on stdout (no half-written results).
#include <gtest/gtest.h>

#include <functional>

#include "e2e/run_cli.hpp"

using pg::testing::replace_once;

namespace {

constexpr int kExitInvalidInput = 3;

struct BadCase {
  std::string name;
  // Makes the case text (from the baseline) and any extra files in the scratch folder.
  std::function<std::string(const std::string& baseline, const std::filesystem::path& dir)> make;
  std::string extra_args;             // appended after the case path
  std::vector<std::string> expected;  // substrings of stderr
};

std::string edit(const std::string& base, const std::string& from, const std::string& to) {
  return replace_once(base, from, to);
}

std::string table_case(const std::string& base, const std::filesystem::path& dir,
                       const std::string& csv) {
  pg::testing::write_file(dir / "p.csv", csv);
  return edit(base, "model = \"profile\"", "model = \"table\"\ntable = \"p.csv\"");
}

std::vector<BadCase> catalogue() {
  using P = std::filesystem::path;
  return {
      {"UnknownKey",
       [](auto& b, const P&) {
         return edit(b, "radius = \"8 mm\"", "radius = \"8 mm\"\nraduis = \"8 mm\"");
       },
       "",
       {"piston.raduis: unknown key; did you mean \"piston.radius\"?"}},
      {"UnknownTable",
       [](auto& b, const P&) { return b + "\n[pistn]\nradius = \"8 mm\"\n"; },
       "",
       {"pistn: unknown table; did you mean \"piston\"?"}},
      {"NumberWithoutUnit",
       [](auto& b, const P&) { return edit(b, "radius = \"8 mm\"", "radius = 8"); },
       "",
       {"piston.radius: 8 has no unit; a length needs one, e.g. \"8 mm\""}},
      {"StringWithoutUnit",
       [](auto& b, const P&) {
         return edit(b, "viscosity = \"0.03 Pa s\"", "viscosity = \"0.03\"");
       },
       "",
       {"fluid.viscosity: \"0.03\" has no unit; a dynamic viscosity needs one"}},
      {"WrongUnit",
       [](auto& b, const P&) { return edit(b, "tilt = \"12 deg\"", "tilt = \"12 mm\""); },
       "",
       {"pump.tilt: \"12 mm\" is a length, but pump.tilt is an angle"}},
      {"UnknownUnit",
       [](auto& b, const P&) {
         return edit(b, "viscosity = \"0.03 Pa s\"", "viscosity = \"0.03 Pas\"");
       },
       "",
       {"fluid.viscosity: cannot read \"0.03 Pas\": unknown unit \"Pas\""}},
      {"NegativeClearance",
       [](auto& b, const P&) {
         return edit(b, "clearance = \"0.015 mm\"", "clearance = \"-0.015 mm\"");
       },
       "",
       {"bore.clearance: -15 um is out of range: it must be > 0 um"}},
      {"ClearanceNotSmall",
       [](auto& b, const P&) {
         return edit(b, "clearance = \"0.015 mm\"", "clearance = \"0.9 mm\"");
       },
       "",
       {"bore.clearance: 900 um is not small against piston.radius"}},
      {"WrongTypeForInteger",
       [](auto& b, const P&) {
         return edit(b, "elements_axial = 40", "elements_axial = \"forty\"");
       },
       "",
       {"film.elements_axial: expected an integer (e.g. 40), got a string"}},
      {"FloatForInteger",
       [](auto& b, const P&) { return edit(b, "elements_axial = 40", "elements_axial = 40.5"); },
       "",
       {"film.elements_axial: expected an integer", "got a floating-point number"}},
      {"TooFewElements",
       [](auto& b, const P&) { return edit(b, "elements_axial = 40", "elements_axial = 1"); },
       "",
       {"film.elements_axial: 1 is out of range: it must be ≥ 2 and ≤ 4000"}},
      {"GradingOnSnappedMesh",
       [](auto& b, const P&) { return edit(b, "mesh = \"mapped\"", "mesh = \"snapped\""); },
       "",
       {"film.edge_grading: clusters the rows of the mapped mesh only"}},
      {"GradingOutOfRange",
       [](auto& b, const P&) { return edit(b, "edge_grading = 0.9", "edge_grading = 1.0"); },
       "",
       {"film.edge_grading: 1 is out of range"}},
      {"RateToleranceOutOfRange",
       [](auto& b, const P&) {
         return edit(b, "model = \"dynamic\"",
                     "model = \"dynamic\"\nrate_absolute_tolerance = 0.5");
       },
       "",
       {"dynamics.rate_absolute_tolerance: 0.5 is out of range"}},
      {"FloorOutOfRange",
       [](auto& b, const P&) {
         return edit(b, "cavitation = \"reynolds\"",
                     "cavitation = \"reynolds\"\nthickness_floor_roughness = -1");
       },
       "",
       {"film.thickness_floor_roughness: -1 is out of range"}},
      {"ColumnGradingOutOfRange",
       [](auto& b, const P&) {
         return edit(b, "circumferential_grading = 0.5", "circumferential_grading = 1.5");
       },
       "",
       {"film.circumferential_grading: 1.5 is out of range"}},
      {"UnknownChoice",
       [](auto& b, const P&) {
         return edit(b, "cavitation = \"reynolds\"", "cavitation = \"reynold\"");
       },
       "",
       {"film.cavitation: \"reynold\" is not one of: none, clip, reynolds"}},
      {"QuotedNumber",
       [](auto& b, const P&) { return edit(b, "peklenik = 1", "peklenik = \"1\""); },
       "",
       {"surfaces.peklenik: expected a plain number", "write it without quotes"}},
      {"UntabulatedPeklenik",
       [](auto& b, const P&) { return edit(b, "peklenik = 1", "peklenik = 2"); },
       "",
       {"surfaces.peklenik: 2 is not a tabulated Peklenik number"}},
      {"MissingRequiredKey",
       [](auto& b, const P&) { return edit(b, "radius = \"8 mm\"\n", ""); },
       "",
       {"piston.radius: missing required key (length, e.g. radius = \"8 mm\")"}},
      {"BothBlockPositions",
       [](auto& b, const P&) {
         return edit(b, "block_position = \"27.498 mm\"",
                     "block_position = \"27.498 mm\"\nmin_overlap = \"30 mm\"");
       },
       "",
       {"bore.min_overlap / bore.block_position: both are given"}},
      {"NoBlockPosition",
       [](auto& b, const P&) { return edit(b, "block_position = \"27.498 mm\"\n", ""); },
       "",
       {"bore.min_overlap / bore.block_position: neither is given"}},
      {"PistonLeavesTheBore",
       [](auto& b, const P&) {
         return edit(b, "block_position = \"27.498 mm\"", "block_position = \"70 mm\"");
       },
       "",
       {"the piston leaves the bore at shaft angle 0.0 deg", "bore.block_position"}},
      {"HeadInsideTheBore",
       [](auto& b, const P&) {
         return edit(edit(b, "block_position = \"27.498 mm\"", "block_position = \"-40 mm\""),
                     "cylinder_length = \"66 mm\"", "cylinder_length = \"150 mm\"");
       },
       "",
       {"the head must stay outside the bore"}},
      {"HeadToComOutsidePiston",
       [](auto& b, const P&) {
         return edit(b, "head_to_com = \"33 mm\"", "head_to_com = \"70 mm\"");
       },
       "",
       {"piston.head_to_com: 70 mm must be less than piston.length (66 mm)"}},
      {"TomlSyntaxError",
       [](auto& b, const P&) { return edit(b, "radius = \"8 mm\"", "radius = \"8 mm"); },
       "",
       {"TOML syntax error", ".toml:10:"}},
      {"ContactModulusWithMaterials",
       [](auto& b, const P&) {
         return edit(b, "[surfaces]\n", "[surfaces]\ncontact_modulus = \"18 MPa\"\n");
       },
       "",
       {"surfaces.piston_youngs_modulus: cannot be combined with surfaces.contact_modulus"}},
      {"RampAnglesOutOfOrder",
       [](auto& b, const P&) { return edit(b, "rise_end = \"10 deg\"", "rise_end = \"180 deg\""); },
       "",
       {"chamber.rise_start/rise_end/fall_start/fall_end: the ramp angles must satisfy"}},
      {"SampleIntervalNotDividing360",
       [](auto& b, const P&) {
         return edit(b, "sample_interval = \"0.5 deg\"", "sample_interval = \"0.7 deg\"");
       },
       "",
       {"output.sample_interval: 0.7 deg does not divide 360 deg"}},
      {"SnapshotAngleOutOfRange",
       [](auto& b, const P&) { return b + "snapshot_angles = [\"400 deg\"]\n"; },
       "",
       {"output.snapshot_angles[0]: 400 deg is out of range"}},
      {"GravityWithTwoComponents",
       [](auto& b, const P&) {
         return edit(b, "[dynamics]\n", "[dynamics]\ngravity = [\"0 m/s^2\", \"-9.81 m/s^2\"]\n");
       },
       "",
       {"dynamics.gravity: expected 3 components (x, y, z), got 2"}},
      {"TableWithoutFile",
       [](auto& b, const P&) { return edit(b, "model = \"profile\"", "model = \"table\""); },
       "",
       {"chamber.table: chamber.model is \"table\" but no table file is given"}},
      {"TableFileMissing",
       [](auto& b, const P&) {
         return edit(b, "model = \"profile\"", "model = \"table\"\ntable = \"nothere.csv\"");
       },
       "",
       {"chamber.table: cannot open chamber-pressure table", "nothere.csv"}},
      {"TableWithThreeColumns",
       [](auto& b, const P& d) {
         return table_case(b, d, "shaft_angle [deg], pressure [MPa]\n0, 1, 2\n");
       },
       "",
       {"chamber.table:",
        "p.csv:2: expected 2 comma-separated columns (shaft angle, pressure), found 3"}},
      {"TableNotIncreasing",
       [](auto& b, const P& d) {
         return table_case(b, d, "shaft_angle [deg], pressure [MPa]\n0, 1\n90, 16\n45, 16\n");
       },
       "",
       {"p.csv:4: shaft angles must increase strictly"}},
      {"TableHeaderWithoutUnits",
       [](auto& b, const P& d) {
         return table_case(b, d, "shaft_angle, pressure\n0, 1\n90, 16\n");
       },
       "",
       {"p.csv:1: header column \"shaft_angle\" has no unit"}},
      {"TableNotANumber",
       [](auto& b, const P& d) {
         return table_case(b, d, "shaft_angle [deg], pressure [MPa]\n0, 1\n90, high\n");
       },
       "",
       {"p.csv:3: \"high\" is not a number"}},
      {"TableWrongUnit",
       [](auto& b, const P& d) {
         return table_case(b, d, "shaft_angle [deg], pressure [mm]\n0, 1\n90, 16\n");
       },
       "",
       {"header column \"pressure [mm]\": unit \"mm\" is a length, expected a pressure"}},
      {"TablePressureOverflows",
       [](auto& b, const P& d) {
         return table_case(b, d, "shaft_angle [deg], pressure [MPa]\n0, 1\n90, 1e308\n");
       },
       "",
       {"p.csv:3: pressure 1e308", "is outside -0.1 MPa to 1000 MPa"}},
      {"TableHexadecimalNumber",
       [](auto& b, const P& d) {
         return table_case(b, d, "shaft_angle [deg], pressure [MPa]\n0, 1\n90, 0x10\n");
       },
       "",
       {"p.csv:3: \"0x10\" is not a number"}},
      {"CaseNameLeavesResults",
       [](auto& b, const P&) { return b; },
       "--set 'case.name=\"../../x\"'",
       {"case.name: the name may hold only letters, digits"}},
      {"GapShorterThanTheFilmModelAllows",
       [](auto& b, const P&) { return b; },
       "--set 'bore.cylinder_length=\"1e-6 mm\"'",
       {"bore.cylinder_length", "less than 50 clearances"}},
      {"UnitExponentOverflows",
       [](auto& b, const P&) {
         return edit(b, "radius = \"8 mm\"", "radius = \"8 m^2147483647 m\"");
       },
       "",
       {"piston.radius:", "out of range"}},
      {"MeshBeyondTheMachine",
       [](auto& b, const P&) { return b; },
       "--set film.elements_circumferential=2000 --set film.elements_axial=2000",
       {"film.elements_circumferential, film.elements_axial: a 2000 × 2000 mesh needs about"}},
      {"OverrideUnknownKey",
       [](auto& b, const P&) { return b; },
       "--set pump.tlt=\"14 deg\"",
       {"--set: pump.tlt: unknown key; did you mean \"pump.tilt\"?"}},
      {"OverrideWrongUnit",
       [](auto& b, const P&) { return b; },
       "--set pump.tilt=\"14 mm\"",
       {"--set: pump.tilt: \"14 mm\" is a length, but pump.tilt is an angle"}},
      {"OverrideWithoutEquals",
       [](auto& b, const P&) { return b; },
       "--set pump.tilt",
       {"--set: pump.tilt: expected KEY=VALUE"}},
  };
}

// Test names show the case name, not the bytes of the parameter.
void PrintTo(const BadCase& bc, std::ostream* os) { *os << bc.name; }

class BadCaseTest : public ::testing::TestWithParam<BadCase> {};

TEST_P(BadCaseTest, IsRejectedWithKeyAndReason) {
  const BadCase& bc = GetParam();
  const auto dir = pg::testing::scratch_dir("bad-" + bc.name);
  const std::string base = pg::testing::read_file(pg::testing::baseline_case());
  const auto case_path = dir / "case.toml";
  pg::testing::write_file(case_path, bc.make(base, dir));
  const auto r = pg::testing::run_cli("check '" + case_path.string() + "' " + bc.extra_args, dir);
  EXPECT_EQ(r.exit_code, kExitInvalidInput) << r.err;
  EXPECT_EQ(r.out, "") << "nothing may be printed as a result of an invalid case";
  EXPECT_EQ(r.err.rfind("error: invalid case", 0), 0u) << r.err;
  for (const auto& e : bc.expected)
    EXPECT_NE(r.err.find(e), std::string::npos) << "expected: " << e << "\ngot: " << r.err;
}

INSTANTIATE_TEST_SUITE_P(Catalogue, BadCaseTest, ::testing::ValuesIn(catalogue()),
                         [](const auto& test_info) { return test_info.param.name; });

TEST(BadCase, MissingCaseFile) {
  const auto dir = pg::testing::scratch_dir("bad-missing-file");
  const auto r = pg::testing::run_cli("check '" + (dir / "none.toml").string() + "'", dir);
  EXPECT_EQ(r.exit_code, kExitInvalidInput);
  EXPECT_NE(r.err.find("cannot open case file"), std::string::npos) << r.err;
}

}  // namespace
