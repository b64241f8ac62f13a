// study/: sweep-file expansion (grid, zip), derived parameters, and sweep-file errors.
#include "study/sweep.hpp"

#include <gtest/gtest.h>

#include <fstream>

#include "core/error.hpp"
#include "io/loader.hpp"
#include "pump/kinematics.hpp"
#include "test_support.hpp"

namespace study = pg::study;

namespace {

std::filesystem::path write_sweep(const std::string& name, const std::string& body) {
  const auto dir = pg::testing::scratch_dir("sweep-" + name);
  const auto file = dir / (name + ".toml");
  pg::testing::write_file(
      file, "[sweep]\nbase = '" + pg::testing::baseline_case().string() + "'\n" + body);
  return file;
}

std::string error_of(const std::filesystem::path& file) {
  try {
    study::load_sweep(file);
  } catch (const pg::InputError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST(Sweep, GridIsEveryCombinationInOrder) {
  const auto s = study::load_sweep(
      write_sweep("grid",
                  "[parameters]\npump.tilt = ['10 deg', '14 deg']\nbore.clearance = ['10 um', "
                  "'15 um', '20 um']\n"));
  ASSERT_EQ(s.cases.size(), 6u);
  EXPECT_EQ(s.cases[0].id, "c000");
  EXPECT_EQ(s.cases[5].id, "c005");
  // The last parameter varies fastest.
  EXPECT_EQ(s.cases[1].values[0].second, "10 deg");
  EXPECT_EQ(s.cases[1].values[1].second, "15 um");
  EXPECT_EQ(s.cases[3].values[0].second, "14 deg");
  EXPECT_EQ(s.cases[3].overrides[0], "pump.tilt=\"14 deg\"");
}

TEST(Sweep, ZipStepsTheListsTogether) {
  const auto s = study::load_sweep(
      write_sweep("zip",
                  "combine = 'zip'\n[parameters]\npump.tilt = ['10 deg', '14 deg']\n"
                  "pump.shaft_speed = ['1000 rpm', '2000 rpm']\n"));
  ASSERT_EQ(s.cases.size(), 2u);
  EXPECT_EQ(s.cases[1].values[0].second, "14 deg");
  EXPECT_EQ(s.cases[1].values[1].second, "2000 rpm");
}

TEST(Sweep, CylinderLengthRatioSetsTheCylinderLengthFromLminAndStroke) {
  // docs/model.md §10: at 12° with L_min = 30 mm, L_cyl = L_min + α_L L_stroke =
  // 30.0, 34.25, 38.5, 42.75, 47.0 mm (stroke 2 R_pitch tan γ = 17.004 mm).
  const auto file = pg::testing::source_dir() / "cases" / "zhao2021_cylinder_length.toml";
  const auto s = study::load_sweep(file);
  ASSERT_EQ(s.cases.size(), 5u);
  const double alpha[] = {0.0, 0.25, 0.5, 0.75, 1.0};
  const double paper_mm[] = {30.0, 34.25, 38.5, 42.75, 47.0};
  for (std::size_t i = 0; i < 5; ++i) {
    const auto overrides = study::case_overrides(s, s.cases[i]);
    const auto c = pg::io::load_case(s.base_case, overrides).value;
    const pg::pump::Kinematics k(c);
    // The case's own α_L: exact up to the 9 significant digits of the override.
    EXPECT_NEAR(k.cylinder_length_ratio(), alpha[i], 1e-7) << i;
    // docs/model.md's values are rounded to 0.01 mm (and z_case = 27.498 mm to 1 µm).
    EXPECT_NEAR(c.bore.cylinder_length * 1e3, paper_mm[i], 5e-3) << i;
  }
}

TEST(Sweep, TiltStudyHasFourCases) {
  const auto s = study::load_sweep(pg::testing::source_dir() / "cases" / "zhao2021_tilt.toml");
  ASSERT_EQ(s.cases.size(), 4u);
  EXPECT_EQ(s.cases[3].overrides.back(), "pump.tilt=\"16 deg\"");
}

TEST(Sweep, ErrorsNameTheKeyAndTheReason) {
  struct Bad {
    const char* body;
    const char* expect;
  } cases[] = {
      {"[parameters]\npump.tlit = ['10 deg']\n", "parameters.pump.tlit: not a case key"},
      {"[parameters]\npump.tlit = ['10 deg']\n", "did you mean 'pump.tilt'"},
      {"[parameters]\npump.tilt = []\n", "parameters.pump.tilt: the list of values is empty"},
      {"[parameters]\npump.tilt = '10 deg'\n", "parameters.pump.tilt: must be a list"},
      {"combine = 'zip'\n[parameters]\npump.tilt = ['10 deg']\nbore.clearance = ['1 um', '2 "
       "um']\n",
       "zipped lists must have the same length"},
      {"combine = 'diagonal'\n[parameters]\npump.tilt = ['10 deg']\n", "sweep.combine"},
      {"nmae = 'x'\n[parameters]\npump.tilt = ['10 deg']\n", "sweep.nmae: unknown key"},
      {"set = ['film.elements_axial']\n[parameters]\npump.tilt = ['10 deg']\n",
       "sweep.set: each entry must be a \"KEY=VALUE\" string"},
      {"", "parameters: missing or empty"},
      {"name = '../../x'\n[parameters]\npump.tilt = ['10 deg']\n",
       "sweep.name: the name may hold only"},
  };
  for (const auto& b : cases) {
    const std::string msg = error_of(write_sweep("bad", b.body));
    EXPECT_NE(msg.find(b.expect), std::string::npos) << "body:\n" << b.body << "\nmessage: " << msg;
  }
  const auto dir = pg::testing::scratch_dir("sweep-nobase");
  pg::testing::write_file(dir / "s.toml", "[sweep]\nbase = 'nope.toml'\n[parameters]\nx = [1]\n");
  EXPECT_NE(error_of(dir / "s.toml").find("sweep.base"), std::string::npos);
  // A folder or a FIFO as the sweep file: named as such, not "missing [sweep] table".
  EXPECT_NE(error_of(dir).find("it is a directory"), std::string::npos) << error_of(dir);
}

TEST(Sweep, AnInvalidValueMakesOnlyThatCaseInvalid) {
  const auto s = study::load_sweep(
      write_sweep("invalid", "[parameters]\nbore.clearance = ['15 um', '-5 um']\n"));
  ASSERT_EQ(s.cases.size(), 2u);
  EXPECT_NO_THROW(pg::io::load_case(s.base_case, study::case_overrides(s, s.cases[0])));
  try {
    pg::io::load_case(s.base_case, study::case_overrides(s, s.cases[1]));
    ADD_FAILURE() << "a negative clearance must be rejected";
  } catch (const pg::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("bore.clearance"), std::string::npos) << e.what();
  }
}
