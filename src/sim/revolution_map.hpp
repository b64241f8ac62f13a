// One revolution of the micro-motion as a map y(kT) → y((k+1)T) (docs/model.md §8), with the
// states at the sample times it passes. The periodic-orbit method drives it: today's fixed-
// point iteration continues the integrator from revolution to revolution (advance); an
// accelerated or Newton method sets the state it wants mapped (restart, then advance) and
// reads the result.
#pragma once

#include <array>
#include <functional>
#include <string>
#include <string_view>
#include <vector>

#include "dynamics/micro_motion.hpp"
#include "dynamics/stiff_integrator.hpp"
#include "io/case.hpp"

namespace pg::sim {

/// How a rollback's restart record begins (docs/theory.md, rollback to a sample), and how
/// many of `restarts` are rollbacks.
inline constexpr std::string_view kRollbackReason = "rolled back to the sample at ";
int count_rollbacks(const std::vector<dynamics::IntegratorRestart>& restarts);

class RevolutionMap {
 public:
  /// The integrator is set up from the case's dynamics options; `model` and `workspace`
  /// must outlive the map.
  RevolutionMap(const io::Case& c, const dynamics::MicroMotionModel& model,
                dynamics::MotionWorkspace& workspace);

  int state_size() const { return n_; }
  int samples() const { return samples_; }
  double period() const { return period_; }

  /// Sets the state at time t and restarts the integrator (order 1, new step size).
  void restart(double t, const double* y);
  /// As restart(), with the variational equations integrated alongside from the identity
  /// (the sensitivities weighed by the model's state scales); the next advance() then gives
  /// the revolution's monodromy matrix. restart() switches them off.
  void restart_with_sensitivities(double t, const double* y);
  /// ∂y(rev T)/∂y((rev − 1) T) after an advance() from restart_with_sensitivities()
  /// (column-major n × n).
  void monodromy(double* m) const { integrator_.sensitivities(m); }

  /// The states at the samples stored by the last advance() ([stored × n]).
  const std::vector<double>& sample_states() const { return states_; }
  int stored_samples() const { return stored_; }

  /// Integrates revolution `rev` (1-based, from (rev − 1) T to rev T) from the integrator's
  /// current state, which `y` holds on entry; writes y(rev T). Keeps the states at the
  /// sample times, the BDF steps between them and the rates' maxima. `on_sample(k)` is
  /// called after sample k. Throws pg::SolverError from the integrator.
  void advance(int rev, std::vector<double>& y, const std::function<void(int k)>& on_sample);

  /// The model evaluated at the samples of revolution `rev` stored by the last advance() (all
  /// of them unless it failed midway): one film solve or force balance each, in the map's
  /// workspace; on a failing evaluation, those before it. With a transient deformation each
  /// sample's film is solved from the reference advance() recorded for it (pinned, as the
  /// run would have solved it there), and the deformation's clock is put back afterwards.
  void evaluate_samples(int rev, std::vector<dynamics::PistonSnapshot>& out) const;

  /// Largest |rate| of each micro-velocity over the last revolution (dynamic model).
  const std::array<double, 4>& rate_maxima() const { return rate_max_; }

  const dynamics::StiffIntegrator& integrator() const { return integrator_; }
  /// Sample intervals integrated a second time after a failure (docs/theory.md, rollback to
  /// a sample), since construction.
  int rollbacks() const { return count_rollbacks(integrator_.stats().restarts); }
  /// Transient deformation: the reference each stored sample's film stepped from (the film
  /// at sample k is re-solved from it by pinning it, film::FilmWorkspace); empty otherwise.
  const std::vector<film::DeformationReference>& sample_references() const { return sample_refs_; }

 private:
  const io::Case& case_;
  const dynamics::MicroMotionModel& model_;
  dynamics::MotionWorkspace& workspace_;
  int n_;
  double period_;
  int samples_;
  double dt_;
  dynamics::StiffIntegrator integrator_;
  std::vector<double> states_;        // [samples × n] of the last revolution
  std::vector<long> interval_steps_;  // BDF steps in the interval ending at each sample
  std::vector<double> scales_;        // the model's state scales
  // Transient deformation (docs/theory.md): the reference deformation the film at each
  // sample of the last revolution steps from (recorded as the run passes it, without a film
  // solve; evaluate_samples and the snapshots solve from it). Preallocated.
  std::vector<film::DeformationReference> sample_refs_;
  // The clock as it was at the last sample (a rollback restores it). Preallocated.
  film::DeformationClock clock_at_sample_;
  long steps_so_far_ = 0;
  int stored_ = 0;
  std::array<double, 4> rate_max_{};

  // integrator_.advance_to(t, y) from the stored sample k of the revolution that began at
  // t0, rolled back to it and tried once more on a failure.
  void advance_from_sample(double t0, int k, double t, std::vector<double>& y);
};

/// The periodic-convergence measure of a revolution (docs/model.md §8): the largest change
/// of the micro-motion between its start and end, eccentricities relative to c, tilts
/// relative to c/L_gap(0), rates relative to their revolution maximum.
double periodic_change(const io::Case& c, const dynamics::MicroMotionModel& model, double t0,
                       const double* y0, double t1, const double* y1,
                       const std::array<double, 4>& rate_max);

}  // namespace pg::sim
