#include "io/loader.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <numbers>
#include <set>
#include <sstream>

#include <fmt/format.h>
#include <toml++/toml.h>

#include "core/error.hpp"
#include "io/fields.hpp"
#include "io/schema.hpp"
#include "io/toml_support.hpp"
#include "tribology/flow_factors.hpp"

namespace pg::io {

namespace {

constexpr double kTwoPi = 2.0 * std::numbers::pi;
constexpr double kMaxClearanceRatio = 0.05;  // c/R_p: the gap model is first order in e/R

// A value node and where it came from.
struct Located {
  const toml::node* node = nullptr;
  std::string where;  // "file.toml:12" or "--set"
  Origin origin = Origin::kFile;
};

std::string display_number(const Field& f, double si) {
  if (f.kind == Kind::kNumber || f.kind == Kind::kInteger || f.unit.empty()) {
    return fmt::format("{:.6g}", si);
  }
  return units::format(si, f.unit, f.dimension);
}

// One quantity element (a string with a unit) → SI value.
std::optional<double> read_quantity(const Field& f, const toml::node& n, const std::string& where,
                                    std::string_view key, Problems& problems) {
  return read_quantity_node(n, f.dimension, f.unit, f.example, where, key, problems);
}

bool check_range(const Field& f, double si, const std::string& where, std::string_view key,
                 Problems& problems) {
  if (!std::isfinite(si)) {
    problems.add(where, key, "must be a finite number");
    return false;
  }
  if (f.range.contains(si)) return true;
  problems.add(
      where, key,
      fmt::format("{} is out of range: it must be {}", display_number(f, si), describe_range(f)));
  return false;
}

std::optional<Value> read_value(const Field& f, const Located& at, Problems& problems) {
  const toml::node& n = *at.node;
  const std::string& key = f.key;
  Value v;
  switch (f.kind) {
    case Kind::kQuantity: {
      auto q = read_quantity(f, n, at.where, key, problems);
      if (!q || !check_range(f, *q, at.where, key, problems)) return std::nullopt;
      v.number = *q;
      return v;
    }
    case Kind::kNumber: {
      if (n.is_integer()) {
        v.number = static_cast<double>(n.as_integer()->get());
      } else if (n.is_floating_point()) {
        v.number = n.as_floating_point()->get();
      } else {
        std::string hint;
        if (n.is_string()) {
          try {
            auto q = units::parse_quantity(n.as_string()->get());
            hint =
                q.has_unit ? " (it is dimensionless: give no unit)" : " (write it without quotes)";
          } catch (const std::invalid_argument&) {
          }
        }
        problems.add(at.where, key,
                     fmt::format("expected a plain number (e.g. {}), got {}{}", f.example,
                                 type_name(n), hint));
        return std::nullopt;
      }
      if (!check_range(f, v.number, at.where, key, problems)) return std::nullopt;
      return v;
    }
    case Kind::kInteger: {
      if (!n.is_integer()) {
        problems.add(at.where, key,
                     fmt::format("expected an integer (e.g. {}), got {}", f.example, type_name(n)));
        return std::nullopt;
      }
      v.integer = n.as_integer()->get();
      if (!check_range(f, static_cast<double>(v.integer), at.where, key, problems)) {
        return std::nullopt;
      }
      return v;
    }
    case Kind::kChoice: {
      if (!n.is_string()) {
        problems.add(at.where, key,
                     fmt::format("expected a string, one of {}, got {}", fmt::join(f.choices, ", "),
                                 type_name(n)));
        return std::nullopt;
      }
      v.text = n.as_string()->get();
      if (std::find(f.choices.begin(), f.choices.end(), v.text) == f.choices.end()) {
        problems.add(at.where, key,
                     fmt::format("\"{}\" is not one of: {}", v.text, fmt::join(f.choices, ", ")));
        return std::nullopt;
      }
      return v;
    }
    case Kind::kString:
    case Kind::kPath: {
      if (!n.is_string()) {
        problems.add(at.where, key, fmt::format("expected a string, got {}", type_name(n)));
        return std::nullopt;
      }
      v.text = n.as_string()->get();
      if (f.kind == Kind::kPath && v.text.empty()) {
        problems.add(at.where, key, "the file path is empty");
        return std::nullopt;
      }
      return v;
    }
    case Kind::kQuantityList:
    case Kind::kVector3: {
      if (!n.is_array()) {
        problems.add(at.where, key,
                     fmt::format("expected an array of {} strings with units (e.g. {}), got {}",
                                 units::describe(f.dimension), f.example, type_name(n)));
        return std::nullopt;
      }
      const toml::array& arr = *n.as_array();
      if (f.kind == Kind::kVector3 && arr.size() != 3) {
        problems.add(at.where, key,
                     fmt::format("expected 3 components (x, y, z), got {}", arr.size()));
        return std::nullopt;
      }
      bool ok = true;
      for (std::size_t i = 0; i < arr.size(); ++i) {
        const std::string element_key = fmt::format("{}[{}]", key, i);
        auto q = read_quantity(f, arr[i], at.where, element_key, problems);
        if (!q || !check_range(f, *q, at.where, element_key, problems)) {
          ok = false;
          continue;
        }
        v.list.push_back(*q);
      }
      if (!ok) return std::nullopt;
      return v;
    }
  }
  return std::nullopt;
}

std::string unknown_key_reason(const std::string& key) {
  const std::string near = nearest_key(key);
  if (near.empty()) return "unknown key (see docs/case-reference.md for the valid keys)";
  return fmt::format("unknown key; did you mean \"{}\"?", near);
}

// Walks the file's tables and reports every key the schema does not know.
void check_unknown_keys(const toml::table& root, std::string_view source, Problems& problems) {
  for (auto&& [k, node] : root) {
    const std::string section(k.str());
    const bool known_section = std::any_of(case_sections().begin(), case_sections().end(),
                                           [&](const Section& s) { return s.name == section; });
    if (!known_section) {
      const std::string reason = node.is_table() ? "unknown table" : "unknown key";
      const std::string near = nearest_key(section);
      problems.add(line_of(source, node), section,
                   near.empty() ? reason : fmt::format("{}; did you mean \"{}\"?", reason, near));
      continue;
    }
    if (!node.is_table()) {
      problems.add(line_of(source, node), section,
                   fmt::format("expected a table [{}], got {}", section, type_name(node)));
      continue;
    }
    for (auto&& [name, value] : *node.as_table()) {
      const std::string key = section + "." + std::string(name.str());
      if (find_field(key) == nullptr) {
        problems.add(line_of(source, value), key, unknown_key_reason(key));
      }
    }
  }
}

struct OverrideValue {
  std::string key;
  std::optional<toml::table> holder;  // holds the parsed value under "v"; empty: remove
};

// "KEY=VALUE" → key and parsed TOML value (VALUE is read as TOML, else taken as a string).
std::optional<OverrideValue> parse_override(const std::string& text, Problems& problems) {
  const auto eq = text.find('=');
  if (eq == std::string::npos || eq == 0) {
    problems.add("--set", text, "expected KEY=VALUE, e.g. --set pump.tilt=\"14 deg\"");
    return std::nullopt;
  }
  OverrideValue ov;
  ov.key = text.substr(0, eq);
  const std::string raw = text.substr(eq + 1);
  if (find_field(ov.key) == nullptr) {
    problems.add("--set", ov.key, unknown_key_reason(ov.key));
    return std::nullopt;
  }
  if (raw.find_first_not_of(" \t") == std::string::npos) return ov;  // empty: remove the key
  toml::table holder;
  try {
    holder = toml::parse("v = " + raw);
  } catch (const toml::parse_error&) {
    holder = toml::table{};
    holder.insert("v", raw);
  }
  ov.holder = std::move(holder);
  return ov;
}

}  // namespace

LoadedCase load_case_text(std::string_view toml_text, std::string_view source_name,
                          const std::filesystem::path& base_dir,
                          const std::vector<std::string>& overrides) {
  const toml::table root = parse_toml(toml_text, source_name, "case");

  Problems problems{"case"};
  check_unknown_keys(root, source_name, problems);

  std::vector<OverrideValue> parsed_overrides;
  for (const auto& o : overrides) {
    if (auto ov = parse_override(o, problems)) parsed_overrides.push_back(std::move(*ov));
  }

  LoadedCase out;
  Case& c = out.value;
  c.source_path = std::string(source_name);
  std::set<std::string> given;  // keys with a value from the file or an override

  for (const Field& f : case_schema()) {
    Located at;
    const toml::node* file_node = root.at_path(f.key).node();
    if (file_node != nullptr) at = {file_node, line_of(source_name, *file_node), Origin::kFile};
    // The last override of a key wins; an empty one removes the key.
    for (const auto& ov : parsed_overrides) {
      if (ov.key != f.key) continue;
      if (ov.holder) {
        at = {ov.holder->get("v"), "--set", Origin::kOverride};
      } else {
        at = {};
      }
    }
    if (at.node == nullptr) {
      if (f.presence == Presence::kRequired) {
        problems.add(std::string(source_name), f.key,
                     fmt::format("missing required key ({}, e.g. {} = {})",
                                 f.kind == Kind::kQuantity ? units::describe(f.dimension) : "value",
                                 f.key.substr(f.key.find('.') + 1), f.example));
        continue;
      }
      if (f.presence == Presence::kOptional) continue;
      toml::table holder = toml::parse("v = " + f.default_toml);
      Located def{holder.get("v"), "default", Origin::kDefault};
      auto v = read_value(f, def, problems);
      if (v) {
        f.bind(c, *v);
        out.origin[f.key] = Origin::kDefault;
      }
      continue;
    }
    auto v = read_value(f, at, problems);
    if (v) {
      f.bind(c, *v);
      out.origin[f.key] = at.origin;
      given.insert(f.key);
    }
  }
  problems.throw_if_any(source_name);

  // Rules between keys.
  const std::string src(source_name);
  auto is_given = [&](const char* key) { return given.count(key) > 0; };

  if (const std::string why = unsafe_name_reason(c.name); !why.empty()) {
    problems.add(src, "case.name", "the name " + why);
  }
  if (c.piston.head_to_com >= c.piston.length) {
    problems.add(src, "piston.head_to_com",
                 fmt::format("{} must be less than piston.length ({}): the head-to-COM distance "
                             "lies inside the piston",
                             units::format(c.piston.head_to_com, "mm", units::kLength),
                             units::format(c.piston.length, "mm", units::kLength)));
  }
  if (c.bore.clearance >= kMaxClearanceRatio * c.piston.radius) {
    problems.add(
        src, "bore.clearance",
        fmt::format("{} is not small against piston.radius ({}): the gap model needs "
                    "c < {} R_p",
                    units::format(c.bore.clearance, "um", units::kLength),
                    units::format(c.piston.radius, "mm", units::kLength), kMaxClearanceRatio));
  }
  if (c.bore.min_overlap.has_value() == c.bore.block_position.has_value()) {
    problems.add(src, "bore.min_overlap / bore.block_position",
                 c.bore.min_overlap ? "both are given; give exactly one of them"
                                    : "neither is given; give exactly one (the block position, "
                                      "e.g. min_overlap = \"30 mm\")");
  }
  if (c.surfaces.contact_modulus_given) {
    for (const char* k : {"surfaces.piston_youngs_modulus", "surfaces.piston_poisson",
                          "surfaces.bore_youngs_modulus", "surfaces.bore_poisson",
                          "surfaces.asperity_coefficient"}) {
      if (is_given(k)) {
        problems.add(src, k,
                     "cannot be combined with surfaces.contact_modulus (K·E' given directly)");
      }
    }
  } else {
    const double e_prime =
        tribology::composite_modulus(c.surfaces.piston_youngs_modulus, c.surfaces.piston_poisson,
                                     c.surfaces.bore_youngs_modulus, c.surfaces.bore_poisson);
    c.surfaces.contact_modulus = c.surfaces.asperity_coefficient * e_prime;
    out.origin["surfaces.contact_modulus"] = Origin::kDerived;
  }
  if (tribology::peklenik_index(c.surfaces.peklenik) < 0) {
    problems.add(src, "surfaces.peklenik",
                 fmt::format("{:g} is not a tabulated Peklenik number; use one of 1/9, 1/6, 1/3, "
                             "1, 3, 6, 9",
                             c.surfaces.peklenik));
  }
  if (!c.piston.inertia_x_given || !c.piston.inertia_y_given) {
    const double R = c.piston.radius;
    const double L = c.piston.length;
    const double solid = c.piston.mass * (3.0 * R * R + L * L) / 12.0;  // docs/model.md §8
    if (!c.piston.inertia_x_given) {
      c.piston.inertia_x = solid;
      out.origin["piston.inertia_x"] = Origin::kDerived;
    }
    if (!c.piston.inertia_y_given) {
      c.piston.inertia_y = solid;
      out.origin["piston.inertia_y"] = Origin::kDerived;
    }
  }

  if (c.film.edge_grading > 0.0 && c.film.mesh != MeshMethod::kMapped) {
    problems.add(src, "film.edge_grading",
                 "clusters the rows of the mapped mesh only; set film.mesh = \"mapped\" or "
                 "leave film.edge_grading at 0 (the snapped mesh's rows are fixed on the piston)");
  }

  // Chamber pressure.
  const auto& ch = c.chamber;
  if (ch.model == ChamberModel::kProfile) {
    if (is_given("chamber.table")) {
      problems.add(src, "chamber.table",
                   "is given but chamber.model is \"profile\"; set chamber.model = \"table\" to "
                   "use the table");
    }
    if (!(ch.rise_start < ch.rise_end && ch.rise_end <= ch.fall_start &&
          ch.fall_start < ch.fall_end)) {
      problems.add(src, "chamber.rise_start/rise_end/fall_start/fall_end",
                   "the ramp angles must satisfy rise_start < rise_end ≤ fall_start < fall_end");
    } else if (ch.fall_end - ch.rise_start > kTwoPi) {
      problems.add(src, "chamber.fall_end",
                   "the profile from rise_start to fall_end spans more than one revolution");
    }
  } else {
    if (ch.table_path.empty()) {
      problems.add(src, "chamber.table", "chamber.model is \"table\" but no table file is given");
    } else {
      std::filesystem::path p(ch.table_path);
      if (p.is_relative()) p = base_dir / p;
      c.chamber.table_resolved_path = std::filesystem::absolute(p).lexically_normal().string();
      try {
        c.chamber.table = read_pressure_table(p, "chamber.table");
      } catch (const InputError& e) {
        problems.add_line(e.what());
      }
    }
  }

  // The elastic solids (docs/model.md §13): derived sizes, then the rules between keys.
  {
    ElasticSpec& el = c.elastic;
    const double bore_radius = c.piston.radius + c.bore.clearance;
    if (!el.bushing_outer_radius) {
      el.bushing_outer_radius = bore_radius + 3e-3;
      out.origin["elastic.bushing_outer_radius"] = Origin::kDerived;
    } else if (*el.bushing_outer_radius <= bore_radius) {
      problems.add(src, "elastic.bushing_outer_radius",
                   fmt::format("{} must exceed the bore radius R_c = R_p + c = {}",
                               units::format(*el.bushing_outer_radius, "mm", units::kLength),
                               units::format(bore_radius, "mm", units::kLength)));
    }
    if (el.bushing_support == BushingSupportChoice::kBlockRing) {
      if (!el.block_ring_outer_radius) {
        el.block_ring_outer_radius = *el.bushing_outer_radius + 10e-3;
        out.origin["elastic.block_ring_outer_radius"] = Origin::kDerived;
      } else if (*el.block_ring_outer_radius <= *el.bushing_outer_radius) {
        problems.add(src, "elastic.block_ring_outer_radius",
                     fmt::format("{} must exceed the bushing's outer radius {}",
                                 units::format(*el.block_ring_outer_radius, "mm", units::kLength),
                                 units::format(*el.bushing_outer_radius, "mm", units::kLength)));
      }
    } else if (is_given("elastic.block_ring_outer_radius")) {
      problems.add(src, "elastic.block_ring_outer_radius",
                   "is only used with elastic.bushing_support = \"block_ring\"");
    }
    if (el.piston_bore_radius >= c.piston.radius) {
      problems.add(src, "elastic.piston_bore_radius",
                   fmt::format("{} must be below the piston radius {}",
                               units::format(el.piston_bore_radius, "mm", units::kLength),
                               units::format(c.piston.radius, "mm", units::kLength)));
    } else if (el.piston_bore_radius == 0 && el.cells_per_patch_circumferential % 2 != 0) {
      problems.add(src, "elastic.cells_per_patch_circumferential",
                   fmt::format("{} is odd; a solid piston's mesh needs an even number (its core "
                               "has one cell per two surface cells)",
                               el.cells_per_patch_circumferential));
    }
    // Local (Winkler) compliances: Lamé's plane-strain bushing (outer surface held) and the
    // piston under external pressure in plane stress (docs/model.md §13, docs/theory.md).
    if (el.model == ElasticModel::kLocal) {
      if (!el.bore_compliance) {
        const double a = bore_radius;
        const double b = *el.bushing_outer_radius;
        const double e = c.surfaces.bore_youngs_modulus;
        const double nu = c.surfaces.bore_poisson;
        const double lambda = e * nu / ((1 + nu) * (1 - 2 * nu));
        const double mu = e / (2 * (1 + nu));
        el.bore_compliance = (b * b - a * a) / a / (2 * (lambda + mu) + 2 * mu * b * b / (a * a));
        out.origin["elastic.bore_compliance"] = Origin::kDerived;
      }
      if (!el.piston_compliance) {
        const double r = c.piston.radius;
        const double a = el.piston_bore_radius;
        const double nu = c.surfaces.piston_poisson;
        el.piston_compliance = r / c.surfaces.piston_youngs_modulus *
                               ((1 - nu) * r * r + (1 + nu) * a * a) / (r * r - a * a);
        out.origin["elastic.piston_compliance"] = Origin::kDerived;
      }
    } else {
      for (const char* key : {"elastic.bore_compliance", "elastic.piston_compliance"}) {
        if (is_given(key)) problems.add(src, key, "is only used with elastic.model = \"local\"");
      }
    }
    if (!el.bushing_mesh.empty()) {
      std::filesystem::path p(el.bushing_mesh);
      if (p.is_relative()) p = base_dir / p;
      el.bushing_mesh_resolved = std::filesystem::absolute(p).lexically_normal().string();
      std::error_code ec;
      if (!std::filesystem::is_regular_file(p, ec)) {
        problems.add(src, "elastic.bushing_mesh",
                     fmt::format("no such file '{}'", el.bushing_mesh_resolved));
      }
    }
  }

  // Output sampling divides the revolution into whole samples.
  const double samples = kTwoPi / c.output.sample_interval;
  if (std::abs(samples - std::round(samples)) > 1e-6 * samples) {
    problems.add(src, "output.sample_interval",
                 fmt::format("{} does not divide 360 deg into a whole number of samples",
                             units::format(c.output.sample_interval, "deg", units::kAngle)));
  }
  {
    auto angles = c.output.snapshot_angles;
    std::sort(angles.begin(), angles.end());
    if (std::adjacent_find(angles.begin(), angles.end()) != angles.end()) {
      problems.add(src, "output.snapshot_angles", "lists the same angle twice");
    }
  }
  problems.throw_if_any(source_name);
  return out;
}

LoadedCase load_case(const std::filesystem::path& file, const std::vector<std::string>& overrides) {
  const std::string text = read_text_file(file, "case");
  const auto base = file.has_parent_path() ? file.parent_path() : std::filesystem::path(".");
  return load_case_text(text, file.string(), base, overrides);
}

}  // namespace pg::io
