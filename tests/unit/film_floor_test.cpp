// The film-thickness floor of the Reynolds coefficients (docs/model.md §2.2, docs/theory.md):
// h_floor = max(film.thickness_floor · c, film.thickness_floor_roughness · σ), and what the
// roughness-tied default does where the rigid piston penetrates the bore.
#include <gtest/gtest.h>

#include <cmath>
#include <iomanip>
#include <numbers>
#include <sstream>
#include <string>
#include <vector>

#include "film/film_solver.hpp"
#include "io/loader.hpp"
#include "test_support.hpp"

namespace film = pg::film;

namespace {

// Tilted and eccentric at 90°: both edges press into the bore (h < 0 on two patches).
film::FilmLoads penetrating_pose(const std::vector<std::string>& overrides) {
  const auto c = pg::io::load_case(pg::testing::baseline_case(), overrides).value;
  film::FilmSolver solver(c);
  film::FilmState s = solver.nominal_state(90 * std::numbers::pi / 180);
  s.ecc_x = 6e-6;
  s.ecc_y = -8e-6;
  s.tilt_x = 2e-4;
  s.ecc_x_rate = 2e-4;
  return solver.solve(s);
}

// σ = √(0.165² + 0.815²) µm of the baseline; 0.5 σ / c with c = 15 µm.
const double kSigma = std::hypot(0.165e-6, 0.815e-6);
std::string half_sigma_in_c() {
  std::ostringstream o;
  o << std::setprecision(17) << 0.5 * kSigma / 15e-6;
  return o.str();
}

}  // namespace

TEST(FilmFloor, TheLargerOfTheTwoFloorsApplies) {
  const auto roughness = penetrating_pose({});  // defaults: 1e-3 c and 0.5 σ
  ASSERT_LT(roughness.moft, 0.0) << "the pose must penetrate the bore";
  const auto in_c = penetrating_pose(
      {"film.thickness_floor=" + half_sigma_in_c(), "film.thickness_floor_roughness=0"});
  // The same floor written two ways (0.5 σ against (0.5 σ / c) c): equal to round-off,
  // which the penetrated zone amplifies (a 1e-5 change of the floor moves F_y by 1e-5), so
  // 1e-9 relative.
  EXPECT_NEAR(in_c.force_y, roughness.force_y, 1e-9 * std::abs(roughness.force_y));
  EXPECT_NEAR(in_c.friction_force_axial, roughness.friction_force_axial,
              1e-9 * std::abs(roughness.friction_force_axial));
  // A c-relative floor above 0.5 σ wins: identical to giving it alone.
  const auto big = penetrating_pose({"film.thickness_floor=0.05"});
  const auto big_alone =
      penetrating_pose({"film.thickness_floor=0.05", "film.thickness_floor_roughness=0"});
  EXPECT_EQ(big.force_y, big_alone.force_y);
  EXPECT_EQ(big.pressure_max, big_alone.pressure_max);
}

TEST(FilmFloor, RoughnessFloorBoundsTheHydrodynamicPressureWhereThePistonPenetrates) {
  const auto roughness = penetrating_pose({});
  const auto clearance_only = penetrating_pose({"film.thickness_floor_roughness=0"});
  std::printf("peak hydrodynamic pressure: %.3g Pa (0.5 sigma floor), %.3g Pa (1e-3 c)\n",
              roughness.pressure_max, clearance_only.pressure_max);
  // Measured 40 × 40: 2.6e9 Pa against 6.2e12 Pa. With the 1e-3 c floor the oil dragged
  // into the closed gap can leave only through a 15 nm film, and the pressure there is
  // orders of magnitude above any pressure of the pump; the roughness-tied floor keeps it
  // within a few hundred times p_DC (16 MPa). Bounds: 4× and 1/20 of the measured ratio.
  EXPECT_LT(roughness.pressure_max, 1e10);
  EXPECT_GT(clearance_only.pressure_max, 100 * roughness.pressure_max);
}
