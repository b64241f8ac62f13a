// A shortened baseline (16 × 10 mesh, quasistatic model) against golden values.
// Regenerate deliberately after a physics change: PG_UPDATE_GOLDEN=1 ctest -L regression,
// and say why in the commit.
#include <gtest/gtest.h>

#include <cstdlib>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>
#include <string>

#include "io/loader.hpp"
#include "sim/simulation.hpp"
#include "test_support.hpp"

namespace {

// Golden values come from the same deterministic code path on this machine kind, built for
// the instruction set the golden file names (its "build_arch", PG_BUILD_ARCH of this
// build: cmake/Arch.cmake); 1e-6 relative admits libm/optimiser rounding differences and
// catches any behaviour change (a 0.1 % physics change is 1000 times larger).
constexpr double kGoldenRelTol = 1e-6;
// A build for another instruction set rounds differently (fused multiply-adds), and the
// revolutions' iterations carry that to their own tolerances: measured 2026-12-24, the
// x86-64-v3 build against the default-target golden values, up to 5e-4 relative on the
// means, 6.9e-3 on the dynamic model's force peak (an edge-contact extremum), the MOFT
// minimum three samples (1.5°) away. Such a build is checked to twice that, 1.5e-2, and ±5
// samples: a gross change still shows; the 1e-6 check is the same-instruction-set one.
constexpr double kCrossArchRelTol = 1.5e-2;
constexpr int kCrossArchSamples = 5;

// Plain iteration, the method the golden values were made with: Anderson (the default since
// issue 18) lands on another revolution within ε of the same orbit, which is a different
// number at 1e-6; PumpPeriodic.BaselineMethodsAgree* checks the methods against each other.
nlohmann::ordered_json measure(const std::string& model) {
  const auto c =
      pg::io::load_case(pg::testing::baseline_case(),
                        {"film.elements_circumferential=16", "film.elements_axial=10",
                         "dynamics.model=\"" + model + "\"", "periodic.method=\"iterate\""})
          .value;
  pg::sim::Simulation sim(c);
  const auto r = sim.run();
  nlohmann::ordered_json j;
  j["status"] = std::string(pg::to_string(r.status));
  j["revolutions"] = r.revolutions;
  double power = 0, leak = 0, contact = 0, moft_min = 1e300, fy_min = 1e300;
  int k_moft = 0;
  for (std::size_t k = 0; k < r.samples.size(); ++k) {
    const auto& s = r.samples[k];
    power += s.loads.power_loss_viscous + s.loads.power_loss_contact;
    leak += s.loads.leakage_outer_couette + s.loads.leakage_outer_poiseuille;
    contact += s.loads.contact_force;
    if (s.loads.moft < moft_min) {
      moft_min = s.loads.moft;
      k_moft = static_cast<int>(k);
    }
    fy_min = std::min(fy_min, s.loads.force_y);
  }
  const double n = static_cast<double>(r.samples.size());
  j["mean_friction_power_W"] = power / n;
  j["mean_leakage_m3_s"] = leak / n;
  j["mean_contact_force_N"] = contact / n;
  j["min_moft_m"] = moft_min;
  j["min_moft_sample"] = k_moft;
  j["min_force_y_N"] = fy_min;
  j["ecc_y_at_90deg_m"] = r.samples.at(180).film.ecc_y;
  j["tilt_x_at_90deg_rad"] = r.samples.at(180).film.tilt_x;
  return j;
}

}  // namespace

// Both micro-motion models on the shortened baseline (16 × 10 mesh): the golden file holds
// one record per model.
TEST(BaselineRegression, ShortenedBaselineMatchesGoldenValues) {
  const auto path = pg::testing::source_dir() / "tests" / "data" / "golden_baseline_coarse.json";
  nlohmann::ordered_json now;
  for (const char* model : {"quasistatic", "dynamic"}) now[model] = measure(model);
  now["build_arch"] = PG_BUILD_ARCH;
  if (std::getenv("PG_UPDATE_GOLDEN") != nullptr) {
    std::ofstream(path) << now.dump(2) << "\n";
    GTEST_SKIP() << "golden values rewritten: " << path;
  }
  const auto golden_file = nlohmann::json::parse(pg::testing::read_file(path));
  const std::string golden_arch = golden_file.value("build_arch", "");
  const bool same_arch = golden_arch == PG_BUILD_ARCH;
  const double tol = same_arch ? kGoldenRelTol : kCrossArchRelTol;
  const int samples = same_arch ? 0 : kCrossArchSamples;
  if (!same_arch) {
    std::cout << "golden values of a build for '" << golden_arch << "', this one for '"
              << PG_BUILD_ARCH << "': checked to " << tol << " relative\n";
  }
  for (const char* model : {"quasistatic", "dynamic"}) {
    SCOPED_TRACE(model);
    ASSERT_TRUE(golden_file.contains(model));
    const auto& golden = golden_file[model];
    const auto& got = now[model];
    EXPECT_EQ(got["status"], golden["status"]);
    EXPECT_EQ(got["revolutions"], golden["revolutions"]);
    EXPECT_LE(std::abs(got["min_moft_sample"].get<int>() - golden["min_moft_sample"].get<int>()),
              samples);
    for (const char* k :
         {"mean_friction_power_W", "mean_leakage_m3_s", "mean_contact_force_N", "min_moft_m",
          "min_force_y_N", "ecc_y_at_90deg_m", "tilt_x_at_90deg_rad"}) {
      const double g = golden[k].get<double>();
      EXPECT_NEAR(got[k].get<double>(), g, tol * std::abs(g)) << k;
    }
  }
}
