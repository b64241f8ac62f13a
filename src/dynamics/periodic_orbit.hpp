// Periodic orbits of a T-periodic system and their stability (docs/model.md §8, docs/theory.md
// "Periodic orbits"): the period map y((k−1)T) → y(kT) driven to a fixed point by plain
// iteration, Anderson acceleration or Newton shooting with the monodromy matrix from the
// variational equations; the Floquet multipliers of the monodromy matrix; multipliers
// estimated from an iteration's history (Ritz values of its successive differences). The
// pump's revolution map (sim/) and the closed-form oscillators of the tests are both a
// PeriodMap.
#pragma once

#include <complex>
#include <functional>
#include <string>
#include <vector>

#include "io/case.hpp"

namespace pg::dynamics {

/// One period of a T-periodic system, as a map.
class PeriodMap {
 public:
  virtual ~PeriodMap() = default;
  virtual int size() const = 0;
  /// Maps period k (1-based): y holds the state at (k − 1) T and receives y(kT). `restart`:
  /// the integration starts afresh at y; otherwise it continues from where period k − 1
  /// ended (y then holds that state). `monodromy` (n × n column-major, or null): receives
  /// ∂y(kT)/∂y((k − 1)T). Throws pg::SolverError when the integration fails.
  virtual void map(int k, std::vector<double>& y, bool restart, double* monodromy) = 0;
  /// The periodic-convergence measure between the start and the end of period k
  /// (dimensionless; periodic when below the tolerance).
  virtual double change(int k, const std::vector<double>& start,
                        const std::vector<double>& end) const = 0;
  /// A typical size of each state: the norm of Anderson's and Newton's residuals.
  virtual const std::vector<double>& scales() const = 0;
};

struct PeriodicOptions {
  io::PeriodicMethod method = io::PeriodicMethod::kAnderson;
  double tolerance = 0.01;  // of PeriodMap::change
  int max_periods = 50;
  int anderson_depth = 3;
  bool floquet = true;  // integrate the monodromy of the converged period (shooting always does)
};

/// What one period of the solve did.
struct PeriodRecord {
  int period = 0;
  double change = 0;  // PeriodMap::change of this period
  std::string step;   // how its start was chosen: "start", "iterate", "anderson", "newton", …
  bool sensitivities = false;  // the monodromy was integrated along
  bool accepted = true;        // a rejected Newton trial is not
};

struct PeriodicSolution {
  bool converged = false;
  int periods = 0;              // periods integrated
  int sensitivity_periods = 0;  // of which with the variational equations
  int newton_iterations = 0;
  std::vector<double> start;      // the state at the start of the last accepted period
  std::vector<double> end;        // … and at its end
  std::vector<double> monodromy;  // of the last accepted period, if it was integrated (n × n)
  std::vector<PeriodRecord> history;
  // The accepted periods' starts and ends, in order (the secant pairs of the estimate).
  std::vector<std::vector<double>> starts, ends;
  std::vector<std::string> notes;  // fallbacks taken, in order
  int last_period = 0;             // index k of the last period mapped (its samples are kept)
};

/// Drives `map` from y0 to a periodic orbit with the method of `options`. `on_period` is
/// called after each period with its record. Integration failures of plain iteration steps
/// propagate (pg::SolverError); those of an accelerated or Newton trial fall back to plain
/// iteration from the last mapped state (noted). Exceptions other than pg::SolverError
/// (an interrupt) always propagate.
PeriodicSolution solve_periodic(PeriodMap& map, const std::vector<double>& y0,
                                const PeriodicOptions& options,
                                const std::function<void(const PeriodRecord&)>& on_period = {});

/// kUndetermined: an estimate from the revolutions that contradicts their convergence
/// (|μ| ≥ 1 − band from a solve that converged), never a monodromy's verdict.
enum class FloquetVerdict { kStable, kMarginal, kUnstable, kUndetermined };
std::string to_string(FloquetVerdict v);

/// |μ| within 1 ± this is marginal: growth or decay under 1 % a period, below what the
/// monodromy's accuracy and a few periods of a run can tell apart (docs/theory.md).
inline constexpr double kMarginalBand = 0.01;

struct FloquetMultiplier {
  std::complex<double> value;
  double modulus = 0;
  /// arg μ / 2π in [0, 0.5]: the mode's frequency as a fraction of the period's, modulo
  /// whole multiples (a multiplier cannot tell f from k ± f).
  double frequency_ratio = 0;
};

struct FloquetAnalysis {
  std::vector<FloquetMultiplier> multipliers;       // by modulus, largest first
  std::vector<std::complex<double>> dominant_mode;  // eigenvector of multipliers[0], state units
  FloquetVerdict verdict = FloquetVerdict::kStable;
};

/// The eigen-analysis of a monodromy matrix (n × n column-major).
FloquetAnalysis analyse_monodromy(int n, const std::vector<double>& monodromy);

/// Multipliers estimated from the secant pairs of a solve (x_k, G(x_k)), k = 0 … K: the Ritz
/// values of the period map's linearisation on the span of the last differences
/// x_{k+1} − x_k (at most `depth` of them, scaled by `scales`): H = ΔX⁺ ΔG. For plain
/// iteration (x_{k+1} = G(x_k)) the differences are a Krylov sequence of the monodromy
/// matrix and H its Arnoldi projection. Only the modes the solve excited appear; the
/// dominant mode is ΔX times H's eigenvector. Empty multipliers when there are fewer than
/// two differences or they vanish.
FloquetAnalysis estimate_floquet(const std::vector<std::vector<double>>& starts,
                                 const std::vector<std::vector<double>>& ends,
                                 const std::vector<double>& scales, int depth = 4);

/// μ with its modulus and frequency ratio.
FloquetMultiplier make_multiplier(std::complex<double> mu);

}  // namespace pg::dynamics
