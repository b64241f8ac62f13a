// Runs the pistongap binary and captures its exit code, stdout and stderr.
#pragma once

#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <string>

#include "test_support.hpp"

namespace pg::testing {

/// A path quoted for the shell command line of run_cli.
inline std::string quoted(const std::filesystem::path& p) { return "'" + p.string() + "'"; }

struct CliResult {
  int exit_code = -1;
  std::string out;
  std::string err;
};

/// `args` is a shell-quoted argument string appended to the binary path.
inline CliResult run_cli(const std::string& args, const std::filesystem::path& scratch) {
  const auto out = scratch / "stdout.txt";
  const auto err = scratch / "stderr.txt";
  const std::string cmd = std::string("'") + PG_BINARY + "' " + args + " >'" + out.string() +
                          "' 2>'" + err.string() + "' </dev/null";
  const int status = std::system(cmd.c_str());
  CliResult r;
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.out = read_file(out);
  r.err = read_file(err);
  return r;
}

}  // namespace pg::testing
