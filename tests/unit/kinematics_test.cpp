// docs/model.md §1, §2.1: nominal kinematics and lubrication edges.
#include "pump/kinematics.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "core/error.hpp"
#include "io/loader.hpp"
#include "test_support.hpp"

namespace io = pg::io;
namespace pump = pg::pump;

namespace {
constexpr double kPi = std::numbers::pi;
// Lengths here are sums of a few mm-sized terms: 1e-12 m is far below any physical length
// and well above double rounding (1e-18 m).
constexpr double kLengthTol = 1e-12;

io::Case baseline(const std::vector<std::string>& overrides = {}) {
  return io::load_case(pg::testing::baseline_case(), overrides).value;
}
}  // namespace

TEST(Kinematics, HandValuesOfTheBaseline) {
  const pump::Kinematics k(baseline());
  const double tan12 = std::tan(12.0 * kPi / 180.0);
  EXPECT_NEAR(k.stroke(), 2 * 0.040 * tan12, kLengthTol);
  EXPECT_NEAR(k.stroke(), 17.00452e-3, 1e-8);  // 17.00 mm
  // ODC (φ = 0): farthest from the valve plate; IDC (φ = π): nearest.
  EXPECT_NEAR(k.nominal_z(0.0), 0.033 - 0.040 * tan12, kLengthTol);
  EXPECT_NEAR(k.nominal_z(kPi), 0.033 + 0.040 * tan12, kLengthTol);
  EXPECT_NEAR(k.nominal_z(kPi) - k.nominal_z(0.0), k.stroke(), kLengthTol);
  // v_p = ω R tanγ sin φ: zero at the dead centres, peak at 90°, positive while pumping.
  const double omega = 1500.0 * 2.0 * kPi / 60.0;
  EXPECT_NEAR(k.axial_velocity(0.0), 0.0, 1e-15);
  EXPECT_NEAR(k.axial_velocity(kPi / 2), omega * 0.040 * tan12, 1e-12);
  EXPECT_NEAR(k.peak_axial_velocity(), 1.3355, 1e-4);
  for (double phi = 0.1; phi < kPi; phi += 0.3) EXPECT_GT(k.axial_velocity(phi), 0.0);
  for (double phi = kPi + 0.1; phi < 2 * kPi; phi += 0.3) EXPECT_LT(k.axial_velocity(phi), 0.0);
  EXPECT_NEAR(k.sliding_velocity(), omega * 0.008, 1e-12);
}

TEST(Kinematics, BaselineBlockPositionGivesMinOverlapOf30mm) {
  const pump::Kinematics k(baseline());
  // z_case = 27.498 mm was rounded from 27.49774 mm: L_min = 30.00 mm to 0.5 µm.
  EXPECT_NEAR(k.min_overlap(), 30e-3, 0.5e-6);
  EXPECT_GT(k.cylinder_length_ratio(), 1.0);
  EXPECT_EQ(k.interface_type(), pump::Interface::kVariable);
  // Edges at ODC: OLE at the bore's case edge, ILE at the piston end, 30 mm apart.
  const pump::GapEdges odc = k.edges(0.0);
  EXPECT_NEAR(odc.inner, 0.033, kLengthTol);
  EXPECT_TRUE(odc.inner_is_piston_end);
  EXPECT_FALSE(odc.outer_is_piston_end);
  EXPECT_NEAR(odc.length, k.min_overlap(), kLengthTol);
  const pump::GapEdges idc = k.edges(kPi);
  EXPECT_NEAR(idc.length, k.min_overlap() + k.stroke(), kLengthTol);
  EXPECT_NEAR(idc.outer, odc.outer - k.stroke(), kLengthTol);
}

TEST(Kinematics, BlockPositionFromMinOverlapIsTheInverse) {
  const io::Case c = baseline();
  const double z = pump::block_position_from_min_overlap(c, 30e-3);
  const pump::Kinematics k(baseline({"bore.block_position=", "bore.min_overlap=30 mm"}));
  EXPECT_NEAR(k.block_position(), z, kLengthTol);
  EXPECT_NEAR(k.min_overlap(), 30e-3, kLengthTol);
  EXPECT_NEAR(z, 27.49774e-3, 1e-8);  // docs/model.md §10: z_case = 27.498 mm
}

// docs/model.md §10: L_cyl = L_min + α_L L_stroke for α_L ∈ {0, 0.5, 1}.
class EdgesForCylinderLengthRatio : public ::testing::TestWithParam<double> {};

TEST_P(EdgesForCylinderLengthRatio, GapLengthOverTheRevolution) {
  const double alpha = GetParam();
  const double stroke = 2 * 0.040 * std::tan(12.0 * kPi / 180.0);
  const double l_cyl = 30e-3 + alpha * stroke;
  const pump::Kinematics k(
      baseline({"bore.block_position=", "bore.min_overlap=30 mm",
                "bore.cylinder_length=" + std::to_string(l_cyl * 1e3) + " mm"}));
  EXPECT_NEAR(k.cylinder_length_ratio(), alpha, 1e-6);
  // The gap is L_min at ODC and grows with the stroke until the bore's inner edge passes the
  // piston end, after which it is capped at L_cyl.
  EXPECT_NEAR(k.edges(0.0).length, 30e-3, 1e-9);
  EXPECT_NEAR(k.edges(kPi).length, 30e-3 + alpha * stroke, 1e-9);
  for (double phi = 0.0; phi < 2 * kPi; phi += 0.05) {
    const pump::GapEdges e = k.edges(phi);
    const double z = k.nominal_z(phi);
    const double dz = z - k.nominal_z(0.0);
    EXPECT_NEAR(e.length, std::min(30e-3 + dz, l_cyl), 1e-9) << phi;
    EXPECT_NEAR(e.outer, k.block_position() - z, kLengthTol);  // OLE always the bore edge
  }
  if (alpha == 0.0) {
    EXPECT_EQ(k.interface_type(), pump::Interface::kConstant);
  }
  if (alpha == 0.5) {
    EXPECT_EQ(k.interface_type(), pump::Interface::kPartlyVariable);
  }
  if (alpha == 1.0) {
    EXPECT_EQ(k.interface_type(), pump::Interface::kVariable);
  }
}

INSTANTIATE_TEST_SUITE_P(AlphaL, EdgesForCylinderLengthRatio, ::testing::Values(0.0, 0.5, 1.0));

TEST(Kinematics, PistonLeavingTheBoreIsInvalid) {
  // The bore's case edge beyond the piston end at IDC: no overlap at all.
  const io::Case c = baseline({"bore.block_position=70 mm"});
  try {
    pump::validate_geometry(c);
    FAIL() << "expected an InputError";
  } catch (const pg::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("leaves the bore at shaft angle 0.0 deg"),
              std::string::npos)
        << e.what();
  }
  EXPECT_NO_THROW(pump::validate_geometry(baseline()));
  // A bore so far out that the head enters it at IDC.
  EXPECT_THROW(pump::validate_geometry(
                   baseline({"bore.block_position=-40 mm", "bore.cylinder_length=150 mm"})),
               pg::InputError);
}
