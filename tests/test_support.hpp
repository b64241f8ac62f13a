// Helpers shared by the test suites.
#pragma once

#include <unistd.h>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>

namespace pg::testing {

/// The band of observed orders accepted for a second-order quantity (P1 pressures, their
/// consistent fluxes and loads) from three meshes refined by 2: the pre-asymptotic and
/// quadrature effects measured on these meshes move the order by up to ±0.15 from 2
/// (docs/verification.md), and a first-order error (1.0) or a superconvergent artefact
/// (≥ 2.5) falls well outside.
inline constexpr double kSecondOrderMin = 1.8;
inline constexpr double kSecondOrderMax = 2.3;

inline std::filesystem::path source_dir() { return PG_SOURCE_DIR; }

inline std::filesystem::path baseline_case() {
  return source_dir() / "cases" / "zhao2021_baseline.toml";
}

inline std::string read_file(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

inline void write_file(const std::filesystem::path& p, const std::string& text) {
  std::filesystem::create_directories(p.parent_path());
  std::ofstream out(p, std::ios::binary);
  out << text;
}

/// A fresh, empty scratch folder for one test.
inline std::filesystem::path scratch_dir(const std::string& name) {
  auto dir = std::filesystem::temp_directory_path() /
             ("pistongap-test-" + std::to_string(::getpid()) + "-" + name);
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

/// Replaces the first occurrence of `from` in `text` (which must occur).
inline std::string replace_once(std::string text, const std::string& from, const std::string& to) {
  const auto pos = text.find(from);
  if (pos == std::string::npos) throw std::runtime_error("replace_once: not found: " + from);
  return text.replace(pos, from.size(), to);
}

}  // namespace pg::testing
