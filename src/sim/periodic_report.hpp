// What a run says about its periodic orbit (docs/theory.md "Periodic orbits"): the Floquet
// multipliers of the converged revolution with the dominant mode in the piston's own terms
// (eccentricities, tilts, which end), and, for a run that did not become periodic, a
// diagnosis from its last revolutions: slow convergence, a decaying or growing whirl,
// period doubling, or a sustained (quasi-periodic) motion.
#pragma once

#include <array>
#include <optional>
#include <string>
#include <vector>

#include "dynamics/micro_motion.hpp"
#include "dynamics/periodic_orbit.hpp"
#include "io/case.hpp"

namespace pg::sim {

/// The Floquet analysis of the converged revolution.
struct Stability {
  std::string source;  // "monodromy" (variational equations) or "estimate" (secant pairs)
  std::vector<dynamics::FloquetMultiplier> multipliers;  // largest modulus first
  dynamics::FloquetVerdict verdict = dynamics::FloquetVerdict::kStable;
  /// The dominant mode's amplitudes: e_x, e_y (relative to c), θ_x, θ_y (relative to
  /// c / L_gap(0)), largest 1.
  std::array<double, 4> mode{};
  /// … and of the eccentricity at the outer and inner lubrication edges (relative to c,
  /// largest 1).
  std::array<double, 2> mode_edges{};
  std::string description;  // one line: verdict, |μ|, frequency, the mode
};

/// The micro-motion at one sample of one of the last revolutions.
struct TailSample {
  int revolution = 0;
  double shaft_angle = 0;         // [rad] within the revolution
  std::array<double, 4> micro{};  // e_x, e_y [m], θ_x, θ_y [rad] at the COM
  std::array<double, 4> edges{};  // e_x, e_y at the outer edge, then at the inner edge [m]
};

/// Revolutions of micro-motion kept for the diagnosis and the file last_revolutions.csv.
inline constexpr int kTailRevolutions = 8;

struct Diagnosis {
  /// "slow convergence", "decaying whirl", "growing whirl", "sustained whirl",
  /// "period doubling", or "irregular".
  std::string kind;
  double contraction = 0;      // change ratio per revolution over the last revolutions
  int revolutions_needed = 0;  // to reach ε at that contraction (slow convergence)
  double frequency_ratio = 0;  // of the non-periodic motion, signed: > 0 precesses +x → +y
  double amplitude = 0;        // of the non-periodic motion at its larger end [m]
  std::string end;             // "outer" or "inner"
  double growth = 0;           // amplitude ratio per revolution over the kept revolutions
  std::vector<dynamics::FloquetMultiplier> estimated;  // Ritz values of the iteration
  std::string text;                                    // one paragraph for the report
};

/// The multipliers and dominant mode of `a` (a monodromy's or an estimate's, named by
/// `source`) at the state y0 (t = 0), with the mode in piston terms.
Stability analyse_stability(const io::Case& c, const dynamics::MicroMotionModel& model,
                            const std::vector<double>& y0, const dynamics::FloquetAnalysis& a,
                            const std::string& source);

/// The diagnosis of a run that is not periodic: `changes` the periodic-convergence history,
/// `estimated` the multipliers estimated from the solve's secant pairs (may be empty),
/// `tail` the last revolutions' samples.
Diagnosis diagnose(const io::Case& c, const std::vector<double>& changes,
                   const std::vector<dynamics::FloquetMultiplier>& estimated,
                   const std::vector<TailSample>& tail);

/// The tail as CSV (revolution, shaft_angle_deg, the micro-motion and edge eccentricities).
std::string tail_csv(const std::vector<TailSample>& tail);

}  // namespace pg::sim
