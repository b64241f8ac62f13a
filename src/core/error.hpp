// Error types shared by every layer. Messages are complete sentences meant for users.
#pragma once

#include <functional>
#include <stdexcept>
#include <string>

namespace pg {

/// Invalid user input: a case file, a command-line override, a table, a pose.
/// The message names the offending key (dotted path) and the reason.
class InputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// A computation that cannot proceed (singular system, integrator failure, ...).
class SolverError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// A failed evaluation at one state that a smaller time step may avoid (a coupled film solve
/// that did not converge at a trial state): the integrator retries with a smaller step and
/// reports this message if it cannot go on.
class RecoverableSolverError : public SolverError {
 public:
  using SolverError::SolverError;
};

/// The caller asked the computation to stop (a signal, a stop callback): unwinds from wherever
/// it was noticed to the run, which keeps what it has and reports "interrupted".
class Interrupted : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// A stop request the layers below the run can ask without knowing who answers: "" to go on,
/// otherwise the reason (e.g. "SIGTERM received").
using StopCheck = std::function<std::string()>;

/// Process exit codes of the pistongap CLI (documented in docs/user-guide.md).
enum ExitCode : int {
  kExitOk = 0,
  kExitFailure = 1,        // a computation failed midway (partial results are kept)
  kExitUsage = 2,          // wrong command-line usage
  kExitInvalidInput = 3,   // the case or another input file is invalid, or --out cannot be used
  kExitInterrupted = 130,  // SIGINT (128 + 2); SIGTERM gives 143 (128 + 15)
  kExitTerminated = 143,
  kExitHangup = 129,  // SIGHUP (128 + 1): the terminal closed
};

}  // namespace pg
