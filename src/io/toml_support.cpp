#include "io/toml_support.hpp"

#include <fmt/format.h>

#include "core/error.hpp"

namespace pg::io {

toml::table parse_toml(std::string_view toml_text, std::string_view source_name,
                       std::string_view what) {
  try {
    return toml::parse(toml_text, source_name);
  } catch (const toml::parse_error& e) {
    throw InputError(fmt::format("invalid {} {}: {}:{}:{}: TOML syntax error: {}", what,
                                 source_name, source_name, e.source().begin.line,
                                 e.source().begin.column, e.description()));
  }
}

std::string type_name(const toml::node& n) {
  switch (n.type()) {
    case toml::node_type::string:
      return "a string";
    case toml::node_type::integer:
      return "an integer";
    case toml::node_type::floating_point:
      return "a floating-point number";
    case toml::node_type::boolean:
      return "a boolean";
    case toml::node_type::array:
      return "an array";
    case toml::node_type::table:
      return "a table";
    case toml::node_type::date:
      return "a date";
    case toml::node_type::time:
      return "a time";
    case toml::node_type::date_time:
      return "a date-time";
    default:
      return "an unknown type";
  }
}

std::string with_article(const std::string& noun) {
  const bool vowel =
      !noun.empty() && std::string_view("aeiou").find(noun[0]) != std::string_view::npos;
  return (vowel ? "an " : "a ") + noun;
}

void Problems::add(const std::string& where, std::string_view key, const std::string& reason) {
  const std::string k = shown_key(key);
  lines.push_back(where.empty() ? fmt::format("{}: {}", k, reason)
                                : fmt::format("{}: {}: {}", where, k, reason));
}

std::string shown_key(std::string_view key) {
  constexpr std::size_t kShown = 60;
  if (key.size() <= kMaxShownKeyLength) return std::string(key);
  return fmt::format("{}… ({} characters)", key.substr(0, kShown), key.size());
}

void Problems::throw_if_any(std::string_view source) const {
  if (lines.empty()) return;
  std::string msg = fmt::format("invalid {} {} ({} problem{}):", what, source, lines.size(),
                                lines.size() == 1 ? "" : "s");
  for (const auto& l : lines) msg += "\n  " + l;
  throw InputError(msg);
}

std::string line_of(std::string_view source, const toml::node& n) {
  const auto& region = n.source();
  if (region.begin.line == 0) return std::string(source);
  return fmt::format("{}:{}", source, region.begin.line);
}

std::optional<double> read_quantity_node(const toml::node& n, units::Dimension dimension,
                                         const std::string& unit, const std::string& example,
                                         const std::string& where, std::string_view key,
                                         Problems& problems) {
  const std::string kind = with_article(units::describe(dimension));
  auto suggestion = [&](double number) { return fmt::format("\"{:g} {}\"", number, unit); };
  if (n.is_integer() || n.is_floating_point()) {
    const double v =
        n.is_integer() ? static_cast<double>(n.as_integer()->get()) : n.as_floating_point()->get();
    problems.add(where, key,
                 fmt::format("{:g} has no unit; {} needs one, e.g. {}", v, kind, suggestion(v)));
    return std::nullopt;
  }
  if (!n.is_string()) {
    problems.add(where, key,
                 fmt::format("expected {} as a string with a unit (e.g. {}), got {}", kind, example,
                             type_name(n)));
    return std::nullopt;
  }
  const std::string text = n.as_string()->get();
  units::Quantity q;
  try {
    q = units::parse_quantity(text);
  } catch (const std::invalid_argument& e) {
    problems.add(where, key, fmt::format("cannot read \"{}\": {}", text, e.what()));
    return std::nullopt;
  }
  if (!q.has_unit && !(dimension == units::kDimensionless)) {
    problems.add(where, key,
                 fmt::format("\"{}\" has no unit; {} needs one, e.g. {}", text, kind,
                             suggestion(q.value_si)));
    return std::nullopt;
  }
  if (!(q.dimension == dimension)) {
    problems.add(where, key,
                 fmt::format("\"{}\" is {}, but {} is {} (e.g. {})", text,
                             with_article(units::describe(q.dimension)), key, kind, example));
    return std::nullopt;
  }
  return q.value_si;
}

}  // namespace pg::io
