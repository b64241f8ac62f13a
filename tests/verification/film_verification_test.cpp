// Film solver against closed-form solutions (smooth surfaces, baseline R_p, c, μ; mapped
// mesh so the gap is exactly the given length). docs/verification.md tabulates the results;
// the printed "VERIFY" lines are its source.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numbers>

#include "film/film_solver.hpp"
#include "io/loader.hpp"
#include "test_support.hpp"

namespace io = pg::io;
namespace film = pg::film;

namespace {

constexpr double kPi = std::numbers::pi;
constexpr double R = 8e-3;
constexpr double c = 15e-6;
constexpr double mu = 0.03;
constexpr double D = 2 * R;

io::Case make_case(int n_theta, int n_axial, const std::string& cavitation = "none",
                   std::vector<std::string> extra = {}) {
  std::vector<std::string> o = {"surfaces.piston_roughness=0 um",
                                "surfaces.bore_roughness=0 um",
                                "film.mesh=\"mapped\"",
                                "film.edge_grading=0",
                                "film.circumferential_grading=0",
                                "film.cavitation=\"" + cavitation + "\"",
                                "film.elements_circumferential=" + std::to_string(n_theta),
                                "film.elements_axial=" + std::to_string(n_axial)};
  o.insert(o.end(), extra.begin(), extra.end());
  return io::load_case(pg::testing::baseline_case(), o).value;
}

film::FilmState gap(double length) {
  film::FilmState s;
  s.outer_edge = -0.5 * length;
  s.inner_edge = 0.5 * length;
  return s;
}

double observed_order(double coarse, double mid, double fine) {
  return std::log2(std::abs(coarse - mid) / std::abs(mid - fine));
}

void report(const char* name, double expected, double computed, double order) {
  std::printf("VERIFY | %s | %.6g | %.6g | %.2e | %s |\n", name, expected, computed,
              std::abs(computed - expected) / std::abs(expected),
              std::isnan(order) ? "exact (round-off)"
              : order < 0       ? "–"
                                : std::to_string(order).substr(0, 4).c_str());
}

// Round-off bound for cases whose exact solution lies in the FE space: p is linear in ζ and
// the θ integrals of trigonometric polynomials are exact for the composite rules used.
constexpr double kExactTol = 1e-10;

}  // namespace

TEST(FilmVerification, PoiseuilleLeakageConcentricAndEccentric) {
  const double L = 30e-3;
  const double dp = 16e6;
  for (double eps : {0.0, 0.5, 0.8}) {
    const double expected = kPi * D * c * c * c * dp * (1 + 1.5 * eps * eps) / (12 * mu * L);
    for (int n : {10, 20, 40}) {
      film::FilmSolver solver(make_case(n, n));
      film::FilmState s = gap(L);
      s.chamber_pressure = dp;
      s.ecc_y = eps * c;
      const auto& r = solver.solve(s);
      EXPECT_NEAR(r.leakage_outer_poiseuille, expected, kExactTol * expected) << eps << " " << n;
      EXPECT_NEAR(r.leakage_inner_poiseuille, expected, kExactTol * expected) << eps << " " << n;
      EXPECT_EQ(r.leakage_outer_couette, 0.0);
      if (n == 40)
        report(eps == 0     ? "Poiseuille leakage, ε = 0"
               : eps == 0.5 ? "Poiseuille leakage, ε = 0.5"
                            : "Poiseuille leakage, ε = 0.8",
               expected, r.leakage_outer_poiseuille, NAN);
    }
  }
}

TEST(FilmVerification, AxialSlidingCouetteLeakageAndFriction) {
  const double L = 30e-3;
  const double v = 1.3;
  const double eps = 0.5;
  // Exact at every mesh of the refinement sequence (the integrands are trigonometric
  // polynomials or their reciprocals' periodic quadratures, spectrally accurate).
  for (int n : {10, 20}) {
    film::FilmSolver coarse(make_case(n, n));
    film::FilmState s = gap(L);
    s.axial_velocity = v;
    s.ecc_x = eps * c;
    const auto& r = coarse.solve(s);
    EXPECT_NEAR(r.leakage_outer_couette, -kPi * D * c * v / 2, kExactTol * kPi * D * c * v / 2)
        << n;
    const double f = mu * v * kPi * D * L / (c * std::sqrt(1 - eps * eps));
    EXPECT_NEAR(r.friction_axial_viscous, -f, 1e-6 * f) << n;  // 1/h: spectral, 1e-6 at n = 10
  }
  film::FilmSolver solver(make_case(40, 40));
  film::FilmState s = gap(L);
  s.axial_velocity = v;
  s.ecc_x = eps * c;
  const film::FilmLoads r = solver.solve(s);  // a copy: the solver is reused below
  // Block frame: the piston drags oil toward the chamber, leakage −πDcv/2 (docs/model.md §6).
  const double q_c = -kPi * D * c * v / 2;
  EXPECT_NEAR(r.leakage_outer_couette, q_c, kExactTol * std::abs(q_c));
  EXPECT_NEAR(r.leakage_inner_couette, q_c, kExactTol * std::abs(q_c));
  report("Couette leakage −πDcv/2, ε = 0.5", q_c, r.leakage_outer_couette, NAN);
  // τ_y = −μ v/h on the piston: F = −μ v πD L/(c √(1 − ε²)).
  const double f_visc = -mu * v * kPi * D * L / (c * std::sqrt(1 - eps * eps));
  EXPECT_NEAR(r.friction_axial_viscous, f_visc, kExactTol * std::abs(f_visc));
  report("axial viscous friction, ε = 0.5", f_visc, r.friction_axial_viscous, NAN);
  EXPECT_NEAR(r.force_x, 0.0, 1e-9);  // aligned, no wedge along ζ: no pressure
  // Pressure-gradient shear −(h/2)∂p/∂ζ: F = −πDcΔp/2.
  film::FilmState s2 = gap(L);
  s2.chamber_pressure = 16e6;
  s2.ecc_x = eps * c;
  const auto& r2 = solver.solve(s2);
  const double f_p = -kPi * D * c * 16e6 / 2;
  EXPECT_NEAR(r2.friction_axial_viscous, f_p, kExactTol * std::abs(f_p));
  report("pressure-gradient shear −πDcΔp/2", f_p, r2.friction_axial_viscous, NAN);
  // Friction power of pure Couette shear: ∫ μ v²/h dA = −F v.
  EXPECT_NEAR(r.power_loss_viscous, -f_visc * v, kExactTol * std::abs(f_visc * v));
}

namespace {
// Spinning eccentric piston (eccentricity along +y), both edges at 0 Pa.
struct Bearing {
  double fx, fy;
};
Bearing spin(int n_theta, int n_axial, double L, double eps, const std::string& cav,
             std::vector<std::string> extra = {}) {
  film::FilmSolver solver(make_case(n_theta, n_axial, cav, std::move(extra)));
  film::FilmState s = gap(L);
  s.sliding_velocity = 1500 * 2 * kPi / 60 * R;
  s.ecc_y = eps * c;
  const auto& r = solver.solve(s);
  return {r.force_x, r.force_y};
}
}  // namespace

TEST(FilmVerification, ShortBearingOcvirkFullFilm) {
  const double L = 2e-3;
  const double eps = 0.5;
  const double u = 1500 * 2 * kPi / 60 * R;
  // Full (2π) film: W = π μ u L³ ε / (2 c² (1−ε²)^1.5), perpendicular to e (toward +x).
  const double w = kPi * mu * u * L * L * L * eps / (2 * c * c * std::pow(1 - eps * eps, 1.5));
  const Bearing b20 = spin(20, 20, L, eps, "none");
  const Bearing b40 = spin(40, 40, L, eps, "none");
  const Bearing b80 = spin(80, 80, L, eps, "none");
  const double order = observed_order(b20.fx, b40.fx, b80.fx);
  report("short bearing (Ocvirk) full film, L/D = 1/8", w, b40.fx, order);
  // Short-bearing theory drops ∂x(h³∂x p): at L/D = 1/8 it overstates the load by 1.5 %
  // (measured on a 160 × 40 mesh); with the 40 × 40 mesh error, 3 % bounds the difference.
  constexpr double kShortBearingTol = 0.03;
  EXPECT_NEAR(b40.fx, w, kShortBearingTol * w);
  EXPECT_NEAR(b40.fy, 0.0, 1e-3 * w);  // full film: attitude 90°
  EXPECT_GT(order, pg::testing::kSecondOrderMin);
  EXPECT_LT(order, pg::testing::kSecondOrderMax);
  // The model error itself shrinks as (L/D)²: halving L cuts it by about 4 (fine mesh).
  const double gap_8 = 1.0 - spin(160, 40, L, eps, "none").fx / w;
  const double L16 = L / 2;
  const double w16 =
      kPi * mu * u * L16 * L16 * L16 * eps / (2 * c * c * std::pow(1 - eps * eps, 1.5));
  const double gap_16 = 1.0 - spin(160, 40, L16, eps, "none").fx / w16;
  std::printf("short-bearing model error: %.3e at L/D = 1/8, %.3e at 1/16 (ratio %.2f)\n", gap_8,
              gap_16, gap_8 / gap_16);
  EXPECT_GT(gap_8 / gap_16, 2.8);
  EXPECT_LT(gap_8 / gap_16, 4.5);
}

// Columns clustered towards the thin film (film.circumferential_grading, moved per solve
// with the eccentricity): the same closed-form load, and still second order.
TEST(FilmVerification, ShortBearingOcvirkFullFilmGradedColumns) {
  const double L = 2e-3;
  const double eps = 0.5;
  const double u = 1500 * 2 * kPi / 60 * R;
  const double w = kPi * mu * u * L * L * L * eps / (2 * c * c * std::pow(1 - eps * eps, 1.5));
  const std::vector<std::string> graded = {"film.circumferential_grading=0.5"};
  const Bearing b20 = spin(20, 20, L, eps, "none", graded);
  const Bearing b40 = spin(40, 40, L, eps, "none", graded);
  const Bearing b80 = spin(80, 80, L, eps, "none", graded);
  const double order = observed_order(b20.fx, b40.fx, b80.fx);
  report("short bearing (Ocvirk) full film, graded columns g = 0.5", w, b40.fx, order);
  // Same bound and reason as the uniform test above (model error 1.5 % plus mesh error).
  constexpr double kShortBearingTol = 0.03;
  EXPECT_NEAR(b40.fx, w, kShortBearingTol * w);
  EXPECT_NEAR(b40.fy, 0.0, 1e-3 * w);
  EXPECT_GT(order, pg::testing::kSecondOrderMin);
  EXPECT_LT(order, pg::testing::kSecondOrderMax);
  // Graded and uniform columns converge to the same discrete limit: at 80 × 80 they agree
  // to within the 40 → 80 change of either (measured 5.1e-4 relative at 80 × 80).
  const Bearing u80 = spin(80, 80, L, eps, "none");
  std::printf("graded against uniform at 80 x 80: %.3e relative\n", std::abs(b80.fx - u80.fx) / w);
  EXPECT_NEAR(b80.fx, u80.fx, 2e-3 * w);
}

TEST(FilmVerification, ShortBearingOcvirkHalfFilm) {
  const double L = 2e-3;
  const double eps = 0.5;
  const double u = 1500 * 2 * kPi / 60 * R;
  // Half-Sommerfeld (π) film: W = μ u L³ ε/(4c²(1−ε²)²) √(π²(1−ε²) + 16ε²),
  // tan ψ = π √(1−ε²)/(4ε); the radial part pushes the piston back (−y).
  const double w = mu * u * L * L * L * eps / (4 * c * c * std::pow(1 - eps * eps, 2)) *
                   std::sqrt(kPi * kPi * (1 - eps * eps) + 16 * eps * eps);
  const double psi = std::atan(kPi * std::sqrt(1 - eps * eps) / (4 * eps));
  const Bearing b20 = spin(20, 20, L, eps, "clip");
  const Bearing b40 = spin(40, 40, L, eps, "clip");
  const Bearing b80 = spin(80, 80, L, eps, "clip");
  const double w40 = std::hypot(b40.fx, b40.fy);
  const double order = observed_order(std::hypot(b20.fx, b20.fy), w40, std::hypot(b80.fx, b80.fy));
  report("short bearing half film (clip), load", w, w40, order);
  // As for the full film: 1.5–2 % model error at L/D = 1/8 plus the mesh error at 40 × 40.
  constexpr double kShortBearingTol = 0.04;
  EXPECT_NEAR(w40, w, kShortBearingTol * w);
  EXPECT_LT(b40.fy, 0.0);
  const double attitude = std::atan2(b40.fx, -b40.fy);
  report("short bearing half film (clip), attitude angle [rad]", psi, attitude, -1);
  EXPECT_NEAR(attitude, psi, 0.02);
  // Clipping leaves a kink in p at the rupture line: first order at least.
  EXPECT_GT(order, 1.0);
  // Reynolds cavitation on the short bearing: close to half-Sommerfeld.
  const Bearing r40 = spin(40, 40, L, eps, "reynolds");
  EXPECT_NEAR(std::hypot(r40.fx, r40.fy), w, 0.05 * w);
}

TEST(FilmVerification, LongBearingTrend) {
  const double eps = 0.5;
  const double u = 1500 * 2 * kPi / 60 * R;
  // Infinitely long (Sommerfeld) full film: W/L = 12π μ u R² ε / (c² (2+ε²) √(1−ε²)).
  const double w_per_l =
      12 * kPi * mu * u * R * R * eps / (c * c * (2 + eps * eps) * std::sqrt(1 - eps * eps));
  double previous = 0.0;
  for (double l_over_d : {0.25, 0.5, 1.0, 2.0, 4.0}) {
    const double L = l_over_d * D;
    const Bearing b = spin(40, 40, L, eps, "none");
    const double ratio = b.fx / L / w_per_l;
    std::printf("long-bearing trend: L/D = %.2f  (W/L)/(W/L)_long = %.4f\n", l_over_d, ratio);
    EXPECT_GT(ratio, previous);  // grows monotonically toward the long-bearing limit
    EXPECT_LT(ratio, 1.0);
    previous = ratio;
  }
  // Small-ε theory (the tilted-piston derivation with a sin θ mode) gives the finite-length
  // factor 1 − (D/L) tanh(L/D): 0.75 at L/D = 4 (measured 0.777 at ε = 0.5).
  EXPECT_GT(previous, 1.0 - 0.25 * std::tanh(4.0));
}

namespace {
// Squeeze film in a short gap, full film: ė_y = 1e-3 m/s at ε = 0.5, L = 2 mm, on the
// n × n/2 meshes n = 20, 40, 80 (rows graded by β); W from short-bearing theory.
struct SqueezeStudy {
  double w = 0;
  double f[3] = {0, 0, 0};
  double order = 0;
};
SqueezeStudy squeeze_film(double beta) {
  const double L = 2e-3;
  const double eps = 0.5;
  const double edot = 1e-3;  // m/s toward +y
  SqueezeStudy r;
  r.w = kPi * mu * R * L * L * L * edot * (1 + 2 * eps * eps) /
        (c * c * c * std::pow(1 - eps * eps, 2.5));
  int k = 0;
  for (int n : {20, 40, 80}) {
    film::FilmSolver solver(
        make_case(n, n / 2, "none", {"film.edge_grading=" + std::to_string(beta)}));
    film::FilmState s = gap(L);
    s.ecc_y = eps * c;
    s.ecc_y_rate = edot;
    r.f[k++] = solver.solve(s).force_y;
  }
  r.order = observed_order(r.f[0], r.f[1], r.f[2]);
  return r;
}
}  // namespace

TEST(FilmVerification, SqueezeFilmShortGap) {
  const SqueezeStudy r = squeeze_film(0.0);
  report("squeeze film, short gap (full film)", -r.w, r.f[1], r.order);
  // Short-gap theory again drops the circumferential term: ~2 % at L/D = 1/8.
  EXPECT_NEAR(r.f[1], -r.w, 0.03 * r.w);  // resists the motion
  EXPECT_GT(r.order, pg::testing::kSecondOrderMin);
  EXPECT_LT(r.order, pg::testing::kSecondOrderMax);
}

// The same squeeze film on rows clustered towards the edges (film.edge_grading, the
// baseline's mesh): a smooth mapping of a uniform grid, so still second order, and within
// the short-gap model tolerance of the closed form.
TEST(FilmVerification, SqueezeFilmShortGapGradedRows) {
  const SqueezeStudy r = squeeze_film(0.8);
  report("squeeze film, short gap, rows graded β = 0.8", -r.w, r.f[1], r.order);
  EXPECT_NEAR(r.f[1], -r.w, 0.03 * r.w);
  EXPECT_GT(r.order, pg::testing::kSecondOrderMin);
  EXPECT_LT(r.order, pg::testing::kSecondOrderMax);
}

TEST(FilmVerification, TiltedPistonSideForce) {
  // Linearised solution (docs/model.md §12, derived in docs/verification.md): a tilt α with the
  // gap narrow on +y at the pressurised end gives F_y = π R³ (3αΔp/(cL)) [L − 2R tanh(L/2R)].
  const double L = 30e-3;
  const double dp = 16e6;
  const double alpha = 0.1 * c / L;  // tip offset 0.05 c: cubic terms ~0.3 %
  const double expected =
      kPi * R * R * R * 3 * alpha * dp / (c * L) * (L - 2 * R * std::tanh(L / (2 * R)));
  double f[3];
  int k = 0;
  for (int n : {20, 40, 80}) {
    film::FilmSolver solver(make_case(n, n));
    film::FilmState s = gap(L);
    s.chamber_pressure = dp;
    s.tilt_x = -alpha;  // e_y(ζ) = −ζ θ_x = α ζ: grows toward the chamber end
    f[k++] = solver.solve(s).force_y;
  }
  const double order = observed_order(f[0], f[1], f[2]);
  report("tilted piston side force (linearised)", expected, f[1], order);
  EXPECT_NEAR(f[1], expected, 0.01 * expected);
  EXPECT_GT(order, pg::testing::kSecondOrderMin);
  EXPECT_LT(order, pg::testing::kSecondOrderMax);
}

TEST(FilmVerification, ConcentricAlignedStaticPistonHasNoSideLoad) {
  film::FilmSolver solver(make_case(40, 40, "reynolds"));
  film::FilmState s = gap(30e-3);
  s.chamber_pressure = 16e6;
  s.sliding_velocity = 1.2566;
  s.axial_velocity = 1.3;
  const auto& r = solver.solve(s);
  const double scale = 16e6 * kPi * R * R;  // the chamber force
  EXPECT_LT(std::abs(r.force_x), 1e-12 * scale);
  EXPECT_LT(std::abs(r.force_y), 1e-12 * scale);
  EXPECT_LT(std::abs(r.moment_x), 1e-12 * scale * 30e-3);
  EXPECT_LT(std::abs(r.moment_y), 1e-12 * scale * 30e-3);
}

TEST(FilmVerification, MirroredPoseGivesMirroredLoads) {
  // Mirror x → −x (θ → −θ): e_x, θ_y and u change sign. The mesh's diagonals do not mirror,
  // so the loads agree to discretisation error (measured ~1e-3 at 40×40), not round-off.
  const io::Case rough = io::load_case(pg::testing::baseline_case()).value;
  film::FilmSolver solver(rough);
  film::FilmState s = solver.nominal_state(37 * kPi / 180);
  s.ecc_x = 2e-6;
  s.ecc_y = -4e-6;
  s.tilt_x = 1e-4;
  s.tilt_y = 5e-5;
  s.ecc_y_rate = 1e-4;
  const film::FilmLoads a = solver.solve(s);
  film::FilmState m = s;
  m.ecc_x = -s.ecc_x;
  m.tilt_y = -s.tilt_y;
  m.sliding_velocity = -s.sliding_velocity;
  const film::FilmLoads b = solver.solve(m);
  constexpr double kMirrorTol = 1e-2;
  const double f = std::hypot(a.force_x, a.force_y);
  const double mo = std::hypot(a.moment_x, a.moment_y);
  EXPECT_NEAR(b.force_x, -a.force_x, kMirrorTol * f);
  EXPECT_NEAR(b.force_y, a.force_y, kMirrorTol * f);
  EXPECT_NEAR(b.moment_x, a.moment_x, kMirrorTol * mo);
  EXPECT_NEAR(b.moment_y, -a.moment_y, kMirrorTol * mo);
  EXPECT_NEAR(b.moft, a.moft, 1e-15);
}

TEST(FilmVerification, VanishingRoughnessGivesTheSmoothSolution) {
  film::FilmState s = gap(30e-3);
  s.chamber_pressure = 16e6;
  s.sliding_velocity = 1.2566;
  s.axial_velocity = -1.0;
  s.ecc_y = 0.6 * c;
  s.tilt_x = 1e-4;
  film::FilmSolver smooth(make_case(40, 40, "reynolds"));
  const film::FilmLoads a = smooth.solve(s);
  film::FilmSolver tiny(
      make_case(40, 40, "reynolds",
                {"surfaces.piston_roughness=1e-6 um", "surfaces.bore_roughness=1e-6 um"}));
  const film::FilmLoads b = tiny.solve(s);
  // H ≥ 3e3: every factor is 1 to round-off, Φs(H) ~ e^(−750), no contact.
  constexpr double kSmoothLimitTol = 1e-9;
  EXPECT_NEAR(b.force_y, a.force_y, kSmoothLimitTol * std::abs(a.force_y));
  EXPECT_NEAR(b.moment_x, a.moment_x, kSmoothLimitTol * std::abs(a.moment_x));
  EXPECT_NEAR(b.leakage_outer_poiseuille, a.leakage_outer_poiseuille,
              kSmoothLimitTol * a.leakage_outer_poiseuille);
  EXPECT_EQ(b.contact_force, 0.0);
}

TEST(FilmVerification, SnappedAndMappedMeshesAgree) {
  // The baseline case (rough, Reynolds cavitation) at the example pose of the issue.
  auto loads = [](const std::string& mesh, int n) {
    const io::Case cs = io::load_case(pg::testing::baseline_case(),
                                      {"film.mesh=\"" + mesh + "\"", "film.edge_grading=0",
                                       "film.elements_circumferential=" + std::to_string(n),
                                       "film.elements_axial=" + std::to_string(n)})
                            .value;
    film::FilmSolver solver(cs);
    film::FilmState s = solver.nominal_state(37 * kPi / 180);
    s.ecc_x = 2e-6;
    s.ecc_y = -4e-6;
    s.tilt_x = 1e-4;
    return solver.solve(s);
  };
  const auto m40 = loads("mapped", 40);
  const auto s40 = loads("snapped", 40);
  const auto m80 = loads("mapped", 80);
  const auto s80 = loads("snapped", 80);
  const double d40 = std::abs(s40.force_y - m40.force_y) / std::abs(m80.force_y);
  const double d80 = std::abs(s80.force_y - m80.force_y) / std::abs(m80.force_y);
  std::printf("snapped vs mapped: |ΔF_y|/F_y = %.2e at 40, %.2e at 80\n", d40, d80);
  // Both are O(h²) discretisations of the same problem: they differ by discretisation error
  // (a few 1e-3 at 40) and the difference shrinks with refinement.
  EXPECT_LT(d40, 1e-2);
  EXPECT_LT(d80, d40);
  EXPECT_NEAR(s40.leakage_outer_poiseuille, m40.leakage_outer_poiseuille,
              1e-2 * m80.leakage_outer_poiseuille);
}

TEST(FilmVerification, ReynoldsCavitationIsAComplementaritySolution) {
  const io::Case cs = io::load_case(pg::testing::baseline_case()).value;
  film::FilmSolver solver(cs);
  film::FilmState s = solver.nominal_state(90 * kPi / 180);
  s.ecc_x = 6e-6;
  s.ecc_y = -8e-6;
  s.tilt_x = 2e-4;
  s.ecc_x_rate = 2e-4;
  const auto& r = solver.solve(s);
  ASSERT_GT(r.cavitated_area_fraction, 0.0) << "the pose must cavitate for this test";
  const auto& fem = solver.fem();
  const double p_scale = s.chamber_pressure;
  // Residual scale: the size of the terms K_ij p_j that cancel in K p − F (the solver's own
  // round-off tolerance is 1e-12 of that; the test allows 1e-11). Off-diagonal entries only
  // (constrained rows are identity rows), and the largest |p|, which on this contacting pose is the
  // hydrodynamic spike next to the contact (docs/results-baseline.md, mesh study), not p_DC.
  const auto& k = fem.constrained_matrix();
  double k_scale = 0.0;
  for (int col = 0; col < k.outerSize(); ++col) {
    for (Eigen::SparseMatrix<double>::InnerIterator it(k, col); it; ++it) {
      if (it.row() != it.col()) k_scale = std::max(k_scale, std::abs(it.value()));
    }
  }
  double p_max = 0.0;
  for (int n = 0; n < fem.num_nodes(); ++n) p_max = std::max(p_max, std::abs(fem.pressure()[n]));
  const double r_scale = k_scale * p_max;
  for (int n = 0; n < fem.num_nodes(); ++n) {
    const auto st = fem.status(n);
    if (st == pg::fem::NodeStatus::kInactive) continue;
    EXPECT_GE(fem.pressure()[n], -1e-9 * p_scale) << n;  // p ≥ p_cav = 0
    if (st == pg::fem::NodeStatus::kCavitated) {
      EXPECT_EQ(fem.pressure()[n], 0.0);
      EXPECT_GE(fem.node_residual(n), -1e-11 * r_scale) << n;  // multiplier ≥ 0
    } else if (st == pg::fem::NodeStatus::kFree) {
      EXPECT_NEAR(fem.node_residual(n), 0.0, 1e-11 * r_scale) << n;  // equation holds
    }
  }
}

TEST(FilmVerification, ReynoldsEqualsNoneWhenNothingCavitates) {
  film::FilmState s = gap(30e-3);
  s.chamber_pressure = 16e6;
  s.ecc_y = 0.5 * c;
  s.axial_velocity = 0.5;
  film::FilmSolver none(make_case(40, 40, "none"));
  film::FilmSolver reyn(make_case(40, 40, "reynolds"));
  const film::FilmLoads a = none.solve(s);
  const film::FilmLoads b = reyn.solve(s);
  EXPECT_EQ(b.cavitated_area_fraction, 0.0);
  EXPECT_EQ(b.active_set_iterations, 1);
  EXPECT_DOUBLE_EQ(a.force_y, b.force_y);
  EXPECT_DOUBLE_EQ(a.leakage_outer_poiseuille, b.leakage_outer_poiseuille);
}

namespace {
// Spinning eccentric piston whose cavitated zone reaches both edges: Poiseuille leakage at
// the two edges (Reynolds cavitation, uniform mapped mesh).
struct EdgeLeakage {
  double outer, inner;
};
EdgeLeakage cavitating_edge_leakage(int n, double chamber_pressure) {
  film::FilmSolver solver(make_case(n, n, "reynolds"));
  film::FilmState s = gap(20e-3);
  s.sliding_velocity = 1500 * 2 * kPi / 60 * R;
  s.ecc_y = 0.6 * c;
  s.chamber_pressure = chamber_pressure;
  const auto& r = solver.solve(s);
  EXPECT_GT(r.cavitated_area_fraction, 0.2);  // the cavity spans the gap
  return {r.leakage_outer_poiseuille, r.leakage_inner_poiseuille};
}
}  // namespace

// The consistent edge flux leaves out the Reynolds source of fully cavitated triangles
// beside the edge (FilmWorkspace::edge_poiseuille_flux). Reference: the Richardson
// extrapolation of the 80 and 160 meshes (second order). Before that change the 40 × 40
// leakage was 3.3 % low at both edges and converged at first order (1.6 % at 80, 0.8 % at
// 160).
TEST(FilmVerification, CavitatingEdgeLeakageIsSecondOrder) {
  // The cavitation boundary moves from node to node as the mesh is refined, so the error
  // does not fall exactly by four per refinement: the order is asserted over two doublings
  // (20 → 80) and the 40 × 40 error against the extrapolated reference.
  constexpr double kMinOrder = 1.6;
  constexpr double kMaxError40 = 5e-3;  // measured up to 3.1e-3 (first order gave 3.3e-2)
  for (const double p_dc : {0.0, 0.1e6}) {
    std::vector<EdgeLeakage> q;
    for (int n : {20, 40, 80, 160}) q.push_back(cavitating_edge_leakage(n, p_dc));
    for (const auto edge : {&EdgeLeakage::outer, &EdgeLeakage::inner}) {
      const double expected = q[3].*edge + (q[3].*edge - q[2].*edge) / 3.0;
      // Order over two doublings: log4 of the ratio of the 20 and 80 errors.
      const double order =
          0.5 * std::log2(std::abs(q[0].*edge - expected) / std::abs(q[2].*edge - expected));
      const double err40 = std::abs(q[1].*edge - expected) / std::abs(expected);
      std::printf(
          "cavitating edge (p_DC = %.1f MPa, %s): Q = %.6e (ref), 20/40/80/160: "
          "%.5e %.5e %.5e %.5e, 40 x 40 error %.2e, order 20 -> 80 %.2f\n",
          p_dc * 1e-6, edge == &EdgeLeakage::outer ? "outer" : "inner", expected, q[0].*edge,
          q[1].*edge, q[2].*edge, q[3].*edge, err40, order);
      report(edge == &EdgeLeakage::outer ? "cavitating outer edge, Poiseuille leakage"
                                         : "cavitating inner edge, Poiseuille leakage",
             expected, q[1].*edge, order);
      EXPECT_GT(order, kMinOrder);
      EXPECT_LT(err40, kMaxError40);
    }
  }
}
