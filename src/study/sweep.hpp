// Sweep files: a base case plus overrides given as dotted key paths with lists,
// combined as a full grid or zipped, and derived parameters (cylinder_length_ratio).
#pragma once

#include <cstddef>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

namespace pg::study {

/// One swept parameter: a case key (dotted path) or a derived parameter, with its values.
struct Parameter {
  std::string key;
  std::vector<std::string> literals;  // TOML literals for --set ("\"10 deg\"", "0.25")
  std::vector<std::string> display;   // as written, for the index ("10 deg", "0.25")
  bool derived = false;               // not a case key (cylinder_length_ratio)
  int line = 0, column = 0;           // where the file gives it (document order)
};

/// One case of a sweep: its parameter values and the overrides that make it.
struct SweepCase {
  int index = 0;
  std::string id;                                           // "c003", the folder name
  std::vector<std::pair<std::string, std::string>> values;  // (key, display value)
  std::vector<std::string> overrides;                       // KEY=VALUE, derived ones last
};

struct Sweep {
  std::filesystem::path file;
  std::string name;
  std::string description;
  std::filesystem::path base_case;  // resolved against the sweep file's folder
  std::string combine;              // "grid" or "zip"
  std::vector<std::string> fixed;   // overrides applied to every case first
  std::vector<Parameter> parameters;
  std::vector<SweepCase> cases;
};

/// Derived parameters a sweep may set besides case keys.
/// cylinder_length_ratio: α_L (docs/model.md §2.1); sets bore.cylinder_length = L_min + α_L
/// L_stroke from the case with every other override applied.
const std::vector<std::string>& derived_parameters();

/// Reads and checks a sweep file and expands its cases. Throws pg::InputError naming the
/// file, the line and the key for structural problems (unknown keys, empty or mismatched
/// lists, unknown case keys). Values are not validated here: a value a case rejects makes
/// that case invalid when it runs, without stopping the others.
Sweep load_sweep(const std::filesystem::path& file);

/// As load_sweep, from the text of a sweep file; `file` names it in messages and resolves a
/// relative sweep.base.
Sweep load_sweep_text(std::string_view text, const std::filesystem::path& file);

/// Most cases in one sweep: far above any real study (each case is a whole run), low enough
/// that a mistyped grid is refused instead of filling memory.
inline constexpr std::size_t kMaxSweepCases = 100000;

/// The overrides that make case `c`: fixed ones, then the case keys, then the derived
/// parameters resolved against the case so far (bore.cylinder_length for α_L). Throws
/// pg::InputError if the case is invalid.
std::vector<std::string> case_overrides(const Sweep& s, const SweepCase& c);

}  // namespace pg::study
