// Messages of the command line to the terminal that never throw (docs/user-guide.md, exit
// codes). fmt::print throws when a write fails, and a write fails when the terminal or the
// reading end of a pipe is gone: a run whose ssh session closed (SIGHUP, then EIO on every
// write) lost its computed revolutions to that exception until 2026-12-24. A message that
// cannot be written is dropped; the run goes on and writes its folder.
#pragma once

#include <cstdio>
#include <string>
#include <utility>

#include <fmt/format.h>

namespace pg::app {

/// fmt::format to `stream`; write errors are ignored.
template <class... T>
void print_to(std::FILE* stream, fmt::format_string<T...> format, T&&... args) noexcept {
  try {
    const std::string text = fmt::format(format, std::forward<T>(args)...);
    std::fwrite(text.data(), 1, text.size(), stream);
  } catch (...) {  // NOLINT(bugprone-empty-catch): a message that cannot be built is dropped
  }
}

/// To standard error (progress, warnings, errors).
template <class... T>
void eprint(fmt::format_string<T...> format, T&&... args) noexcept {
  print_to(stderr, format, std::forward<T>(args)...);
}

/// To standard output (results).
template <class... T>
void oprint(fmt::format_string<T...> format, T&&... args) noexcept {
  print_to(stdout, format, std::forward<T>(args)...);
}

}  // namespace pg::app
