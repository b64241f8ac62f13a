#include "app/interrupt.hpp"

#include <signal.h>

#include <atomic>

#include <fmt/format.h>

#include "core/error.hpp"

namespace pg::app {

namespace {

std::atomic<int> g_signal{0};
static_assert(std::atomic<int>::is_always_lock_free, "the flag is set in a signal handler");

extern "C" void on_interrupt(int signal_number) { g_signal.store(signal_number); }

}  // namespace

void install_interrupt_handlers() {
  struct sigaction action {};
  action.sa_handler = on_interrupt;
  sigemptyset(&action.sa_mask);
  // No SA_RESTART: a sweep blocked in waitpid() wakes to pass the signal on to its cases.
  // SA_RESETHAND: a second signal takes the default action and ends the process.
  action.sa_flags = SA_RESETHAND;
  sigaction(SIGINT, &action, nullptr);
  sigaction(SIGTERM, &action, nullptr);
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
    default:
      return fmt::format("interrupted by signal {}", interrupt_signal());
  }
}

int interrupt_exit_code() { return 128 + interrupt_signal(); }

// The documented codes (core/error.hpp, docs/outputs.md) are these.
static_assert(kExitInterrupted == 128 + SIGINT && kExitTerminated == 128 + SIGTERM);

}  // namespace pg::app
