// Runs the pistongap binary and captures its exit code, stdout and stderr.
#pragma once

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <functional>
#include <string>
#include <thread>
#include <vector>

#include "test_support.hpp"

extern char** environ;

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

/// A pistongap process started in the background (for signals and concurrent use): its
/// stdout and stderr go to files in `scratch`.
struct Background {
  pid_t pid = -1;
  std::filesystem::path out, err;
};

inline Background spawn_cli(const std::vector<std::string>& args,
                            const std::filesystem::path& scratch, const std::string& tag) {
  Background b;
  b.out = scratch / (tag + ".stdout.txt");
  b.err = scratch / (tag + ".stderr.txt");
  std::vector<std::string> all = {PG_BINARY};
  all.insert(all.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (auto& a : all) argv.push_back(a.data());
  argv.push_back(nullptr);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, 0, "/dev/null", O_RDONLY, 0);
  posix_spawn_file_actions_addopen(&actions, 1, b.out.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_addopen(&actions, 2, b.err.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  if (posix_spawn(&b.pid, PG_BINARY, &actions, nullptr, argv.data(), environ) != 0) b.pid = -1;
  posix_spawn_file_actions_destroy(&actions);
  return b;
}

/// Waits for the process; its exit code, or 128 + the signal that ended it.
inline int wait_exit(const Background& b) {
  int status = 0;
  if (::waitpid(b.pid, &status, 0) != b.pid) return -1;
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}

/// Polls `ready` every 10 ms for up to `limit`; whether it became true.
inline bool wait_until(const std::function<bool()>& ready,
                       std::chrono::seconds limit = std::chrono::seconds(120)) {
  const auto deadline = std::chrono::steady_clock::now() + limit;
  while (!ready()) {
    if (std::chrono::steady_clock::now() > deadline) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return true;
}

/// Entries of `dir` whose names start with `prefix` (hidden staging folders, lock files).
inline int count_prefixed(const std::filesystem::path& dir, const std::string& prefix) {
  int n = 0;
  std::error_code ec;
  for (const auto& e : std::filesystem::directory_iterator(dir, ec)) {
    if (e.path().filename().string().rfind(prefix, 0) == 0) ++n;
  }
  return n;
}

}  // namespace pg::testing
