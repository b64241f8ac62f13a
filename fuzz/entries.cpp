#include "entries.hpp"

#include <filesystem>
#include <stdexcept>
#include <string>
#include <vector>

#include "core/error.hpp"
#include "core/units.hpp"
#include "io/loader.hpp"
#include "io/pose.hpp"
#include "pump/kinematics.hpp"
#include "study/sweep.hpp"

namespace pg::fuzz {

namespace {

std::string_view text_of(const std::uint8_t* data, std::size_t size) {
  return {reinterpret_cast<const char*>(data), size};
}

// The folder of the shipped cases: relative paths in a fuzzed case or sweep resolve there
// (PG_SOURCE_DIR is set by the build).
std::filesystem::path cases_dir() { return std::filesystem::path(PG_SOURCE_DIR) / "cases"; }

// Only the refusal of bad input is expected; anything else escapes to the fuzzer.
template <typename F>
void refusing_input(F&& f) {
  try {
    f();
  } catch (const InputError&) {
  }
}

}  // namespace

void case_input(const std::uint8_t* data, std::size_t size) {
  refusing_input([&] {
    const io::LoadedCase c = io::load_case_text(text_of(data, size), "fuzz.toml", cases_dir());
    pump::validate_geometry(c.value);
  });
}

void pose_input(const std::uint8_t* data, std::size_t size) {
  refusing_input([&] { (void)io::read_pose_text(text_of(data, size), "fuzz_pose.toml"); });
}

void sweep_input(const std::uint8_t* data, std::size_t size) {
  refusing_input([&] {
    const study::Sweep s = study::load_sweep_text(text_of(data, size), cases_dir() / "fuzz.toml");
    // The overrides of the first cases (a derived parameter loads the base case).
    for (std::size_t i = 0; i < s.cases.size() && i < 4; ++i) {
      (void)study::case_overrides(s, s.cases[i]);
    }
  });
}

void table_input(const std::uint8_t* data, std::size_t size) {
  refusing_input([&] {
    (void)io::read_pressure_table_text(text_of(data, size), "fuzz.csv", "chamber.table");
  });
}

void set_input(const std::uint8_t* data, std::size_t size) {
  std::vector<std::string> overrides;
  std::string line;
  for (const char ch : text_of(data, size)) {
    if (ch == '\n') {
      overrides.push_back(line);
      line.clear();
    } else {
      line += ch;
    }
  }
  overrides.push_back(line);
  refusing_input([&] {
    const io::LoadedCase c = io::load_case(cases_dir() / "zhao2021_baseline.toml", overrides);
    pump::validate_geometry(c.value);
  });
}

void units_input(const std::uint8_t* data, std::size_t size) {
  const std::string_view text = text_of(data, size);
  try {
    (void)units::parse_quantity(text);
  } catch (const std::invalid_argument&) {
  }
  try {
    (void)units::parse_unit(text);
  } catch (const std::invalid_argument&) {
  }
}

Entry entry_named(std::string_view name) {
  if (name == "case") return case_input;
  if (name == "pose") return pose_input;
  if (name == "sweep") return sweep_input;
  if (name == "table") return table_input;
  if (name == "set") return set_input;
  if (name == "units") return units_input;
  return nullptr;
}

}  // namespace pg::fuzz
