#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "app/commands.hpp"
#include "core/error.hpp"
#include "pistongap/version.hpp"

namespace pg::app {

namespace {

std::string python_package_dir() {
  if (const char* env = std::getenv("PISTONGAP_PYTHONPATH"); env != nullptr && *env != '\0') {
    return env;
  }
  for (const char* dir : {kPythonBuildDir, kPythonSourceDir, kPythonInstallDir}) {
    if (std::filesystem::exists(std::filesystem::path(dir) / "pistongap" / "plot" /
                                "__main__.py")) {
      return dir;
    }
  }
  throw SolverError(
      fmt::format("the plotting package pistongap.plot is in none of {}, {} and {}; set "
                  "PISTONGAP_PYTHONPATH",
                  kPythonBuildDir, kPythonSourceDir, kPythonInstallDir));
}

}  // namespace

int run_plot(const PlotOptions& options) {
  namespace fs = std::filesystem;
  const fs::path dir(options.folder);
  if (!fs::is_directory(dir)) {
    throw InputError(fmt::format("plot: {}: no such folder", options.folder));
  }
  if (!fs::exists(dir / "summary.json") && !fs::exists(dir / "index.json")) {
    throw InputError(fmt::format(
        "plot: {} is neither a run folder (no summary.json) nor a sweep folder (no index.json)",
        options.folder));
  }
  const char* env_python = std::getenv("PISTONGAP_PYTHON");
  const std::string python =
      env_python != nullptr && *env_python != '\0' ? env_python : "/usr/bin/python3";
  std::string path = python_package_dir();
  if (const char* old = std::getenv("PYTHONPATH"); old != nullptr && *old != '\0') {
    path += std::string(":") + old;
  }
  ::setenv("PYTHONPATH", path.c_str(), 1);
  ::setenv("MPLBACKEND", "Agg", 1);
  std::vector<std::string> args = {python, "-m", "pistongap.plot", options.folder};
  if (options.quiet) args.emplace_back("--quiet");
  std::vector<char*> argv;
  argv.reserve(args.size() + 1);
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  std::fflush(stdout);
  ::execv(python.c_str(), argv.data());
  // Only reached if the interpreter could not be started.
  throw SolverError(
      fmt::format("plot: cannot run {}: {} (install python3-matplotlib with "
                  "scripts/setup.sh, or set PISTONGAP_PYTHON)",
                  python, std::strerror(errno)));
}

}  // namespace pg::app
