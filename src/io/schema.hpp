// The one description of the case file: every key with its kind, unit, default, range and
// meaning. It drives parsing and validation (loader.cpp), the resolved case written beside
// every result (resolved.cpp), `pistongap check`, and docs/case-reference.md.
#pragma once

#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "core/units.hpp"
#include "io/case.hpp"

namespace pg::io {

enum class Kind {
  kQuantity,      // "8 mm": a number with a unit of the field's dimension
  kNumber,        // a plain TOML number (dimensionless)
  kInteger,       // a plain TOML integer
  kChoice,        // one of a fixed set of strings
  kString,        // free text
  kPath,          // a file path, relative to the case file
  kQuantityList,  // ["0 deg", "45 deg"]
  kVector3,       // three quantities, x y z in the world frame
};

enum class Presence {
  kRequired,   // must be given
  kDefaulted,  // has a default
  kOptional,   // may be absent; then derived or unused (doc says which)
};

struct Range {
  std::optional<double> lo;
  std::optional<double> hi;
  bool lo_open = false;  // lo excluded
  bool hi_open = false;  // hi excluded
  bool contains(double v) const;
};

/// A validated value in SI.
struct Value {
  double number = 0;
  long long integer = 0;
  std::string text;
  std::vector<double> list;
};

struct Field {
  std::string key;  // dotted path: "piston.radius"
  Kind kind = Kind::kQuantity;
  units::Dimension dimension;  // for quantity kinds
  std::string unit;            // display unit (resolved case, check, docs)
  Presence presence = Presence::kRequired;
  std::string default_toml;  // TOML literal of the default (kDefaulted)
  std::string example;       // a valid TOML literal, used in messages and docs
  Range range;               // in SI
  std::vector<std::string> choices;
  std::string doc;
  std::function<void(Case&, const Value&)> bind;
  std::function<std::optional<Value>(const Case&)> get;  // nullopt: not written
};

/// All fields, in document order.
const std::vector<Field>& case_schema();

/// The field with this dotted key, or nullptr.
const Field* find_field(std::string_view key);

/// The section names ("piston", "bore", ...) in document order, with a one-line doc.
struct Section {
  std::string name;
  std::string doc;
};
const std::vector<Section>& case_sections();

/// The candidate closest to `key` by edit distance, or "" if none is close.
std::string nearest_name(std::string_view key, const std::vector<std::string>& candidates);

/// The closest known key or section to `key` by edit distance, or "" if none is close.
std::string nearest_key(std::string_view key);

/// A TOML literal for a value of this field in its display unit ("\"8 mm\"", "40", ...).
std::string to_toml_literal(const Field& field, const Value& value);

/// Human text of a range in display units: "> 0 mm", "between 0 and 0.5".
std::string describe_range(const Field& field);

/// The name of a choice key's value in a case ("dynamic", "snapped", ...), as the case file
/// spells it. Throws std::out_of_range if `key` is not a choice key.
std::string choice_name(const Case& c, std::string_view key);

/// docs/case-reference.md, generated from the schema.
std::string case_reference_markdown();

}  // namespace pg::io
