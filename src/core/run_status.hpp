// How a run ended: the closed set written to summary.json ("status") and read back by
// sweeps and the plotting package (through the output schema, docs/outputs.md).
#pragma once

#include <array>
#include <optional>
#include <string_view>

namespace pg {

/// kInvalid is a sweep case whose input was invalid (exit code 3); a run never writes it.
enum class RunStatus { kConverged, kNotPeriodic, kFailed, kInvalid };

inline constexpr std::array<RunStatus, 4> kAllRunStatuses = {
    RunStatus::kConverged, RunStatus::kNotPeriodic, RunStatus::kFailed, RunStatus::kInvalid};

/// The status's name in result files: "converged", "not periodic", "failed", "invalid".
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
