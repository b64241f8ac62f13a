#include "study/sweep.hpp"

#include <algorithm>

#include <cmath>

#include <fmt/format.h>
#include <toml++/toml.h>

#include "core/error.hpp"
#include "io/fields.hpp"
#include "io/loader.hpp"
#include "io/schema.hpp"
#include "io/toml_support.hpp"
#include "pump/kinematics.hpp"

namespace pg::study {

namespace {

constexpr const char* kCylinderLengthRatio = "cylinder_length_ratio";

std::string where(const std::filesystem::path& file, const toml::node& n) {
  const auto& src = n.source();
  if (src.begin.line > 0) return fmt::format("{}:{}", file.string(), src.begin.line);
  return file.string();
}

[[noreturn]] void fail(const std::string& at, std::string_view key, const std::string& reason) {
  throw InputError(fmt::format("invalid sweep {}: {}: {}", at, io::shown_key(key), reason));
}

// A TOML literal of a scalar node and its display text.
std::pair<std::string, std::string> literal_of(const toml::node& n, const std::string& at,
                                               const std::string& key) {
  if (const auto* s = n.as_string()) {
    const std::string v = s->get();
    std::string lit = "\"";
    for (const char ch : v) {
      if (ch == '"' || ch == '\\') lit += '\\';
      lit += ch;
    }
    return {lit + "\"", v};
  }
  if (const auto* i = n.as_integer()) return {std::to_string(i->get()), std::to_string(i->get())};
  if (const auto* f = n.as_floating_point()) {
    const std::string t = fmt::format("{}", f->get());
    return {t, t};
  }
  if (const auto* b = n.as_boolean()) {
    const std::string t = b->get() ? "true" : "false";
    return {t, t};
  }
  fail(at, key, "each value must be a string, number or boolean");
}

// Flattens [parameters] into dotted keys; every leaf must be a non-empty array.
void collect(const toml::table& t, const std::string& prefix, const std::filesystem::path& file,
             std::vector<Parameter>& out) {
  for (const auto& [k, node] : t) {
    const std::string key =
        prefix.empty() ? std::string(k.str()) : prefix + "." + std::string(k.str());
    if (const auto* sub = node.as_table()) {
      collect(*sub, key, file, out);
      continue;
    }
    const std::string at = where(file, node);
    const auto* arr = node.as_array();
    if (arr == nullptr) {
      fail(at, "parameters." + key,
           "must be a list of values, e.g. " + key + " = [\"10 deg\", \"12 deg\"]");
    }
    if (arr->empty()) fail(at, "parameters." + key, "the list of values is empty");
    Parameter p;
    p.key = key;
    p.line = static_cast<int>(node.source().begin.line);
    p.column = static_cast<int>(node.source().begin.column);
    const auto& derived = derived_parameters();
    p.derived = std::find(derived.begin(), derived.end(), key) != derived.end();
    if (!p.derived && io::find_field(key) == nullptr) {
      const std::string near = io::nearest_key(key);
      fail(at, "parameters." + key,
           "not a case key or derived parameter" +
               (near.empty() ? std::string() : fmt::format(" (did you mean '{}'?)", near)));
    }
    for (const auto& v : *arr) {
      auto [lit, disp] = literal_of(v, where(file, v), "parameters." + key);
      p.literals.push_back(lit);
      p.display.push_back(disp);
    }
    out.push_back(std::move(p));
  }
}

}  // namespace

const std::vector<std::string>& derived_parameters() {
  static const std::vector<std::string> names = {kCylinderLengthRatio};
  return names;
}

Sweep load_sweep(const std::filesystem::path& file) {
  return load_sweep_text(io::read_text_file(file, "sweep"), file);
}

Sweep load_sweep_text(std::string_view text, const std::filesystem::path& file) {
  toml::table root;
  try {
    root = toml::parse(text, file.string());
  } catch (const toml::parse_error& e) {
    throw InputError(fmt::format("invalid sweep {}:{}: {}", file.string(), e.source().begin.line,
                                 e.description()));
  }
  Sweep s;
  s.file = file;
  for (const auto& [k, node] : root) {
    if (k.str() != "sweep" && k.str() != "parameters") {
      fail(where(file, node), k.str(), "unknown table (a sweep file has [sweep] and [parameters])");
    }
  }
  const auto* sweep = root["sweep"].as_table();
  if (sweep == nullptr) fail(file.string(), "sweep", "missing [sweep] table");
  for (const auto& [k, node] : *sweep) {
    const std::string key = "sweep." + std::string(k.str());
    const std::string at = where(file, node);
    if (k.str() == "name" || k.str() == "description" || k.str() == "base" ||
        k.str() == "combine") {
      const auto* v = node.as_string();
      if (v == nullptr) fail(at, key, "must be a string");
      if (k.str() == "name") s.name = v->get();
      if (k.str() == "description") s.description = v->get();
      if (k.str() == "base") s.base_case = v->get();
      if (k.str() == "combine") s.combine = v->get();
    } else if (k.str() == "set") {
      const auto* arr = node.as_array();
      if (arr == nullptr) fail(at, key, "must be a list of \"KEY=VALUE\" strings");
      for (const auto& v : *arr) {
        const auto* str = v.as_string();
        if (str == nullptr || str->get().find('=') == std::string::npos) {
          fail(where(file, v), key, "each entry must be a \"KEY=VALUE\" string");
        }
        s.fixed.push_back(str->get());
      }
    } else {
      const std::string near =
          io::nearest_name(k.str(), {"name", "description", "base", "combine", "set"});
      fail(at, key,
           "unknown key" +
               (near.empty() ? std::string() : fmt::format(" (did you mean 'sweep.{}'?)", near)));
    }
  }
  if (s.base_case.empty()) fail(file.string(), "sweep.base", "missing (the base case file)");
  if (s.base_case.is_relative()) s.base_case = file.parent_path() / s.base_case;
  if (!std::filesystem::exists(s.base_case)) {
    fail(file.string(), "sweep.base", fmt::format("{}: no such file", s.base_case.string()));
  }
  if (s.name.empty()) s.name = file.stem().string();
  if (const std::string why = io::unsafe_name_reason(s.name); !why.empty()) {
    throw InputError(fmt::format("invalid sweep {}: sweep.name: the name {}", file.string(), why));
  }
  if (s.combine.empty()) s.combine = "grid";
  if (s.combine != "grid" && s.combine != "zip") {
    fail(file.string(), "sweep.combine",
         fmt::format("'{}' is not one of \"grid\" (every combination) or \"zip\" (lists in "
                     "step)",
                     s.combine));
  }
  const auto* params = root["parameters"].as_table();
  if (params == nullptr || params->empty()) {
    fail(file.string(), "parameters", "missing or empty [parameters] table");
  }
  collect(*params, "", file, s.parameters);
  // toml++ iterates keys sorted; keep the order of the file (grid: last varies fastest).
  std::stable_sort(s.parameters.begin(), s.parameters.end(),
                   [](const Parameter& a, const Parameter& b) {
                     return std::pair(a.line, a.column) < std::pair(b.line, b.column);
                   });

  // Expand.
  std::vector<std::vector<std::size_t>> combos;
  if (s.combine == "zip") {
    const std::size_t n = s.parameters.front().literals.size();
    for (const auto& p : s.parameters) {
      if (p.literals.size() != n) {
        fail(file.string(), "parameters." + p.key,
             fmt::format("has {} values but parameters.{} has {}; zipped lists must have the "
                         "same length",
                         p.literals.size(), s.parameters.front().key, n));
      }
    }
    if (n > kMaxSweepCases) {
      fail(file.string(), "parameters",
           fmt::format("the sweep has more than {} cases; split the study into several sweeps",
                       kMaxSweepCases));
    }
    for (std::size_t i = 0; i < n; ++i) combos.emplace_back(s.parameters.size(), i);
  } else {
    std::size_t count = 1;
    for (const auto& p : s.parameters) {
      count *= std::max<std::size_t>(p.literals.size(), 1);
      if (count > kMaxSweepCases) {
        fail(file.string(), "parameters",
             fmt::format("the grid has more than {} cases; split the study into several sweeps",
                         kMaxSweepCases));
      }
    }
    combos.emplace_back();
    for (const auto& p : s.parameters) {
      std::vector<std::vector<std::size_t>> next;
      for (const auto& c : combos) {
        for (std::size_t i = 0; i < p.literals.size(); ++i) {
          auto d = c;
          d.push_back(i);
          next.push_back(std::move(d));
        }
      }
      combos = std::move(next);
    }
  }
  const int width = std::max(3, static_cast<int>(std::to_string(combos.size() - 1).size()));
  for (std::size_t ci = 0; ci < combos.size(); ++ci) {
    SweepCase c;
    c.index = static_cast<int>(ci);
    c.id = fmt::format("c{:0{}d}", ci, width);
    for (std::size_t pi = 0; pi < s.parameters.size(); ++pi) {
      const auto& p = s.parameters[pi];
      const std::size_t vi = combos[ci][pi];
      c.values.emplace_back(p.key, p.display[vi]);
      if (!p.derived) c.overrides.push_back(p.key + "=" + p.literals[vi]);
    }
    s.cases.push_back(std::move(c));
  }
  return s;
}

std::vector<std::string> case_overrides(const Sweep& s, const SweepCase& c) {
  std::vector<std::string> o = s.fixed;
  o.insert(o.end(), c.overrides.begin(), c.overrides.end());
  for (std::size_t pi = 0; pi < s.parameters.size(); ++pi) {
    const auto& p = s.parameters[pi];
    if (!p.derived) continue;
    const std::string& shown = c.values[pi].second;
    if (p.key == kCylinderLengthRatio) {
      double alpha = 0.0;
      try {
        std::size_t used = 0;
        alpha = std::stod(shown, &used);
        if (used != shown.size()) throw std::invalid_argument("trailing text");
      } catch (const std::exception&) {
        throw InputError(fmt::format("parameters.{}: '{}' is not a number", p.key, shown));
      }
      if (!std::isfinite(alpha) || alpha < 0.0) {
        throw InputError(fmt::format(
            "parameters.{}: {} must be a finite number ≥ 0 (α_L = 0: constant gap)", p.key, shown));
      }
      const io::Case base = io::load_case(s.base_case, o).value;
      const pump::Kinematics k(base);
      const double length = k.min_overlap() + alpha * k.stroke();
      o.push_back(fmt::format("bore.cylinder_length=\"{:.9g} mm\"", length * 1e3));
      // The length it gives is checked here, so that a problem names the ratio, not an
      // override the user never wrote.
      try {
        pump::validate_geometry(io::load_case(s.base_case, o).value);
      } catch (const InputError& e) {
        throw InputError(
            fmt::format("parameters.{} = {} gives bore.cylinder_length = {:.6g} mm, "
                        "which is invalid: {}",
                        p.key, shown, length * 1e3, e.what()));
      }
    }
  }
  return o;
}

}  // namespace pg::study
