// Revolutions until the motion is periodic (docs/model.md §8): samples at a fixed shaft-angle
// interval, the periodic-convergence history, solver statistics. A failure keeps what was
// computed and says where and why.
#pragma once

#include <functional>
#include <optional>
#include <string>
#include <vector>

#include <memory>

#include "core/run_status.hpp"
#include "dynamics/micro_motion.hpp"
#include "dynamics/stiff_integrator.hpp"
#include "film/film_solver.hpp"
#include "io/case.hpp"
#include "sim/periodic_report.hpp"

namespace pg::sim {

struct Progress {
  bool coarse_start = false;  // the revolutions of the coarse-mesh start (periodic.start)
  int revolution = 0;
  int max_revolutions = 0;
  double shaft_angle_deg = 0;  // within the revolution
  double elapsed_s = 0;
  double last_change = -1;  // periodic-convergence measure of the last revolution
  std::string message;      // a one-off line to show (the outcome of the coarse start)
};

struct ConvergenceEntry {
  int revolution = 0;
  double change = 0;  // max relative change of the state over the revolution (docs/model.md §8)
  double wall_time_s = 0;
  std::string step = "iterate";  // how its start was chosen (periodic.method)
  bool sensitivities = false;    // the variational equations rode along
  bool accepted = true;          // false: a rejected Newton or Anderson trial
};

/// What the periodic-orbit method did and found (docs/theory.md "Periodic orbits").
struct PeriodicOutcome {
  io::PeriodicMethod method = io::PeriodicMethod::kAnderson;
  int sensitivity_revolutions = 0;  // revolutions with the variational equations
  int newton_iterations = 0;
  std::vector<std::string> notes;      // fallbacks taken
  std::optional<Stability> stability;  // of the converged orbit (periodic.stability)
  std::optional<Diagnosis> diagnosis;  // of a run that is not periodic
  // Multipliers estimated from the last run of plain iterations (Ritz values; empty when
  // fewer than three revolutions iterated in a row).
  std::vector<dynamics::FloquetMultiplier> estimated;
  std::vector<TailSample> tail;  // the last kTailRevolutions revolutions
};

/// The coarse-mesh run that gives the first revolution its initial state (periodic.start).
struct CoarseStart {
  bool used = false;  // the initial state came from it
  std::string note;   // why it was not used, if it was attempted
  int elements_circumferential = 0;
  int elements_axial = 0;
  std::optional<RunStatus> status;  // of the coarse run, if it ran
  int revolutions = 0;
  long film_solves = 0;
  double wall_time_s = 0;
};

/// Revolutions the coarse-mesh start may take at least (periodic.max_revolutions bounds the
/// case's own mesh).
inline constexpr int kCoarseMaxRevolutions = 50;

struct RunResult {
  RunStatus status = RunStatus::kFailed;
  std::string failure;  // why it stopped, if it did
  int revolutions = 0;
  std::vector<dynamics::PistonSnapshot> samples;  // of the last (converged) revolution
  // Transient deformation (docs/theory.md): the reference each sample's film stepped from,
  // for re-solving it (the snapshots); empty otherwise.
  std::vector<film::DeformationReference> sample_references;
  std::vector<ConvergenceEntry> history;
  CoarseStart coarse_start;
  PeriodicOutcome periodic;
  std::vector<double> final_state;  // at the end of the last completed revolution
  dynamics::IntegratorStats integrator;
  long film_solves = 0;
  long film_factorizations = 0;  // numeric LDLᵀ factorisations of the Reynolds matrix
  film::CoupledCounts coupled;   // coupled film solves (all zero for a rigid, constant-μ film)
  double wall_time_s = 0;
};

class Simulation {
 public:
  /// Builds the film model, the case's micro-motion model and its workspace (the case is
  /// copied: the simulation owns its description).
  explicit Simulation(const io::Case& c);

  /// Runs revolutions until periodic or periodic.max_revolutions. Never throws for a
  /// failing computation: the result says "failed" and why. `stop` is asked at every sample
  /// (every output.sample_interval of shaft angle) and at every iteration of a coupled film
  /// solve; when it answers a reason, the run ends there with status "interrupted", the
  /// reason, and the samples computed so far.
  RunResult run(const std::function<void(const Progress&)>& on_progress = {},
                const std::function<std::string()>& stop = {});

  const io::Case& case_description() const { return case_; }
  const std::shared_ptr<const film::FilmModel>& film_model() const { return film_model_; }
  const dynamics::MicroMotionModel& model() const { return *model_; }

 private:
  // The initial state: concentric, or from a coarse-mesh run (periodic.start).
  void initial_state(double* y, RunResult& result,
                     const std::function<void(const Progress&)>& on_progress,
                     const std::function<std::string()>& stop);

  io::Case case_;
  bool evaluate_samples_ = true;  // false for the coarse-mesh start, which needs only its state
  std::shared_ptr<const film::FilmModel> film_model_;
  std::unique_ptr<dynamics::MicroMotionModel> model_;
  std::unique_ptr<dynamics::MotionWorkspace> workspace_;
};

}  // namespace pg::sim
