// Shared pieces of reading TOML input files (case, pose): problem collection and quantity
// values with units. Internal to io/.
#pragma once

#include <cstddef>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <toml++/toml.h>

#include "core/units.hpp"

namespace pg::io {

/// Parses TOML text; a syntax error becomes pg::InputError "invalid <what> <source>:
/// <source>:<line>:<column>: TOML syntax error: …".
toml::table parse_toml(std::string_view toml_text, std::string_view source_name,
                       std::string_view what);

/// "a string", "an integer", ... for messages.
std::string type_name(const toml::node& n);

/// "a length", "an angle".
std::string with_article(const std::string& noun);

/// Collects problems, thrown together so users see all of them at once.
/// Longest key echoed whole in a message; a longer one is cut to its first 60 characters and
/// its length (a 1 MB key is not repeated back).
inline constexpr std::size_t kMaxShownKeyLength = 100;

/// `key` as a message shows it (see kMaxShownKeyLength).
std::string shown_key(std::string_view key);

struct Problems {
  std::string what;  // "case", "pose": the message starts "invalid <what> <source>"
  std::vector<std::string> lines;
  void add(const std::string& where, std::string_view key, const std::string& reason);
  void add_line(std::string line) { lines.push_back(std::move(line)); }
  void throw_if_any(std::string_view source) const;  // throws pg::InputError
};

/// A quantity given as a string with a unit ("8 mm"), converted to SI and checked against
/// `dimension`; problems are recorded with `where` and `key`. `unit` is the display unit
/// used in suggestions, `example` a valid TOML literal.
std::optional<double> read_quantity_node(const toml::node& n, units::Dimension dimension,
                                         const std::string& unit, const std::string& example,
                                         const std::string& where, std::string_view key,
                                         Problems& problems);

/// "file.toml:12" for a node with a source position, else `source`.
std::string line_of(std::string_view source, const toml::node& n);

}  // namespace pg::io
