// Revolution means of a baseline run with overrides, shared by the pump-simulation
// verification tests.
#pragma once

#include <algorithm>
#include <string>
#include <vector>

#include "io/loader.hpp"
#include "sim/simulation.hpp"
#include "test_support.hpp"

namespace pg::testing {

struct RunMeans {
  double friction_power = 0, leakage = 0, moft_min = 1e300, constraint_max = 0;
  pg::sim::RunResult result;
};

inline RunMeans run_baseline_means(const std::vector<std::string>& overrides) {
  const auto c = pg::io::load_case(baseline_case(), overrides).value;
  pg::sim::Simulation sim(c);
  RunMeans m;
  m.result = sim.run();
  for (const auto& s : m.result.samples) {
    m.friction_power += s.loads.power_loss_viscous + s.loads.power_loss_contact;
    m.leakage += s.loads.leakage_outer_couette + s.loads.leakage_outer_poiseuille;
    m.moft_min = std::min(m.moft_min, s.loads.moft);
    m.constraint_max = std::max(m.constraint_max, s.constraint_residual);
  }
  const double n = static_cast<double>(std::max<std::size_t>(m.result.samples.size(), 1));
  m.friction_power /= n;
  m.leakage /= n;
  return m;
}

}  // namespace pg::testing
