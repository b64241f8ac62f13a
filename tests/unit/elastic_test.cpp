// The film side of the elastic solids, without deal.II (docs/theory.md "Solid bodies"): the
// transfer between film mesh and surface grid, the FFT application of a circulant operator,
// the operator cache's checks, the bodies' descriptions and the [elastic] case keys.
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <numbers>
#include <random>
#include <string>
#include <vector>

#include "core/error.hpp"
#include "elastic/influence_operator.hpp"
#include "elastic/operator_cache.hpp"
#include "elastic/surface_transfer.hpp"
#include "film/elastic_bodies.hpp"
#include "io/loader.hpp"
#include "test_support.hpp"

namespace el = pg::elastic;
namespace fs = std::filesystem;

namespace {

constexpr double kTwoPi = 2.0 * std::numbers::pi;
// Sums of a few hundred products of O(1) numbers: 1e-12 relative is round-off.
constexpr double kRoundOff = 1e-12;

el::SurfaceGrid grid(int nt, int na) { return {nt, na, 8e-3, 0.0, 66e-3}; }

// Film columns clustered like the film's graded mesh, strictly increasing in [0, 2π).
std::vector<double> graded_columns(int n, double shift) {
  std::vector<double> t(n);
  for (int i = 0; i < n; ++i) {
    const double x = kTwoPi * i / n;
    t[i] = x - 0.3 * std::sin(x) + shift;
  }
  return t;
}

std::vector<double> rows(int n, double lo, double hi) {
  std::vector<double> s(n);
  for (int j = 0; j < n; ++j) s[j] = lo + (hi - lo) * j / (n - 1);
  return s;
}

// ∫∫ of the film's bilinear interpolant: trapezoid weights in θ (periodic) and in s.
double film_integral(const std::vector<double>& theta, const std::vector<double>& s,
                     const std::vector<double>& p, double radius) {
  const std::size_t nt = theta.size();
  double total = 0;
  for (std::size_t j = 0; j < s.size(); ++j) {
    const double ws =
        0.5 * ((j + 1 < s.size() ? s[j + 1] - s[j] : 0.0) + (j > 0 ? s[j] - s[j - 1] : 0.0));
    for (std::size_t i = 0; i < nt; ++i) {
      const double next = i + 1 < nt ? theta[i + 1] : theta[0] + kTwoPi;
      const double prev = i > 0 ? theta[i - 1] : theta[nt - 1] - kTwoPi;
      total += p[j * nt + i] * ws * 0.5 * (next - prev) * radius;
    }
  }
  return total;
}

}  // namespace

TEST(ElasticTransfer, ConstantFieldGivesConstantPatches) {
  const el::SurfaceGrid g = grid(12, 6);
  el::SurfaceTransfer t(g, 40, 41);
  const auto theta = graded_columns(40, 0.05);
  const auto s = rows(41, 0.0, g.length);
  const std::vector<double> p(40 * 41, 7e6);
  std::vector<double> out(g.size());
  t.to_patches(theta, s, p, 0.0, 0.0, out);
  for (double v : out) EXPECT_NEAR(v, 7e6, 7e6 * kRoundOff);
}

TEST(ElasticTransfer, OutsideTheFilmThePatchesCarryTheGivenPressures) {
  // Film rows over [20, 40] mm of a 66 mm surface with 6 rings of 11 mm: ring 0 lies before
  // the film (p_before), rings 4 and 5 after it (p_after); ring 1 [11, 22] is 9/11 p_before.
  const el::SurfaceGrid g = grid(8, 6);
  el::SurfaceTransfer t(g, 10, 5);
  const auto theta = graded_columns(10, 0.0);
  const auto s = rows(5, 20e-3, 40e-3);
  const std::vector<double> p(50, 0.0);
  std::vector<double> out(g.size());
  t.to_patches(theta, s, p, 1e6, 16e6, out);
  for (int k = 0; k < 8; ++k) {
    EXPECT_NEAR(out[k], 1e6, 1e6 * kRoundOff);
    EXPECT_NEAR(out[8 + k], 1e6 * 9.0 / 11.0, 1e6 * 1e-9);
    EXPECT_NEAR(out[4 * 8 + k], 16e6, 16e6 * kRoundOff);
    EXPECT_NEAR(out[5 * 8 + k], 16e6, 16e6 * kRoundOff);
  }
}

TEST(ElasticTransfer, PatchPressuresCarryTheFilmsLoad) {
  // Σ A p_patch = ∫∫ p dA exactly (the hat functions integrated exactly), for a rough field
  // on graded columns that do not line up with the patches and a film shorter than the grid.
  const el::SurfaceGrid g = grid(32, 24);
  el::SurfaceTransfer t(g, 40, 41);
  const auto theta = graded_columns(40, 0.11);
  const auto s = rows(41, 7e-3, 51e-3);
  std::mt19937 gen(1);
  std::uniform_real_distribution<double> u(0.0, 300e6);
  std::vector<double> p(40 * 41);
  for (double& x : p) x = u(gen);
  std::vector<double> out(g.size());
  t.to_patches(theta, s, p, 0.0, 0.0, out);
  double patches = 0;
  for (double v : out) patches += v * g.patch_area();
  const double film = film_integral(theta, s, p, g.radius);
  EXPECT_NEAR(patches / film, 1.0, kRoundOff * 100);  // 1000 patch sums of 10^3 terms
}

TEST(ElasticTransfer, LinearFieldsAreReproduced) {
  // p linear in s over the whole surface: the patch means are the values at the centres; and
  // patch values linear in s read back at the film nodes (between the first and last centre)
  // are exact.
  const el::SurfaceGrid g = grid(16, 8);
  el::SurfaceTransfer t(g, 24, 9);
  const auto theta = graded_columns(24, 0.0);
  const auto s = rows(9, 0.0, g.length);
  auto field = [](double z) { return 3e6 + 5e8 * z; };
  std::vector<double> p(24 * 9);
  for (int j = 0; j < 9; ++j) std::fill_n(p.begin() + j * 24, 24, field(s[j]));
  std::vector<double> out(g.size());
  t.to_patches(theta, s, p, 0.0, 0.0, out);
  for (int l = 0; l < 8; ++l) {
    for (int k = 0; k < 16; ++k) EXPECT_NEAR(out[l * 16 + k], field(g.s_centre(l)), 1e-6);
  }
  const auto inner = rows(9, g.s_centre(0), g.s_centre(7));
  std::vector<double> film(24 * 9);
  t.to_film(out, theta, inner, film);
  for (int j = 0; j < 9; ++j) {
    for (int i = 0; i < 24; ++i) EXPECT_NEAR(film[j * 24 + i], field(inner[j]), 1e-6);
  }
}

TEST(ElasticTransfer, ReadBackIsPeriodicInTheta) {
  // A patch field cos θ_k: read back at θ and at θ + 2π − tiny gives the same value, and the
  // bilinear read-back of cos is within its interpolation error (Δθ²/8).
  const el::SurfaceGrid g = grid(32, 4);
  el::SurfaceTransfer t(g, 3, 2);
  std::vector<double> d(g.size());
  for (int l = 0; l < 4; ++l) {
    for (int k = 0; k < 32; ++k) d[l * 32 + k] = std::cos(g.theta_centre(k));
  }
  const std::vector<double> theta{0.0, 1.0, kTwoPi - 1e-12};
  const std::vector<double> s{10e-3, 20e-3};
  std::vector<double> film(6);
  t.to_film(d, theta, s, film);
  EXPECT_NEAR(film[0], film[2], 1e-9);
  const double bound = g.dtheta() * g.dtheta() / 8;
  EXPECT_NEAR(film[0], 1.0, bound);
  EXPECT_NEAR(film[1], std::cos(1.0), bound);
}

TEST(ElasticTransfer, FilmsLargerThanTheBuffersAreRefused) {
  const el::SurfaceGrid g = grid(8, 4);
  el::SurfaceTransfer t(g, 4, 4);
  const auto theta = graded_columns(5, 0.0);
  const auto s = rows(4, 0.0, g.length);
  std::vector<double> p(20);
  std::vector<double> out(g.size());
  EXPECT_THROW(t.to_patches(theta, s, p, 0, 0, out), pg::SolverError);
}

namespace {

el::OperatorData random_circulant(int nt, int na, unsigned seed) {
  el::OperatorData d;
  d.form = el::OperatorForm::kCirculant;
  d.grid = grid(nt, na);
  std::mt19937 gen(seed);
  std::uniform_real_distribution<double> u(-1e-14, 1e-13);
  d.coefficients.resize(static_cast<std::size_t>(na) * na * nt);
  for (double& c : d.coefficients) c = u(gen);
  d.chamber_response.resize(nt * na);
  for (double& c : d.chamber_response) c = u(gen);
  d.patch_area.assign(nt * na, d.grid.patch_area());
  d.description = "test\n";
  return d;
}

}  // namespace

TEST(ElasticOperatorApply, FftEqualsTheDenseProduct) {
  // Odd and even n_theta (FFTW's r2c halves differ), several rings.
  for (const auto& [nt, na] : {std::pair{12, 5}, std::pair{9, 3}, std::pair{32, 24}}) {
    const el::OperatorData d = random_circulant(nt, na, 5);
    const std::vector<double> dense = d.dense();
    el::InfluenceOperator op(d);
    const int n = nt * na;
    std::vector<double> p(n);
    std::mt19937 gen(9);
    std::uniform_real_distribution<double> u(0.0, 1e8);
    for (double& x : p) x = u(gen);
    std::vector<double> got(n);
    op.apply(p, 2e7, got);
    double scale = 0;
    for (int r = 0; r < n; ++r) {
      double want = d.chamber_response[r] * 2e7;
      for (int c = 0; c < n; ++c) want += dense[static_cast<std::size_t>(r) * n + c] * p[c];
      scale = std::max(scale, std::abs(want));
      EXPECT_NEAR(got[r], want, 1e-11 * 1e-13 * 1e8 * n) << nt << "x" << na << " row " << r;
    }
    EXPECT_GT(scale, 0.0);
  }
}

TEST(ElasticOperatorApply, WrongSizesAreRefused) {
  el::OperatorData d = random_circulant(8, 4, 1);
  d.coefficients.pop_back();
  EXPECT_THROW(el::InfluenceOperator{d}, pg::SolverError);
  el::InfluenceOperator op(random_circulant(8, 4, 1));
  std::vector<double> p(31);
  std::vector<double> out(32);
  EXPECT_THROW(op.apply(p, 0, out), pg::SolverError);
}

namespace {

fs::path temp_dir(const std::string& name) {
  const fs::path d =
      fs::temp_directory_path() / ("pg_elastic_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

std::vector<char> bytes_of(const fs::path& f) {
  std::ifstream in(f, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

void write_bytes(const fs::path& f, const std::vector<char>& b) {
  std::ofstream out(f, std::ios::binary | std::ios::trunc);
  out.write(b.data(), static_cast<std::streamsize>(b.size()));
}

}  // namespace

TEST(ElasticCache, RoundTripIsExact) {
  const fs::path dir = temp_dir("roundtrip");
  el::OperatorData d = random_circulant(8, 4, 2);
  d.cells = 123;
  d.dofs = 4567;
  d.build_seconds = 1.5;
  write_operator(dir / "op.pgop", d);
  const el::CacheRead r = el::read_operator(dir / "op.pgop", d.description);
  ASSERT_EQ(r.status, el::CacheStatus::kLoaded) << r.reason;
  EXPECT_EQ(r.data.coefficients, d.coefficients);
  EXPECT_EQ(r.data.chamber_response, d.chamber_response);
  EXPECT_EQ(r.data.patch_area, d.patch_area);
  EXPECT_EQ(r.data.form, d.form);
  EXPECT_EQ(r.data.grid.n_theta, 8);
  EXPECT_EQ(r.data.grid.n_axial, 4);
  EXPECT_EQ(r.data.grid.radius, d.grid.radius);
  EXPECT_EQ(r.data.cells, 123U);
  EXPECT_EQ(r.data.dofs, 4567U);
  EXPECT_EQ(r.data.build_seconds, 1.5);
  // No temporary file is left beside it.
  EXPECT_EQ(std::distance(fs::directory_iterator(dir), fs::directory_iterator()), 1);
  fs::remove_all(dir);
}

TEST(ElasticCache, DamagedOrForeignFilesAreNeverUsed) {
  const fs::path dir = temp_dir("damaged");
  const el::OperatorData d = random_circulant(8, 4, 3);
  const fs::path f = dir / "op.pgop";
  write_operator(f, d);
  const std::vector<char> good = bytes_of(f);

  EXPECT_EQ(el::read_operator(dir / "none.pgop", d.description).status, el::CacheStatus::kMissing);
  EXPECT_EQ(el::read_operator(f, "another body\n").status, el::CacheStatus::kMismatch);

  std::vector<char> b = good;
  b[b.size() / 2] ^= 0x10;  // one flipped bit in the coefficients
  write_bytes(f, b);
  EXPECT_EQ(el::read_operator(f, d.description).status, el::CacheStatus::kCorrupt);

  b.assign(good.begin(), good.begin() + static_cast<std::ptrdiff_t>(good.size() / 3));
  write_bytes(f, b);  // truncated
  EXPECT_EQ(el::read_operator(f, d.description).status, el::CacheStatus::kCorrupt);

  write_bytes(f, {'h', 'e', 'l', 'l', 'o'});
  EXPECT_EQ(el::read_operator(f, d.description).status, el::CacheStatus::kCorrupt);

  // Another format version with a valid checksum: mismatched, not read.
  b = good;
  const std::uint32_t v = el::kCacheFormatVersion + 1;
  std::memcpy(b.data() + 8, &v, sizeof v);
  const std::size_t body = b.size() - 8;
  const std::uint64_t sum = pg::fnv1a64(b.data(), body);
  std::memcpy(b.data() + body, &sum, sizeof sum);
  write_bytes(f, b);
  const el::CacheRead r = el::read_operator(f, d.description);
  EXPECT_EQ(r.status, el::CacheStatus::kMismatch);
  EXPECT_NE(r.reason.find("version"), std::string::npos) << r.reason;
  fs::remove_all(dir);
}

TEST(ElasticBodies, EveryInputThatShapesTheOperatorChangesItsKey) {
  const auto base = pg::io::load_case(pg::testing::baseline_case()).value;
  const std::string key = el::cache_file_name(pg::film::bushing_body(base));
  for (const std::string set :
       {"elastic.bushing_outer_radius=\"12 mm\"", "surfaces.bore_youngs_modulus=\"110 GPa\"",
        "surfaces.bore_poisson=0.33", "elastic.grid_circumferential=16", "elastic.grid_axial=12",
        "elastic.cells_per_patch_axial=2", "elastic.bushing_radial_cells=3",
        "bore.cylinder_length=\"60 mm\"", "bore.clearance=\"0.02 mm\"",
        "elastic.bushing_support=\"block_ring\""}) {
    const auto c = pg::io::load_case(pg::testing::baseline_case(), {set}).value;
    EXPECT_NE(el::cache_file_name(pg::film::bushing_body(c)), key) << set;
  }
  // The block moving (a tilt sweep at fixed z_case, or another z_case) does not.
  const auto moved =
      pg::io::load_case(pg::testing::baseline_case(), {"bore.block_position=\"26 mm\""}).value;
  EXPECT_EQ(el::cache_file_name(pg::film::bushing_body(moved)), key);
  const std::string piston = el::cache_file_name(pg::film::piston_body(base));
  const auto hollow =
      pg::io::load_case(pg::testing::baseline_case(), {"elastic.piston_bore_radius=\"4 mm\""})
          .value;
  EXPECT_NE(el::cache_file_name(pg::film::piston_body(hollow)), piston);
}

TEST(ElasticCaseKeys, DefaultsAndRulesBetweenKeys) {
  const auto c = pg::io::load_case(pg::testing::baseline_case());
  // R_c + 3 mm by default (docs/model.md §13), marked derived.
  ASSERT_TRUE(c.value.elastic.bushing_outer_radius.has_value());
  EXPECT_NEAR(*c.value.elastic.bushing_outer_radius, 8.015e-3 + 3e-3, 1e-15);
  EXPECT_EQ(c.origin.at("elastic.bushing_outer_radius"), pg::io::Origin::kDerived);

  auto error = [](const std::vector<std::string>& sets) -> std::string {
    try {
      pg::io::load_case(pg::testing::baseline_case(), sets);
    } catch (const pg::InputError& e) {
      return e.what();
    }
    return "";
  };
  EXPECT_NE(error({"elastic.bushing_outer_radius=\"8 mm\""}).find("elastic.bushing_outer_radius"),
            std::string::npos);
  EXPECT_NE(error({"elastic.piston_bore_radius=\"8 mm\""}).find("elastic.piston_bore_radius"),
            std::string::npos);
  EXPECT_NE(error({"elastic.cells_per_patch_circumferential=3"})
                .find("elastic.cells_per_patch_circumferential"),
            std::string::npos);
  EXPECT_NE(error({"elastic.block_ring_outer_radius=\"30 mm\""}).find("block_ring"),
            std::string::npos);
  EXPECT_NE(error({"elastic.bushing_mesh=\"no-such.msh\""}).find("no such file"),
            std::string::npos);
  EXPECT_NE(error({"elastic.bushing_support=\"glued\""}).find("elastic.bushing_support"),
            std::string::npos);
  EXPECT_NE(error({"elastic.grid_axial=1"}).find("elastic.grid_axial"), std::string::npos);
  // A hollow piston may have an odd count (its mesh has no core).
  EXPECT_EQ(
      error({"elastic.piston_bore_radius=\"4 mm\"", "elastic.cells_per_patch_circumferential=3"}),
      "");
}

TEST(ElasticBodies, InvalidSpecsNameTheQuantity) {
  el::BodySpec b;
  b.kind = el::BodyKind::kBushing;
  b.surface_radius = 8e-3;
  b.outer_radius = 7e-3;
  b.length = 66e-3;
  b.material = {100e9, 0.34};
  try {
    el::validate(b);
    FAIL() << "no error";
  } catch (const pg::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("outer radius"), std::string::npos) << e.what();
  }
}
