#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>
#include <numbers>
#include <utility>
#include <vector>

#include <fmt/format.h>

#include "app/api.hpp"
#include "app/commands.hpp"
#include "app/console.hpp"
#include "core/error.hpp"
#include "film/film_model.hpp"
#include "io/fields.hpp"
#include "io/schema.hpp"
#include "pistongap/version.hpp"
#include "pump/chamber_pressure.hpp"
#include "pump/kinematics.hpp"
#include "sim/outputs.hpp"
#include "tribology/flow_factors.hpp"

namespace pg::app {

namespace {

// Film workspaces a run holds at once: the integrator's, the dynamic Jacobian's probe, and
// the snapshots' (docs/architecture.md).
int workspaces_of_a_run(const io::Case& c) {
  return c.dynamics.model == io::DynamicsModel::kDynamic ? 3 : 2;
}

// Share of the machine's memory a run may plan for.
constexpr double kMemoryShare = 0.5;

double physical_memory_bytes() {
  const long pages = ::sysconf(_SC_PHYS_PAGES);
  const long page = ::sysconf(_SC_PAGE_SIZE);
  return pages > 0 && page > 0 ? static_cast<double>(pages) * static_cast<double>(page) : 0.0;
}

}  // namespace

int report_failure(const std::exception& e) {
  std::fflush(stdout);
  eprint("error: {}\n", e.what());
  return dynamic_cast<const InputError*>(&e) != nullptr ? kExitInvalidInput : kExitFailure;
}

std::string command_line(int argc, char** argv) {
  std::string line;
  for (int i = 0; i < argc; ++i) line += (i ? " " : "") + std::string(argv[i]);
  return line;
}

void check_case(const io::Case& c) {
  pump::validate_geometry(c);
  // A mesh beyond the machine is bad input, found before anything is computed. The estimate
  // is the film mesh's alone: the model is built with rigid bodies, because the
  // finite-element operators are read from the cache, which a first run has not yet filled
  // (ensure_elastic_operators builds them after this check).
  io::Case mesh_only = c;
  mesh_only.elastic.model = io::ElasticModel::kRigid;
  const film::FilmModel film(mesh_only);
  const double coupled_bytes =
      c.elastic.model == io::ElasticModel::kRigid ? 0.0 : film.full_system_bytes();
  const double need = (film.estimated_workspace_bytes() + coupled_bytes) * workspaces_of_a_run(c);
  const double have = physical_memory_bytes();
  if (have > 0.0 && need > kMemoryShare * have) {
    throw InputError(fmt::format(
        "invalid case {}: film.elements_circumferential, film.elements_axial: a {} × {} mesh "
        "needs about {:.1f} GB for a run ({:.3g} s per film solve), more than half of this "
        "machine's {:.1f} GB; choose a coarser mesh",
        c.source_path, c.film.elements_circumferential, c.film.elements_axial, need / 1e9,
        film.estimated_solve_seconds(), have / 1e9));
  }
}

io::LoadedCase load_checked_case(const std::string& path,
                                 const std::vector<std::string>& overrides) {
  io::LoadedCase loaded = io::load_case(path, overrides);
  check_case(loaded.value);
  return loaded;
}

namespace {

std::string origin_tag(const io::LoadedCase& loaded, const std::string& key) {
  const auto it = loaded.origin.find(key);
  if (it == loaded.origin.end()) return "";
  switch (it->second) {
    case io::Origin::kFile:
      return "";
    case io::Origin::kOverride:
      return "  (--set)";
    case io::Origin::kDefault:
      return "  (default)";
    case io::Origin::kDerived:
      return "  (derived)";
  }
  return "";
}

std::string display(const io::Field& f, const io::Value& v) {
  using io::Kind;
  switch (f.kind) {
    case Kind::kQuantity:
      return units::format(v.number, f.unit, f.dimension);
    case Kind::kNumber:
      return fmt::format("{:.6g}", v.number);
    case Kind::kInteger:
      return fmt::format("{}", v.integer);
    case Kind::kChoice:
    case Kind::kString:
    case Kind::kPath:
      return v.text.empty() ? "\"\"" : v.text;
    case Kind::kQuantityList:
    case Kind::kVector3: {
      std::string out = "[";
      for (std::size_t i = 0; i < v.list.size(); ++i) {
        out += (i ? ", " : "") + units::format(v.list[i], f.unit, f.dimension);
      }
      return out + "]";
    }
  }
  return "";
}

}  // namespace

std::vector<DerivedQuantity> derived_quantities(const io::Case& c) {
  const pump::Kinematics k(c);
  const double sigma =
      tribology::composite_roughness(c.surfaces.piston_roughness, c.surfaces.bore_roughness);
  const double area = std::numbers::pi * c.piston.radius * c.piston.radius;
  const pump::ChamberPressure p_dc(c.chamber);
  const double e_prime =
      tribology::composite_modulus(c.surfaces.piston_youngs_modulus, c.surfaces.piston_poisson,
                                   c.surfaces.bore_youngs_modulus, c.surfaces.bore_poisson);
  const double alpha = k.cylinder_length_ratio();
  const char* interface = "";
  switch (k.interface_type()) {
    case pump::Interface::kConstant:
      interface = "C (constant gap length)";
      break;
    case pump::Interface::kPartlyVariable:
      interface = "partly variable (0 < α_L < 1)";
      break;
    case pump::Interface::kVariable:
      interface = "V (gap length varies over the whole stroke)";
      break;
  }
  double gap_min = 1e300;
  double gap_max = -1e300;
  double p_max = -1e300;
  constexpr int kSamples = 720;
  for (int i = 0; i < kSamples; ++i) {
    const double phi = 2.0 * std::numbers::pi * i / kSamples;
    gap_min = std::min(gap_min, k.edges(phi).length);
    gap_max = std::max(gap_max, k.edges(phi).length);
    p_max = std::max(p_max, p_dc(phi));
  }

  std::vector<DerivedQuantity> rows;
  auto row = [&rows](const char* label, const std::string& text,
                     std::vector<std::pair<std::string, std::pair<double, std::string>>> values) {
    rows.push_back({label, text, std::move(values)});
  };
  row("stroke L_stroke", fmt::format("{:.2f} mm", k.stroke() * 1e3),
      {{"stroke", {k.stroke(), "m"}}});
  row("minimum overlap L_min (at ODC)", fmt::format("{:.2f} mm", k.min_overlap() * 1e3),
      {{"min_overlap", {k.min_overlap(), "m"}}});
  row("block position z_case", fmt::format("{:.3f} mm", k.block_position() * 1e3),
      {{"block_position", {k.block_position(), "m"}}});
  row("cylinder-length ratio α_L", fmt::format("{:.3f}{}", alpha, alpha >= 1.0 ? " (≥ 1)" : ""),
      {{"cylinder_length_ratio", {alpha, "1"}}});
  row("interface", interface, {});
  row("gap length min / max", fmt::format("{:.2f} mm / {:.2f} mm", gap_min * 1e3, gap_max * 1e3),
      {{"gap_length_min", {gap_min, "m"}}, {"gap_length_max", {gap_max, "m"}}});
  row("composite roughness σ", fmt::format("{:.4g} um", sigma * 1e6),
      {{"composite_roughness", {sigma, "m"}}});
  row("c/σ", sigma > 0 ? fmt::format("{:.4g}", c.bore.clearance / sigma) : "∞ (smooth surfaces)",
      {{"clearance_over_roughness",
        {sigma > 0 ? c.bore.clearance / sigma : std::numeric_limits<double>::infinity(), "1"}}});
  const double vr =
      tribology::variance_ratio_difference(c.surfaces.piston_roughness, c.surfaces.bore_roughness);
  row("variance ratio V_r1 − V_r2", fmt::format("{:.4f}", vr),
      {{"variance_ratio_difference", {vr, "1"}}});
  if (!c.surfaces.contact_modulus_given) {
    row("composite modulus E'", fmt::format("{:.4g} GPa", e_prime * 1e-9),
        {{"composite_modulus", {e_prime, "Pa"}}});
  }
  row("contact modulus K·E'",
      fmt::format("{:.4g} MPa{}", c.surfaces.contact_modulus * 1e-6,
                  c.surfaces.contact_modulus_given ? " (given)" : ""),
      {{"contact_modulus", {c.surfaces.contact_modulus, "Pa"}}});
  row("inertia J_px / J_py",
      fmt::format("{:.4g} / {:.4g} kg m^2", c.piston.inertia_x, c.piston.inertia_y),
      {{"inertia_x", {c.piston.inertia_x, "kg m^2"}},
       {"inertia_y", {c.piston.inertia_y, "kg m^2"}}});
  row("piston area A_p", fmt::format("{:.4g} mm^2", area * 1e6), {{"piston_area", {area, "m^2"}}});
  row("peak axial velocity ω R_pitch tanγ", fmt::format("{:.4f} m/s", k.peak_axial_velocity()),
      {{"peak_axial_velocity", {k.peak_axial_velocity(), "m/s"}}});
  row("sliding velocity u = ω R_p", fmt::format("{:.4f} m/s", k.sliding_velocity()),
      {{"sliding_velocity", {k.sliding_velocity(), "m/s"}}});
  row("peak chamber force p_max A_p", fmt::format("{:.1f} N", p_max * area),
      {{"peak_chamber_force", {p_max * area, "N"}}});
  row("swash side load p_max A_p tanγ", fmt::format("{:.1f} N", p_max * area * k.tan_tilt()),
      {{"swash_side_load", {p_max * area * k.tan_tilt(), "N"}}});
  const film::FilmModel film(c);
  const double memory = film.estimated_workspace_bytes() * workspaces_of_a_run(c);
  row("memory of a run (estimate)", fmt::format("{:.0f} MB", memory / 1e6),
      {{"run_memory_estimate", {memory, "B"}}});
  row("film solve time (estimate)", fmt::format("{:.2g} ms", film.estimated_solve_seconds() * 1e3),
      {{"film_solve_time_estimate", {film.estimated_solve_seconds(), "s"}}});
  return rows;
}

int run_check(const CheckOptions& options) {
  const io::LoadedCase loaded = load_checked_case(options.case_path, options.overrides);
  const io::Case& c = loaded.value;

  oprint("pistongap {} ({}): case {} is valid.\n", kVersion, kGitCommit, options.case_path);
  oprint("\nResolved case (display units; values not in the file are marked):\n");
  for (const auto& section : io::case_sections()) {
    bool header = false;
    for (const auto& f : io::case_schema()) {
      if (f.key.substr(0, f.key.find('.')) != section.name) continue;
      const auto v = f.get(c);
      if (!v) continue;
      if (!header) {
        oprint("[{}]\n", section.name);
        header = true;
      }
      oprint("  {:<26} {}{}\n", f.key.substr(f.key.find('.') + 1), display(f, *v),
             origin_tag(loaded, f.key));
    }
  }

  oprint("\nDerived quantities:\n");
  for (const DerivedQuantity& d : derived_quantities(c)) {
    oprint("  {:<34} {}\n", d.label, d.text);
  }

  if (!options.resolved_out.empty()) {
    const std::string text =
        io::resolved_case_toml(c, {fmt::format("pistongap {} ({})", kVersion, kGitCommit),
                                   fmt::format("from {}", options.case_path)});
    io::write_text_atomically(options.resolved_out, text);
    oprint("\nResolved case written to {}\n", options.resolved_out);
  }
  return kExitOk;
}

int run_case_reference() {
  oprint("{}", io::case_reference_markdown());
  return kExitOk;
}

int run_output_reference(bool json) {
  oprint("{}", json ? sim::outputs_json() : sim::outputs_markdown());
  return kExitOk;
}

}  // namespace pg::app
