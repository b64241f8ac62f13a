#include "io/loader.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "core/error.hpp"
#include "test_support.hpp"

namespace io = pg::io;
using pg::testing::baseline_case;

namespace {
constexpr double kDeg = std::numbers::pi / 180.0;
// Values come from decimal text times exact unit factors: 1e-12 relative covers rounding.
constexpr double kSiTol = 1e-12;

std::string error_of(const std::string& text, const std::vector<std::string>& overrides = {}) {
  try {
    io::load_case_text(text, "t.toml", ".", overrides);
  } catch (const pg::InputError& e) {
    return e.what();
  }
  return "";
}
}  // namespace

TEST(Loader, BaselineInSI) {
  const io::Case c = io::load_case(baseline_case()).value;
  EXPECT_DOUBLE_EQ(c.piston.radius, 8e-3);
  EXPECT_DOUBLE_EQ(c.bore.clearance, 15e-6);
  EXPECT_NEAR(c.pump.tilt, 12.0 * kDeg, kSiTol);
  EXPECT_NEAR(c.pump.shaft_speed, 50.0 * std::numbers::pi, kSiTol * 200);
  EXPECT_DOUBLE_EQ(c.fluid.viscosity, 0.03);
  EXPECT_DOUBLE_EQ(c.surfaces.piston_roughness, 0.165e-6);
  EXPECT_NEAR(c.surfaces.contact_modulus, 18.18e6, 0.01e6);
  EXPECT_FALSE(c.surfaces.contact_modulus_given);
  EXPECT_EQ(c.film.cavitation, io::Cavitation::kReynolds);
  EXPECT_EQ(c.film.mesh, io::MeshMethod::kMapped);
  EXPECT_DOUBLE_EQ(c.film.edge_grading, 0.9);
  EXPECT_DOUBLE_EQ(c.film.circumferential_grading, 0.5);
  EXPECT_EQ(c.film.elements_axial, 40);
  EXPECT_DOUBLE_EQ(c.dynamics.gravity[1], -9.81);
  ASSERT_TRUE(c.bore.block_position.has_value());
  EXPECT_FALSE(c.bore.min_overlap.has_value());
  // Solid-cylinder inertia m (3R² + L²)/12 (docs/model.md §8).
  EXPECT_NEAR(c.piston.inertia_x, 7.05e-2 * (3 * 64e-6 + 66e-3 * 66e-3) / 12.0, 1e-18);
}

TEST(Loader, OverridesAreValidatedLikeTheFile) {
  const auto loaded = io::load_case(
      baseline_case(), {"pump.tilt=14 deg", "film.elements_axial=80", "film.cavitation=\"none\""});
  EXPECT_NEAR(loaded.value.pump.tilt, 14.0 * kDeg, kSiTol);
  EXPECT_EQ(loaded.value.film.elements_axial, 80);
  EXPECT_EQ(loaded.value.film.cavitation, io::Cavitation::kNone);
  EXPECT_EQ(loaded.origin.at("pump.tilt"), io::Origin::kOverride);
  EXPECT_THROW(io::load_case(baseline_case(), {"pump.tilt=14"}), pg::InputError);
  EXPECT_THROW(io::load_case(baseline_case(), {"pump.tlt=14 deg"}), pg::InputError);
  EXPECT_THROW(io::load_case(baseline_case(), {"novalue"}), pg::InputError);
}

TEST(Loader, EmptyOverrideRemovesAKey) {
  // Switch the block position from z_case to L_min on the command line.
  const auto loaded =
      io::load_case(baseline_case(), {"bore.block_position=", "bore.min_overlap=30 mm"});
  EXPECT_FALSE(loaded.value.bore.block_position.has_value());
  EXPECT_DOUBLE_EQ(*loaded.value.bore.min_overlap, 30e-3);
}

TEST(Loader, SmoothSurfacesAreAllowed) {
  const auto c = io::load_case(baseline_case(),
                               {"surfaces.piston_roughness=0 um", "surfaces.bore_roughness=0 um"})
                     .value;
  EXPECT_EQ(c.surfaces.piston_roughness, 0.0);
  EXPECT_EQ(c.surfaces.bore_roughness, 0.0);
}

TEST(Loader, ContactModulusGivenDirectly) {
  std::string text = pg::testing::read_file(baseline_case());
  for (const char* line :
       {"piston_youngs_modulus = \"210 GPa\"   # steel\n", "piston_poisson = 0.3\n",
        "bore_youngs_modulus = \"100 GPa\"     # brass bushing\n", "bore_poisson = 0.34\n",
        "asperity_coefficient = 1.198e-4\n"}) {
    text = pg::testing::replace_once(text, line, "");
  }
  text =
      pg::testing::replace_once(text, "[surfaces]\n", "[surfaces]\ncontact_modulus = \"20 MPa\"\n");
  const auto loaded = io::load_case_text(text, "t.toml", ".");
  EXPECT_TRUE(loaded.value.surfaces.contact_modulus_given);
  EXPECT_DOUBLE_EQ(loaded.value.surfaces.contact_modulus, 20e6);
  const std::string resolved = io::resolved_case_toml(loaded.value);
  EXPECT_NE(resolved.find("contact_modulus = \"20 MPa\""), std::string::npos);
  EXPECT_EQ(resolved.find("piston_youngs_modulus"), std::string::npos);
}

TEST(Loader, ReportsEveryProblemAtOnce) {
  std::string text = pg::testing::read_file(baseline_case());
  text = pg::testing::replace_once(text, "radius = \"8 mm\"", "radius = 8");
  text = pg::testing::replace_once(text, "tilt = \"12 deg\"", "tilt = \"12 mm\"");
  const std::string msg = error_of(text);
  EXPECT_NE(msg.find("2 problems"), std::string::npos) << msg;
  EXPECT_NE(msg.find("t.toml:10: piston.radius: 8 has no unit"), std::string::npos) << msg;
  EXPECT_NE(msg.find("pump.tilt: \"12 mm\" is a length, but pump.tilt is an angle"),
            std::string::npos)
      << msg;
}

TEST(Loader, PressureTable) {
  const auto dir = pg::testing::scratch_dir("loader-table");
  pg::testing::write_file(dir / "p.csv",
                          "# chamber pressure\nshaft_angle [deg], pressure [MPa]\n0, 1\n90, 16\n"
                          "180, 16\n270, 1\n");
  std::string text = pg::testing::read_file(baseline_case());
  text = pg::testing::replace_once(text, "model = \"profile\"",
                                   "model = \"table\"\ntable = \"p.csv\"");
  const auto c = io::load_case_text(text, "t.toml", dir).value;
  ASSERT_EQ(c.chamber.table.shaft_angle.size(), 4u);
  EXPECT_NEAR(c.chamber.table.shaft_angle[1], 90 * kDeg, kSiTol);
  EXPECT_DOUBLE_EQ(c.chamber.table.pressure[1], 16e6);
  EXPECT_EQ(c.chamber.table_resolved_path, (dir / "p.csv").lexically_normal().string());
}
