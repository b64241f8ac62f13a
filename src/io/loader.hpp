// Reading and validating case files (TOML) into an immutable io::Case.
#pragma once

#include <filesystem>
#include <map>
#include <string>
#include <string_view>
#include <vector>

#include "io/case.hpp"

namespace pg::io {

/// Where a resolved value came from; printed by `pistongap check`.
enum class Origin { kFile, kOverride, kDefault, kDerived };

struct LoadedCase {
  Case value;
  std::map<std::string, Origin> origin;  // by dotted key, for every key that has a value
};

/// Reads a case file and applies `overrides` ("KEY=VALUE" strings from --set, in order;
/// an empty VALUE removes KEY). Validates every key (unit, type, range, unknown keys with
/// the nearest valid key) and the rules between keys. Throws pg::InputError listing every
/// problem found, each line naming the file and line or "--set", the key, and the reason.
LoadedCase load_case(const std::filesystem::path& file,
                     const std::vector<std::string>& overrides = {});

/// As load_case, from TOML text. `source_name` is used in messages; `base_dir` resolves
/// relative paths (the chamber table).
LoadedCase load_case_text(std::string_view toml_text, std::string_view source_name,
                          const std::filesystem::path& base_dir,
                          const std::vector<std::string>& overrides = {});

/// Reads a chamber-pressure CSV (docs/model.md §7 `table`). Throws pg::InputError naming `key`,
/// the file and the line.
PressureTable read_pressure_table(const std::filesystem::path& file, std::string_view key);

/// As read_pressure_table, from the table's text (`file` names it in messages).
PressureTable read_pressure_table_text(std::string_view text, const std::filesystem::path& file,
                                       std::string_view key);

/// The resolved case as TOML: every key with its value in display units, so that loading it
/// again gives the same Case. Header comments record `provenance` lines (version, command).
std::string resolved_case_toml(const Case& c, const std::vector<std::string>& provenance = {});

/// Writes what reproduces a result into its folder `dir`: case.resolved.toml (headed by the
/// version and the command) and command.txt.
void write_case_provenance(const std::filesystem::path& dir, const Case& c,
                           const std::string& command_line);

/// A fingerprint of the resolved case (every key's value, no provenance lines): 64-bit
/// FNV-1a of resolved_case_toml(c), as "fnv1a64:<16 hex digits>". summary.json records it;
/// a sweep's --resume compares it with the case it would run.
std::string case_hash(const Case& c);

}  // namespace pg::io
