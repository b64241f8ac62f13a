// How a run ended: the closed set written to summary.json ("status") and read back by
// sweeps and the plotting package (through the output schema, docs/outputs.md).
#pragma once

#include <array>
#include <optional>
#include <string_view>

namespace pg {

/// kInvalid is a sweep case whose input was invalid (exit code 3); a run never writes it.
/// kInterrupted is a run stopped by SIGINT, SIGTERM or SIGHUP (exit code 130, 143 or 129).
/// kPeriodicUnstable is a converged periodic orbit whose largest Floquet multiplier lies
/// above 1 + 0.01 (docs/theory.md "Periodic orbits"): a result, exit code 0.
enum class RunStatus {
  kConverged,
  kNotPeriodic,
  kFailed,
  kInvalid,
  kInterrupted,
  kPeriodicUnstable
};

inline constexpr std::array<RunStatus, 6> kAllRunStatuses = {
    RunStatus::kConverged, RunStatus::kNotPeriodic, RunStatus::kFailed,
    RunStatus::kInvalid,   RunStatus::kInterrupted, RunStatus::kPeriodicUnstable};

/// Whether the run ended on a periodic orbit (stable, marginal or unstable): its results are
/// those of a converged revolution.
constexpr bool is_periodic(RunStatus s) {
  return s == RunStatus::kConverged || s == RunStatus::kPeriodicUnstable;
}

/// The status's name in result files: "converged", "not periodic", "failed", "invalid",
/// "interrupted", "periodic unstable".
constexpr std::string_view to_string(RunStatus s) {
  switch (s) {
    case RunStatus::kConverged:
      return "converged";
    case RunStatus::kNotPeriodic:
      return "not periodic";
    case RunStatus::kFailed:
      return "failed";
    case RunStatus::kInvalid:
      return "invalid";
    case RunStatus::kInterrupted:
      return "interrupted";
    case RunStatus::kPeriodicUnstable:
      return "periodic unstable";
  }
  return "failed";
}

/// The status named `name`, or none for a name that is not a status.
constexpr std::optional<RunStatus> parse_run_status(std::string_view name) {
  for (const RunStatus s : kAllRunStatuses) {
    if (to_string(s) == name) return s;
  }
  return std::nullopt;
}

}  // namespace pg
