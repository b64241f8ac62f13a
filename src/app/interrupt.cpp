#include "app/interrupt.hpp"

#include <signal.h>
#include <time.h>

#include <atomic>

#include <fmt/format.h>

#include "core/error.hpp"

namespace pg::app {

namespace {

std::atomic<int> g_signal{0};
static_assert(std::atomic<int>::is_always_lock_free, "the flag is set in a signal handler");

// CLOCK_MONOTONIC in ns of the first signal (clock_gettime is async-signal-safe).
std::atomic<long long> g_first_ns{0};
static_assert(std::atomic<long long>::is_always_lock_free, "the time is set in a signal handler");
// A repeat within this of the first signal is the same request delivered twice: `timeout`
// signals the command and then its process group, a terminal's Ctrl-C reaches every process
// of the group. Only a later one ends the process at once.
constexpr long long kRepeatWindowNs = 1'000'000'000;

long long monotonic_ns() {
  timespec t{};
  clock_gettime(CLOCK_MONOTONIC, &t);
  return static_cast<long long>(t.tv_sec) * 1'000'000'000 + t.tv_nsec;
}

extern "C" void on_interrupt(int signal_number) {
  const long long now = monotonic_ns();
  if (g_signal.load() == 0) {
    g_first_ns.store(now);
    g_signal.store(signal_number);
    return;
  }
  if (now - g_first_ns.load() < kRepeatWindowNs) return;  // a duplicate of the first
  signal(signal_number, SIG_DFL);
  raise(signal_number);
}

}  // namespace

void install_interrupt_handlers() {
  struct sigaction action {};
  action.sa_handler = on_interrupt;
  sigemptyset(&action.sa_mask);
  // No SA_RESTART: a sweep blocked in waitpid() wakes to pass the signal on to its cases.
  // A second signal more than a second after the first ends the process at once (the
  // handler then takes the default action); until 2026-12-17 SA_RESETHAND did so for any
  // second one, and `timeout`'s double delivery killed runs with an empty staging folder.
  action.sa_flags = 0;
  sigaction(SIGINT, &action, nullptr);
  sigaction(SIGTERM, &action, nullptr);
  // A closed terminal or a lost ssh session: SIGHUP's default action ends the process at
  // once, with its staging folder and lock left. (A `script` that is itself stopped sends
  // its command SIGTERM and then SIGKILL within a second, which no handler survives:
  // measured 2026-12-22 with strace.)
  sigaction(SIGHUP, &action, nullptr);
  // A closed pipe on standard output or error (`pistongap run … 2>&1 | head`, a reader that
  // died): a failed write (EPIPE) instead of the default end of the process, so that the run
  // goes on and writes its folder (its messages are dropped, app/console.hpp).
  signal(SIGPIPE, SIG_IGN);
}

int interrupt_signal() { return g_signal.load(); }

std::string interrupt_reason() {
  switch (interrupt_signal()) {
    case 0:
      return "";
    case SIGINT:
      return "interrupted by SIGINT";
    case SIGTERM:
      return "interrupted by SIGTERM";
    case SIGHUP:
      return "interrupted by SIGHUP";
    default:
      return fmt::format("interrupted by signal {}", interrupt_signal());
  }
}

int interrupt_exit_code() { return 128 + interrupt_signal(); }

// The documented codes (core/error.hpp, docs/outputs.md) are these.
static_assert(kExitInterrupted == 128 + SIGINT && kExitTerminated == 128 + SIGTERM &&
              kExitHangup == 128 + SIGHUP);

}  // namespace pg::app
