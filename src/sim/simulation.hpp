// Revolutions until the motion is periodic (MODEL.md §8): samples at a fixed shaft-angle
// interval, the periodic-convergence history, solver statistics. A failure keeps what was
// computed and says where and why.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "dynamics/piston_model.hpp"
#include "dynamics/stiff_integrator.hpp"
#include "film/film_solver.hpp"
#include "io/case.hpp"

namespace pg::sim {

struct Progress {
  int revolution = 0;
  int max_revolutions = 0;
  double shaft_angle_deg = 0;  // within the revolution
  double elapsed_s = 0;
  double last_change = -1;  // periodic-convergence measure of the last revolution
};

struct ConvergenceEntry {
  int revolution = 0;
  double change = 0;  // max relative change of the state over the revolution (MODEL.md §8)
  double wall_time_s = 0;
};

struct RunResult {
  std::string status;   // "converged", "not periodic", "failed"
  std::string failure;  // why it stopped, if it did
  int revolutions = 0;
  std::vector<dynamics::PistonSnapshot> samples;  // of the last (converged) revolution
  std::vector<ConvergenceEntry> history;
  dynamics::IntegratorStats integrator;
  long film_solves = 0;
  long film_factorizations = 0;  // numeric LDLᵀ factorisations of the Reynolds matrix
  double wall_time_s = 0;
};

class Simulation {
 public:
  explicit Simulation(const io::Case& c);

  /// Runs revolutions until periodic or periodic.max_revolutions. Never throws for a
  /// failing computation: the result says "failed" and why.
  RunResult run(const std::function<void(const Progress&)>& on_progress = {});

  film::FilmSolver& film() { return film_; }
  const dynamics::PistonModel& model() const { return model_; }

 private:
  const io::Case& case_;
  film::FilmSolver film_;
  dynamics::PistonModel model_;
};

}  // namespace pg::sim
