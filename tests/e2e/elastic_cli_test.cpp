// `pistongap elastic` end to end: operators built by the helper into the cache, then loaded
// from it without deal.II; a damaged cache file rebuilt, never used; bad input refused
// before any work; the result-folder contract; the baseline case itself.
#include <gtest/gtest.h>

#include <chrono>
#include <csignal>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <thread>
#include <vector>

#include <nlohmann/json.hpp>

#include "e2e/run_cli.hpp"

using pg::testing::baseline_case;
using pg::testing::quoted;
using pg::testing::read_file;
using pg::testing::run_cli;
using pg::testing::scratch_dir;

namespace fs = std::filesystem;

namespace {

// 8 × 4 patches: a few seconds for both bodies.
const std::string kCoarse =
    " --set elastic.grid_circumferential=8 --set elastic.grid_axial=4 "
    "--set elastic.bushing_radial_cells=1 --set elastic.piston_radial_cells=1";

std::string elastic(const fs::path& cache, const std::string& more = "") {
  return "elastic " + quoted(baseline_case()) + kCoarse + " --cache-dir " + quoted(cache) + more;
}

int count(const std::string& text, const std::string& what) {
  int n = 0;
  for (auto p = text.find(what); p != std::string::npos; p = text.find(what, p + 1)) ++n;
  return n;
}

// The VTU structure deal.II writes (base64 zlib blocks, so the values are not read here):
// an UnstructuredGrid with the displacement vector, its radial part and the cells' material.
std::string vtu_problem(const fs::path& file) {
  const std::string text = read_file(file);
  if (text.find("<VTKFile type=\"UnstructuredGrid\"") == std::string::npos) return "not a VTU";
  for (const char* a : {"Name=\"displacement\" NumberOfComponents=\"3\"",
                        "Name=\"radial_displacement\"", "Name=\"material\""}) {
    if (text.find(a) == std::string::npos) return std::string("no ") + a;
  }
  return "";
}

}  // namespace

TEST(ElasticCli, BuildsIntoTheCacheThenLoadsWithoutTheHelper) {
  const auto dir = scratch_dir("elastic-cache");
  const auto cache = dir / "cache";
  const auto out = dir / "out";
  const auto r = run_cli(elastic(cache, " --out " + quoted(out)), dir);
  ASSERT_EQ(r.exit_code, 0) << r.out << r.err;
  EXPECT_EQ(count(r.out, "missing (no cache file): building"), 2) << r.out;
  EXPECT_EQ(count(r.out, " built  "), 2) << r.out;
  for (const char* f : {"elastic.json", "case.resolved.toml", "command.txt", "bushing_uniform.vtu",
                        "bushing_patch.vtu", "piston_uniform.vtu", "piston_patch.vtu"}) {
    EXPECT_TRUE(fs::exists(out / f)) << f;
  }
  for (const char* f : {"bushing_uniform.vtu", "piston_patch.vtu"}) {
    EXPECT_EQ(vtu_problem(out / f), "") << f;
  }
  const auto j = nlohmann::json::parse(read_file(out / "elastic.json"));
  ASSERT_EQ(j["bodies"].size(), 2U);
  for (const auto& b : j["bodies"]) {
    EXPECT_EQ(b["operator"], "circulant");
    EXPECT_EQ(b["grid_circumferential"], 8);
    EXPECT_GT(b["uniform_displacement_per_MPa_m"].get<double>(), 0.0);
    EXPECT_TRUE(fs::exists(b["cache_file"].get<std::string>()));
  }
  // The resolved case reproduces the bodies: it loads, and gives the same cache files.
  const auto again = run_cli(
      "elastic " + quoted(out / "case.resolved.toml") + " --cache-dir " + quoted(cache), dir);
  ASSERT_EQ(again.exit_code, 0) << again.err;
  EXPECT_EQ(count(again.out, " loaded  "), 2) << again.out;
  EXPECT_EQ(again.out.find("meshing"), std::string::npos) << "the helper ran: " << again.out;
}

TEST(ElasticCli, ADamagedCacheFileIsRebuiltNeverUsed) {
  const auto dir = scratch_dir("elastic-damaged");
  const auto cache = dir / "cache";
  ASSERT_EQ(run_cli(elastic(cache), dir).exit_code, 0);
  std::vector<fs::path> files;
  for (const auto& e : fs::directory_iterator(cache)) files.push_back(e.path());
  ASSERT_EQ(files.size(), 2U);
  {
    std::fstream f(files[0], std::ios::in | std::ios::out | std::ios::binary);
    f.seekp(200);
    f.put('\x7f');
  }
  const auto r = run_cli(elastic(cache), dir);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(count(r.out, "corrupt (checksum mismatch"), 1) << r.out;
  EXPECT_EQ(count(r.out, " built  "), 1) << r.out;
  EXPECT_EQ(count(r.out, " loaded  "), 1) << r.out;
  const auto after = run_cli(elastic(cache), dir);
  EXPECT_EQ(count(after.out, " loaded  "), 2) << after.out;
}

TEST(ElasticCli, BadInputIsRefusedBeforeAnyWork) {
  const auto dir = scratch_dir("elastic-bad");
  const auto out = dir / "out";
  const auto cache = dir / "cache";
  auto r = run_cli(elastic(cache, " --set elastic.grid_axial=1 --out " + quoted(out)), dir);
  EXPECT_EQ(r.exit_code, 3);
  EXPECT_NE(r.err.find("elastic.grid_axial"), std::string::npos) << r.err;
  r = run_cli(elastic(cache, " --set elastic.grid_axail=10"), dir);
  EXPECT_EQ(r.exit_code, 3);
  EXPECT_NE(r.err.find("elastic.grid_axial"), std::string::npos) << "no suggestion: " << r.err;
  r = run_cli(elastic(cache, " --set 'elastic.bushing_outer_radius=\"11\"'"), dir);
  EXPECT_EQ(r.exit_code, 3);
  EXPECT_NE(r.err.find("unit"), std::string::npos) << r.err;
  r = run_cli(elastic(cache, " --set 'elastic.bushing_mesh=\"nothing.msh\"'"), dir);
  EXPECT_EQ(r.exit_code, 3);
  EXPECT_NE(r.err.find("no such file"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(out));
  EXPECT_FALSE(fs::exists(cache));
}

TEST(ElasticCli, AnExistingResultFolderIsReplacedOnlyWithOverwrite) {
  const auto dir = scratch_dir("elastic-out");
  const auto out = dir / "out";
  const auto cache = dir / "cache";
  ASSERT_EQ(run_cli(elastic(cache, " --out " + quoted(out)), dir).exit_code, 0);
  const std::string before = read_file(out / "elastic.json");
  auto r = run_cli(elastic(cache, " --out " + quoted(out)), dir);
  EXPECT_EQ(r.exit_code, 3);
  EXPECT_NE(r.err.find("--overwrite"), std::string::npos) << r.err;
  EXPECT_EQ(read_file(out / "elastic.json"), before);
  r = run_cli(elastic(cache, " --out " + quoted(out) + " --overwrite"), dir);
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(read_file(out / "elastic.json"), before);  // "cache": "loaded" now
}

TEST(ElasticCli, AMissingHelperIsAClearFailure) {
  const auto dir = scratch_dir("elastic-helper");
  ::setenv("PISTONGAP_SOLID", "/nonexistent/pistongap-solid", 1);
  const auto r = run_cli(elastic(dir / "cache", " --out " + quoted(dir / "out")), dir);
  ::unsetenv("PISTONGAP_SOLID");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("/nonexistent/pistongap-solid"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir / "out"));
}

TEST(ElasticCli, TheBaselineCaseBuildsBothBodiesAndWritesTheFields) {
  // The command on the paper's case at the default grids (about 50 s: the solid
  // piston's factorisation is most of it).
  const auto dir = scratch_dir("elastic-baseline");
  const auto out = dir / "out";
  const auto r = run_cli("elastic " + quoted(baseline_case()) + " --cache-dir " +
                             quoted(dir / "cache") + " --out " + quoted(out),
                         dir);
  ASSERT_EQ(r.exit_code, 0) << r.out << r.err;
  const auto j = nlohmann::json::parse(read_file(out / "elastic.json"));
  const auto& bushing = j["bodies"][0];
  const auto& piston = j["bodies"][1];
  EXPECT_EQ(bushing["grid_circumferential"], 32);
  EXPECT_EQ(bushing["grid_axial"], 24);
  // Under 1 MPa everywhere, at mid-length: the bushing's bore grows by Lamé's 19.04 nm (plane
  // strain, outer surface held: a = 8.015, b = 11.015 mm, brass); the solid steel piston,
  // free in z beyond its held head, shrinks by p R (1 − ν) / E = 26.67 nm. 0.5 % is the
  // issue's bound for Lamé; 1 % for the piston, 33 mm (4 radii) from its held end (observed:
  // 19.037 and 26.666 nm). The largest values are at the free ends (23.2 and 26.9 nm).
  EXPECT_NEAR(bushing["uniform_mid_length_displacement_per_MPa_m"].get<double>(), 19.04e-9,
              0.005 * 19.04e-9);
  EXPECT_NEAR(piston["uniform_mid_length_displacement_per_MPa_m"].get<double>(), 26.67e-9,
              0.01 * 26.67e-9);
  for (const char* f :
       {"bushing_uniform.vtu", "bushing_patch.vtu", "piston_uniform.vtu", "piston_patch.vtu"}) {
    EXPECT_EQ(vtu_problem(out / f), "") << f;
  }
}

TEST(ElasticCli, ASignalStopsTheBuildCleanly) {
  // SIGINT or SIGTERM to pistongap alone while the helper factorises the baseline's bushing:
  // pistongap passes it on, exits 130 or 143, leaves no --out folder (the staging folder is
  // removed) and no cache file, whole or partial (cache files are renamed into place).
  using pg::testing::count_prefixed;
  using pg::testing::spawn_cli;
  using pg::testing::wait_exit;
  using pg::testing::wait_until;
  for (const auto& [sig, code] : {std::pair{SIGINT, 130}, std::pair{SIGTERM, 143}}) {
    const auto dir = scratch_dir("elastic-signal-" + std::to_string(sig));
    const auto cache = dir / "cache";
    const auto b = spawn_cli({"elastic", baseline_case().string(), "--cache-dir", cache.string(),
                              "--out", (dir / "out").string()},
                             dir, "elastic");
    ASSERT_GT(b.pid, 0);
    ASSERT_TRUE(wait_until([&] {
      return read_file(b.out).find("bushing: meshing") != std::string::npos;
    })) << read_file(b.out)
        << read_file(b.err);
    ::kill(b.pid, sig);
    EXPECT_EQ(wait_exit(b), code) << read_file(b.err);
    EXPECT_NE(read_file(b.err).find("ended by signal"), std::string::npos) << read_file(b.err);
    EXPECT_FALSE(fs::exists(dir / "out"));
    EXPECT_EQ(count_prefixed(dir, ".out"), 0);
    EXPECT_EQ(count_prefixed(cache, "bushing"), 0);
    EXPECT_EQ(count_prefixed(cache, "."), 0);
  }
}

TEST(ElasticCli, AFirstRunWithAnEmptyCacheBuildsTheOperatorsAndComputes) {
  // `pistongap run` of a finite-element case on a fresh machine: the cache is empty, so the
  // run builds both operators with the helper and then computes. Until 2026-12-17 the case
  // check before that built the film model, which reads the operators, and the run failed at
  // once (exit 3, "the bushing operator ... is missing"). Stopped by SIGTERM once it computes.
  using pg::testing::count_prefixed;
  using pg::testing::spawn_cli;
  using pg::testing::wait_exit;
  using pg::testing::wait_until;
  const auto dir = scratch_dir("elastic-first-run");
  const auto cache = dir / "cache";
  const auto out = dir / "out";
  ::setenv("PISTONGAP_CACHE_DIR", cache.c_str(), 1);
  const auto b = spawn_cli(
      {"run", baseline_case().string(), "--set", "elastic.model=\"finite_element\"", "--set",
       "elastic.grid_circumferential=8", "--set", "elastic.grid_axial=4", "--set",
       "elastic.bushing_radial_cells=1", "--set", "elastic.piston_radial_cells=1", "--set",
       "film.elements_circumferential=12", "--set", "film.elements_axial=8", "--out", out.string()},
      dir, "run");
  ::unsetenv("PISTONGAP_CACHE_DIR");
  ASSERT_GT(b.pid, 0);
  const auto built = [&] {
    return count_prefixed(cache, "bushing-") == 1 && count_prefixed(cache, "piston-") == 1;
  };
  const bool ready = wait_until(built);
  std::this_thread::sleep_for(std::chrono::milliseconds(500));
  ::kill(b.pid, SIGTERM);
  const int code = wait_exit(b);
  ASSERT_TRUE(ready) << read_file(b.out) << read_file(b.err);
  EXPECT_EQ(code, 143) << read_file(b.err);
  EXPECT_NE(read_file(b.out).find("building it with the finite-element helper"), std::string::npos)
      << read_file(b.out);
  EXPECT_EQ(nlohmann::json::parse(read_file(out / "summary.json"))["status"], "interrupted");
}

TEST(ElasticCli, CockedPosesConvergeFromTheRigidFilmOrByContinuation) {
  // docs/theory.md (coupled solver, continuation in the pose): 0.7 of the way from the
  // centre to the pose where the EHD baseline's dynamic run stops (49.8°, docs/results-ehd.md),
  // with the baseline's finite-element brass bushing and steel piston and Roelands oil.
  // Before 2026-12-17 the solve failed there (residual > 0.1 c after 200 evaluations); then
  // Newton from the rigid film stalled and the continuation from the centred piston
  // converged (107 Reynolds solves over 2 continuation states). Since the line search of
  // 2026-12-25 (steps cut by the residual's quadratic model, the next started at twice the
  // accepted length) Newton from the rigid film converges itself: measured 65 evaluations.
  const auto dir = scratch_dir("elastic-continuation");
  const auto cache = dir / "cache";
  const std::string ehd =
      quoted(pg::testing::source_dir() / "cases" / "zhao2021_baseline_ehd.toml");
  const auto built = run_cli("elastic " + ehd + " --cache-dir " + quoted(cache) + " --quiet", dir);
  ASSERT_EQ(built.exit_code, 0) << built.err;
  {
    std::ofstream pose(dir / "pose.toml");
    pose << "[pose]\nshaft_angle = \"49.81 deg\"\nouter_edge = \"-0.0023 mm\"\n"
            "inner_edge = \"33.0 mm\"\naxial_velocity = \"1.02055 m/s\"\n"
            "chamber_pressure = \"16 MPa\"\neccentricity_x = \"1.73544 um\"\n"
            "eccentricity_y = \"14.95676 um\"\ntilt_x = \"0.000892647 rad\"\n"
            "tilt_y = \"-9.60547e-05 rad\"\neccentricity_x_rate = \"0.001097831 m/s\"\n"
            "eccentricity_y_rate = \"-0.00070616 m/s\"\ntilt_x_rate = \"-0.003995607 rad/s\"\n"
            "tilt_y_rate = \"-0.06582961 rad/s\"\n";
  }
  ::setenv("PISTONGAP_CACHE_DIR", cache.c_str(), 1);
  const auto r = run_cli(
      "film " + ehd + " " + quoted(dir / "pose.toml") + " --json " + quoted(dir / "r.json"), dir);
  ::unsetenv("PISTONGAP_CACHE_DIR");
  ASSERT_EQ(r.exit_code, 0) << r.out << r.err;
  const auto j = nlohmann::json::parse(read_file(dir / "r.json"));
  EXPECT_LE(j["solver"]["coupled_residual"].get<double>(), 1e-6);  // elastic.tolerance
  EXPECT_LE(j["solver"]["coupled_iterations"].get<int>(), 200) << j["solver"].dump();
  // The pose itself (τ = 1): the outer edge 6.5 µm into the bore for rigid bodies. Until the
  // full-system Newton (2026-12-17) no solve converged there (the continuation on the
  // deformation stalled at τ = 0.906, residual 0.03 c after 400 evaluations). Now the film
  // is a piezoviscous, Hertzian one: measured p_max 2.64 GPa (above the viscosity's cap at
  // 703 MPa), MOFT +0.048 µm (the bodies take up the overlap); Newton from the rigid film
  // stalls and the continuation from the centred piston converges: 665 evaluations over 18
  // continuation states before the line search of 2026-12-25, 1369 over 16 since (its first
  // attempt from the rigid film runs longer before it stalls); elastic.max_iterations 1000
  // for this cold start.
  {
    std::ofstream pose(dir / "pose1.toml");
    pose << "[pose]\nshaft_angle = \"49.81 deg\"\nouter_edge = \"-0.0023 mm\"\n"
            "inner_edge = \"33.0 mm\"\naxial_velocity = \"1.02055 m/s\"\n"
            "chamber_pressure = \"16 MPa\"\neccentricity_x = \"2.4792 um\"\n"
            "eccentricity_y = \"21.3668 um\"\ntilt_x = \"1.27521e-3 rad\"\n"
            "tilt_y = \"-0.137221e-3 rad\"\neccentricity_x_rate = \"0.00156833 m/s\"\n"
            "eccentricity_y_rate = \"-0.0010088 m/s\"\ntilt_x_rate = \"-0.00570801 rad/s\"\n"
            "tilt_y_rate = \"-0.0940423 rad/s\"\n";
  }
  ::setenv("PISTONGAP_CACHE_DIR", cache.c_str(), 1);
  const auto r1 =
      run_cli("film " + ehd + " " + quoted(dir / "pose1.toml") +
                  " --set elastic.max_iterations=1000 --json " + quoted(dir / "r1.json"),
              dir);
  ::unsetenv("PISTONGAP_CACHE_DIR");
  ASSERT_EQ(r1.exit_code, 0) << r1.out << r1.err;
  const auto j1 = nlohmann::json::parse(read_file(dir / "r1.json"));
  EXPECT_LE(j1["solver"]["coupled_residual"].get<double>(), 1e-6);
  EXPECT_GT(j1["results"]["pressure_max"].get<double>(), 703e6) << j1["results"].dump();
  EXPECT_GT(j1["results"]["moft"].get<double>(), 0.0) << j1["results"].dump();
  EXPECT_GT(j1["solver"]["coupled_continuation_steps"].get<int>(), 0) << j1["solver"].dump();
  EXPECT_NE(r1.out.find("continuation states"), std::string::npos) << r1.out;
}
