// SIGINT, SIGTERM and SIGHUP end a run or a sweep cleanly (docs/user-guide.md, "Exit codes"): the
// first one is recorded here and the work stops at its next check; a second one more than a
// second later ends the process at once (one within the second is the same request delivered
// twice, as `timeout` and a terminal's process group do).
#pragma once

#include <string>

namespace pg::app {

/// Installs the handlers for SIGINT, SIGTERM and SIGHUP, and ignores SIGPIPE (idempotent).
void install_interrupt_handlers();

/// The signal received (SIGINT, SIGTERM, SIGHUP), or 0.
int interrupt_signal();

/// "interrupted by SIGINT" (SIGTERM, SIGHUP), the reason of an interrupted run; "" when none was.
std::string interrupt_reason();

/// The exit code for a run ended by the received signal: 128 + its number (130, 143, 129).
int interrupt_exit_code();

}  // namespace pg::app
