// pistongap-solid: the finite-element helper of `pistongap elastic` (docs/architecture.md,
// "Elastic bodies"). The one program linked with deal.II, whose libraries take about half a
// second to load: pistongap starts it only to build operators into the cache or to write the
// solids' VTU fields. Its arguments come from pistongap, not from users:
//   pistongap-solid CASE [--set K=V]... --cache-dir DIR [--build bushing|piston]...
//                   [--vtu-dir DIR] [--quiet]
#include <CLI/CLI.hpp>

#include <cstdio>
#include <exception>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "app/commands.hpp"
#include "core/error.hpp"
#include "elastic/operator_cache.hpp"
#include "elastic/solid_model.hpp"
#include "film/elastic_bodies.hpp"

namespace {

namespace fs = std::filesystem;

int run(int argc, char** argv) {
  CLI::App app{"pistongap-solid: builds elastic influence operators (started by pistongap)"};
  std::string case_path;
  std::vector<std::string> overrides;
  std::string cache_dir;
  std::vector<std::string> build;
  std::string vtu_dir;
  bool quiet = false;
  app.add_option("case", case_path, "Case file (TOML)")->required();
  app.add_option("--set", overrides, "Override a case key");
  app.add_option("--cache-dir", cache_dir, "Operator cache folder")->required();
  app.add_option("--build", build, "Bodies to build into the cache")
      ->check(CLI::IsMember({"bushing", "piston"}));
  app.add_option("--vtu-dir", vtu_dir, "Write the VTU fields here");
  app.add_flag("--quiet", quiet, "No progress output");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? pg::kExitOk : pg::kExitUsage;
  }

  const pg::io::LoadedCase loaded = pg::app::load_checked_case(case_path, overrides);
  const std::vector<pg::elastic::BodySpec> specs = {pg::film::bushing_body(loaded.value),
                                                    pg::film::piston_body(loaded.value)};
  for (const auto& spec : specs) {
    const std::string name = spec.name();
    const bool wanted = std::find(build.begin(), build.end(), name) != build.end();
    if (!wanted && vtu_dir.empty()) continue;
    if (!quiet) {
      fmt::print("  {}: meshing and factorising ...\n", name);
      std::fflush(stdout);
    }
    pg::elastic::SolidModel model(spec);
    const auto& st = model.stats();
    if (!quiet) {
      fmt::print("  {}: {} cells, {} dofs (Q{}); assembled in {:.2f} s, factorised in {:.2f} s\n",
                 name, st.cells, st.dofs, spec.degree, st.assembly_seconds,
                 st.factorisation_seconds);
      std::fflush(stdout);
    }
    if (wanted) {
      int last_tenth = -1;
      const pg::elastic::OperatorData d = model.build_operator(false, [&](int done, int total) {
        const int tenth = 10 * done / total;
        if (!quiet && tenth != last_tenth) {
          last_tenth = tenth;
          fmt::print("  {}: solved {}/{} load cases\n", name, done, total);
          std::fflush(stdout);
        }
      });
      const fs::path file = fs::path(cache_dir) / pg::elastic::cache_file_name(spec);
      pg::elastic::write_operator(file, d);
      if (!quiet) {
        fmt::print("  {}: operator built in {:.2f} s, cached as {}\n", name, d.build_seconds,
                   file.string());
      }
    }
    if (!vtu_dir.empty()) {
      // 1 MPa on every patch, and 1 MPa on the patch at θ = 0 in the middle ring.
      const int n = spec.grid().size();
      model.write_vtu((fs::path(vtu_dir) / (name + "_uniform.vtu")).string(),
                      std::vector<double>(n, 1e6), 0.0);
      std::vector<double> patch(n, 0.0);
      patch[static_cast<std::size_t>(spec.grid_theta) * (spec.grid_axial / 2)] = 1e6;
      model.write_vtu((fs::path(vtu_dir) / (name + "_patch.vtu")).string(), patch, 0.0);
      if (!quiet) fmt::print("  {}: wrote {}_uniform.vtu, {}_patch.vtu\n", name, name, name);
    }
    std::fflush(stdout);
  }
  return pg::kExitOk;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    return run(argc, argv);
  } catch (const std::exception& e) {
    return pg::app::report_failure(e);
  }
}
