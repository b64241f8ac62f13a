// `pistongap elastic`: the influence operators of the case's bushing and piston
// (docs/user-guide.md "Elastic bodies"). The operators come from the cache when it holds them
// for these exact bodies; otherwise, and for the VTU fields, the finite-element helper
// pistongap-solid (the one program that loads deal.II) builds them. This side reads the
// cache, applies the operators, prints the table and writes the result folder.
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <csignal>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "app/commands.hpp"
#include "app/console.hpp"
#include "app/interrupt.hpp"
#include "core/error.hpp"
#include "elastic/influence_operator.hpp"
#include "elastic/operator_cache.hpp"
#include "film/elastic_bodies.hpp"
#include "io/fields.hpp"
#include "io/loader.hpp"
#include "io/result_folder.hpp"
#include "pistongap/version.hpp"

namespace pg::app {

namespace fs = std::filesystem;
using ordered_json = nlohmann::ordered_json;

namespace {

fs::path solid_helper() {
  if (const char* h = std::getenv("PISTONGAP_SOLID"); h != nullptr && *h != '\0') return h;
  std::error_code ec;
  const fs::path self = fs::read_symlink("/proc/self/exe", ec);
  if (ec) throw SolverError("elastic: cannot locate the pistongap executable (/proc/self/exe)");
  // Beside this program (the pistongap binary); from the Python module (the interpreter is
  // this program), the build tree's or the installed helper.
  for (const fs::path& dir :
       {self.parent_path(), fs::path(kBuildBinaryDir), fs::path(kInstallBinaryDir)}) {
    if (::access((dir / "pistongap-solid").c_str(), X_OK) == 0) return dir / "pistongap-solid";
  }
  return self.parent_path() / "pistongap-solid";
}

// Runs the helper and waits; a SIGINT/SIGTERM sent to this process alone is passed on once.
int run_helper(const std::vector<std::string>& args) {
  const fs::path exe = solid_helper();
  if (::access(exe.c_str(), X_OK) != 0) {
    throw SolverError(fmt::format(
        "elastic: the finite-element helper '{}' is missing or not executable (it is built and "
        "installed beside pistongap; set PISTONGAP_SOLID to use another)",
        exe.string()));
  }
  std::fflush(stdout);
  std::fflush(stderr);
  const pid_t parent = ::getpid();
  const pid_t pid = ::fork();
  if (pid < 0) throw SolverError(fmt::format("elastic: fork failed: {}", std::strerror(errno)));
  if (pid == 0) {
    ::prctl(PR_SET_PDEATHSIG, SIGKILL);
    if (::getppid() != parent) ::_exit(137);
    std::vector<std::string> a = args;
    a.insert(a.begin(), exe.string());
    std::vector<char*> argv;
    argv.reserve(a.size() + 1);
    for (auto& s : a) argv.push_back(s.data());
    argv.push_back(nullptr);
    ::execv(exe.c_str(), argv.data());
    std::fprintf(stderr, "error: cannot run %s: %s\n", exe.c_str(), std::strerror(errno));
    ::_exit(127);
  }
  bool forwarded = false;
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0) {
    if (errno != EINTR) {
      throw SolverError(fmt::format("elastic: waitpid failed: {}", std::strerror(errno)));
    }
    if (!forwarded && interrupt_signal() != 0) {
      ::kill(pid, interrupt_signal());
      forwarded = true;
    }
  }
  if (WIFSIGNALED(status)) return 128 + WTERMSIG(status);
  return WIFEXITED(status) ? WEXITSTATUS(status) : kExitFailure;
}

struct BodyResult {
  elastic::BodySpec spec;
  fs::path cache_file;
  std::string description;  // canonical_description(spec), computed once (it reads a user mesh)
  elastic::CacheStatus first_status = elastic::CacheStatus::kMissing;
  std::string first_reason;
  elastic::OperatorData cached;  // the operator read at the start, when first_status is kLoaded
  std::optional<elastic::InfluenceOperator> op;
  double uniform_max = 0;  // largest |δ| under 1 MPa on every patch [m]
  double uniform_mid = 0;  // δ at mid-length (θ = 0) under 1 MPa on every patch [m]
  double patch_max = 0;    // largest |C| × 1 MPa [m]
  double chamber_max = 0;  // largest |d| × 1 MPa [m]
  double load_seconds = 0;
};

// Bytes of the VTU fields: two files per body, (degree + 1)³ points per cell, each with its
// coordinates, displacement and radial part (about 60 bytes as ASCII-encoded base64 floats).
std::uintmax_t estimated_vtu_bytes(const std::vector<BodyResult>& bodies) {
  std::uintmax_t bytes = 0;
  for (const auto& b : bodies) {
    const auto& s = b.spec;
    const std::uintmax_t around =
        static_cast<std::uintmax_t>(s.grid_theta) * s.cells_per_patch_theta;
    const std::uintmax_t along =
        static_cast<std::uintmax_t>(s.grid_axial) * s.cells_per_patch_axial;
    const std::uintmax_t cells = around * along * (s.radial_cells + 3);
    bytes += 2 * cells * 27 * 100;
  }
  return bytes + (1 << 16);
}

}  // namespace

void ensure_elastic_operators(const std::string& case_path,
                              const std::vector<std::string>& overrides, const io::Case& c,
                              bool quiet) {
  if (c.elastic.model != io::ElasticModel::kFiniteElement) return;
  const fs::path cache_dir = elastic::default_cache_dir();
  std::vector<std::string> to_build;
  for (const elastic::BodySpec& spec : {film::bushing_body(c), film::piston_body(c)}) {
    elastic::validate(spec);
    const std::string description = elastic::canonical_description(spec);
    const fs::path file = cache_dir / elastic::cache_file_name(spec, description);
    const elastic::CacheRead r = elastic::read_operator(file, description);
    if (r.status != elastic::CacheStatus::kLoaded) {
      oprint("  {} operator: {} ({}): building it with the finite-element helper\n", spec.name(),
             elastic::to_string(r.status), r.reason);
      to_build.emplace_back(spec.name());
    }
  }
  if (to_build.empty()) return;
  std::vector<std::string> args{case_path};
  for (const auto& o : overrides) args.insert(args.end(), {"--set", o});
  args.insert(args.end(), {"--cache-dir", cache_dir.string()});
  for (const auto& name : to_build) args.insert(args.end(), {"--build", name});
  if (quiet) args.emplace_back("--quiet");
  const int code = run_helper(args);
  if (code > 128) {
    throw SolverError(fmt::format("the finite-element helper ended by signal {}", code - 128));
  }
  if (code == kExitInvalidInput) {
    throw InputError("the finite-element helper rejected the case's [elastic] bodies");
  }
  if (code != kExitOk) {
    throw SolverError(fmt::format("the finite-element helper failed (exit {})", code));
  }
}

int run_elastic(const ElasticOptions& options) {
  const io::LoadedCase loaded = load_checked_case(options.case_path, options.overrides);
  const io::Case& c = loaded.value;
  const fs::path cache_dir =
      options.cache_dir.empty() ? elastic::default_cache_dir() : fs::path(options.cache_dir);

  std::vector<BodyResult> bodies(2);
  bodies[0].spec = film::bushing_body(c);
  bodies[1].spec = film::piston_body(c);
  std::vector<std::string> to_build;
  for (auto& b : bodies) {
    elastic::validate(b.spec);
    b.description = elastic::canonical_description(b.spec);
    b.cache_file = cache_dir / elastic::cache_file_name(b.spec, b.description);
    if (options.rebuild) {
      b.first_status = elastic::CacheStatus::kMissing;
      b.first_reason = "--rebuild";
    } else {
      const auto t0 = std::chrono::steady_clock::now();
      elastic::CacheRead r = elastic::read_operator(b.cache_file, b.description);
      b.load_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      b.first_status = r.status;
      b.first_reason = r.reason;
      if (r.status == elastic::CacheStatus::kLoaded) b.cached = std::move(r.data);
    }
    if (b.first_status != elastic::CacheStatus::kLoaded) to_build.emplace_back(b.spec.name());
  }

  // The result folder is checked and locked before anything is computed.
  std::optional<io::ResultFolder> folder;
  if (!options.out_dir.empty()) {
    folder.emplace(options.out_dir,
                   io::ResultFolderOptions{"--out", options.overwrite, "elastic.json",
                                           estimated_vtu_bytes(bodies)});
  }

  oprint("pistongap {}: elastic bodies of {} (cache {})\n", kVersion, c.name, cache_dir.string());
  for (const auto& b : bodies) {
    if (b.first_status != elastic::CacheStatus::kLoaded) {
      oprint("  {}: {} operator, {} ({}): building\n", b.spec.name(),
             b.spec.axisymmetric() ? "circulant" : "dense", elastic::to_string(b.first_status),
             b.first_reason);
    }
  }
  if (!to_build.empty() || folder) {
    std::vector<std::string> args{options.case_path};
    for (const auto& s : options.overrides) args.insert(args.end(), {"--set", s});
    args.insert(args.end(), {"--cache-dir", cache_dir.string()});
    for (const auto& name : to_build) args.insert(args.end(), {"--build", name});
    if (folder) args.insert(args.end(), {"--vtu-dir", folder->staging().string()});
    if (options.quiet) args.emplace_back("--quiet");
    const int code = run_helper(args);
    if (code != kExitOk) {
      if (code > 128) {
        eprint(
            "error: the finite-element helper ended by signal {}; the bodies "
            "built before it stay in the cache\n",
            code - 128);
        if (code == 128 + SIGTERM) return kExitTerminated;
        return code == 128 + SIGHUP ? kExitHangup : kExitInterrupted;
      }
      eprint(
          "error: the finite-element helper failed (exit {}); nothing written "
          "to --out, the bodies built before the failure stay in the cache\n",
          code);
      return code == kExitInvalidInput ? kExitInvalidInput : kExitFailure;
    }
  }

  for (auto& b : bodies) {
    if (b.first_status != elastic::CacheStatus::kLoaded) {
      // Built by the helper just now: read back what it wrote.
      const auto t0 = std::chrono::steady_clock::now();
      elastic::CacheRead r = elastic::read_operator(b.cache_file, b.description);
      b.load_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      if (r.status != elastic::CacheStatus::kLoaded) {
        throw SolverError(fmt::format(
            "elastic: the {} operator is not usable after building it: "
            "'{}' is {} ({})",
            b.spec.name(), b.cache_file.string(), elastic::to_string(r.status), r.reason));
      }
      b.cached = std::move(r.data);
    }
    b.op.emplace(std::move(b.cached));
    const int n = b.op->grid().size();
    std::vector<double> p(n, 1e6);
    std::vector<double> delta(n);
    b.op->apply(p, 0.0, delta);
    for (const double d : delta) b.uniform_max = std::max(b.uniform_max, std::abs(d));
    // Mid-length: the middle ring, or the mean of the two middle rings for an even count.
    const int nt = b.op->grid().n_theta;
    const int na = b.op->grid().n_axial;
    b.uniform_mid = na % 2 == 1 ? delta[static_cast<std::size_t>(nt) * (na / 2)]
                                : 0.5 * (delta[static_cast<std::size_t>(nt) * (na / 2 - 1)] +
                                         delta[static_cast<std::size_t>(nt) * (na / 2)]);
    b.patch_max = b.op->data().largest_coefficient() * 1e6;
    for (const double d : b.op->data().chamber_response) {
      b.chamber_max = std::max(b.chamber_max, std::abs(d) * 1e6);
    }
  }

  oprint("  {:<8} {:<9} {:>8} {:>6} {:>7} {:>9} {:>7}  {:>14} {:>14} {:>14}\n", "body", "operator",
         "grid", "cells", "dofs", "build [s]", "cache", "uniform um/MPa", "patch um/MPa",
         "p_DC um/MPa");
  for (const auto& b : bodies) {
    const auto& d = b.op->data();
    oprint("  {:<8} {:<9} {:>8} {:>6} {:>7} {:>9.2f} {:>7}  {:>14.5f} {:>14.5f} {:>14.5f}\n",
           b.spec.name(), d.form == elastic::OperatorForm::kCirculant ? "circulant" : "dense",
           fmt::format("{}x{}", d.grid.n_theta, d.grid.n_axial), d.cells, d.dofs, d.build_seconds,
           b.first_status == elastic::CacheStatus::kLoaded ? "loaded" : "built",
           b.uniform_max * 1e6, b.patch_max * 1e6, b.chamber_max * 1e6);
  }

  if (folder) {
    ordered_json j;
    j["pistongap"] = {{"version", kVersion}, {"commit", kGitCommit}};
    j["case"] = options.case_path;
    j["case_hash"] = io::case_hash(c);
    ordered_json list = ordered_json::array();
    for (const auto& b : bodies) {
      const auto& d = b.op->data();
      list.push_back(
          {{"body", b.spec.name()},
           {"operator", d.form == elastic::OperatorForm::kCirculant ? "circulant" : "dense"},
           {"grid_circumferential", d.grid.n_theta},
           {"grid_axial", d.grid.n_axial},
           {"radius_m", d.grid.radius},
           {"length_m", d.grid.length},
           {"cells", d.cells},
           {"dofs", d.dofs},
           {"build_seconds", d.build_seconds},
           {"cache", b.first_status == elastic::CacheStatus::kLoaded ? "loaded" : "built"},
           {"cache_file", b.cache_file.string()},
           {"cache_load_seconds", b.load_seconds},
           {"uniform_displacement_per_MPa_m", b.uniform_max},
           {"uniform_mid_length_displacement_per_MPa_m", b.uniform_mid},
           {"patch_displacement_per_MPa_m", b.patch_max},
           {"chamber_displacement_per_MPa_m", b.chamber_max},
           {"vtu",
            {fmt::format("{}_uniform.vtu", b.spec.name()),
             fmt::format("{}_patch.vtu", b.spec.name())}},
           {"description", d.description}});
    }
    j["bodies"] = list;
    const fs::path dir = folder->staging();
    io::write_text_atomically(dir / "elastic.json", j.dump(2) + "\n");
    io::write_case_provenance(dir, c, options.command_line);
    folder->commit();
    oprint("  wrote {}\n", folder->target().string());
  }
  return kExitOk;
}

}  // namespace pg::app
