#include "sim/simulation.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

#include <fmt/format.h>

#include "core/error.hpp"
#include "sim/revolution_map.hpp"

namespace pg::sim {

namespace {
constexpr double kTwoPi = 2.0 * std::numbers::pi;
}

Simulation::Simulation(const io::Case& c)
    : case_(c),
      film_model_(std::make_shared<const film::FilmModel>(case_)),
      model_(dynamics::make_micro_motion_model(case_, film_model_)),
      workspace_(model_->make_workspace()) {}

void Simulation::initial_state(double* y, RunResult& result,
                               const std::function<void(const Progress&)>& on_progress,
                               const std::function<std::string()>& stop) {
  model_->initial_state(y);
  CoarseStart& cs = result.coarse_start;
  if (case_.periodic.start != io::PeriodicStart::kCoarse) return;
  const int coarse_nc = case_.periodic.coarse_elements_circumferential;
  const int coarse_na = case_.periodic.coarse_elements_axial;
  if (case_.film.elements_circumferential <= coarse_nc && case_.film.elements_axial <= coarse_na) {
    cs.note = "the case mesh is not finer than the coarse mesh";
    return;
  }
  io::Case coarse_case = case_;
  coarse_case.film.elements_circumferential = coarse_nc;
  coarse_case.film.elements_axial = coarse_na;
  coarse_case.periodic.start = io::PeriodicStart::kConcentric;
  // periodic.max_revolutions bounds the case's own mesh: a mesh study's one revolution of
  // the fine mesh from the coarse orbit (max_revolutions = 1) still starts from a periodic
  // coarse state (docs/theory.md, start).
  coarse_case.periodic.max_revolutions =
      std::max(case_.periodic.max_revolutions, kCoarseMaxRevolutions);
  cs.elements_circumferential = coarse_nc;
  cs.elements_axial = coarse_na;
  RunResult r;
  try {
    Simulation coarse(coarse_case);
    coarse.evaluate_samples_ = false;
    r = coarse.run(
        [&](const Progress& p) {
          if (!on_progress) return;
          Progress q = p;
          q.coarse_start = true;
          on_progress(q);
        },
        stop);
  } catch (const std::exception& e) {
    r.status = RunStatus::kFailed;
    r.failure = e.what();
  }
  if (r.status == RunStatus::kInterrupted) throw Interrupted(r.failure);
  cs.status = r.status;
  cs.revolutions = r.revolutions;
  cs.film_solves = r.film_solves;
  cs.wall_time_s = r.wall_time_s;
  // A coarse run that is not periodic within max_revolutions still ends nearer the orbit
  // than the concentric state; one that failed does not give a state.
  Progress done;
  if (r.status == RunStatus::kFailed ||
      r.final_state.size() != static_cast<std::size_t>(model_->state_size())) {
    cs.note = "the coarse run failed (" + r.failure + "); starting concentric";
    done.message = fmt::format("coarse start ({} × {}): {}", cs.elements_circumferential,
                               cs.elements_axial, cs.note);
  } else {
    std::copy(r.final_state.begin(), r.final_state.end(), y);
    cs.used = true;
    done.message = fmt::format(
        "coarse start ({} × {}): {} after {} revolutions (change {:.3g}), {:.1f} s; the case's "
        "mesh starts from its state",
        cs.elements_circumferential, cs.elements_axial, to_string(r.status), r.revolutions,
        r.history.empty() ? 0.0 : r.history.back().change, r.wall_time_s);
  }
  if (on_progress) on_progress(done);
}

namespace {
// The pump's revolution map as a dynamics::PeriodMap: each period is one revolution of
// RevolutionMap, with the caller's stop check and progress at every sample; the last
// revolutions' micro-motion is kept for the diagnosis.
class PumpPeriodMap : public dynamics::PeriodMap {
 public:
  PumpPeriodMap(const io::Case& c, const dynamics::MicroMotionModel& model, RevolutionMap& map,
                std::function<void(int rev, int k)> on_sample)
      : c_(c), model_(model), map_(map), on_sample_(std::move(on_sample)) {
    scales_.resize(static_cast<std::size_t>(model.state_size()));
    model.state_scales(scales_.data());
  }
  int size() const override { return map_.state_size(); }
  void map(int k, std::vector<double>& y, bool restart, double* monodromy) override {
    const double t0 = (k - 1) * map_.period();
    if (monodromy) {
      map_.restart_with_sensitivities(t0, y.data());
    } else if (restart) {
      map_.restart(t0, y.data());
    }
    map_.advance(k, y, [&](int s) { on_sample_(k, s); });
    if (monodromy) map_.monodromy(monodromy);
    last_ = k;
    keep_tail(k);
  }
  double change(int k, const std::vector<double>& a, const std::vector<double>& b) const override {
    return periodic_change(c_, model_, (k - 1) * map_.period(), a.data(), k * map_.period(),
                           b.data(), map_.rate_maxima());
  }
  const std::vector<double>& scales() const override { return scales_; }

  std::vector<TailSample> tail() const {
    std::vector<TailSample> out;
    for (const auto& r : tail_) out.insert(out.end(), r.begin(), r.end());
    return out;
  }

 private:
  void keep_tail(int k) {
    std::vector<TailSample> rev;
    const int n = map_.state_size();
    const double dt = map_.period() / map_.samples();
    for (int j = 0; j < map_.stored_samples(); ++j) {
      const double t = (k - 1) * map_.period() + j * dt;
      const double* y = map_.sample_states().data() + static_cast<std::ptrdiff_t>(j) * n;
      TailSample ts;
      ts.revolution = k;
      ts.shaft_angle = j * c_.output.sample_interval;
      ts.micro = model_.micro_position(t, y);
      const auto e = model_.pump().kinematics().edges(ts.shaft_angle);
      ts.edges = {ts.micro[0] + e.outer * ts.micro[3], ts.micro[1] - e.outer * ts.micro[2],
                  ts.micro[0] + e.inner * ts.micro[3], ts.micro[1] - e.inner * ts.micro[2]};
      rev.push_back(ts);
    }
    tail_.push_back(std::move(rev));
    if (static_cast<int>(tail_.size()) > kTailRevolutions) tail_.erase(tail_.begin());
  }

  const io::Case& c_;
  const dynamics::MicroMotionModel& model_;
  RevolutionMap& map_;
  std::function<void(int, int)> on_sample_;
  std::vector<double> scales_;
  std::vector<std::vector<TailSample>> tail_;
  int last_ = 0;
};
}  // namespace

RunResult Simulation::run(const std::function<void(const Progress&)>& on_progress,
                          const std::function<std::string()>& stop) {
  RunResult result;
  result.periodic.method = case_.periodic.method;
  const auto start = std::chrono::steady_clock::now();
  auto elapsed = [&] {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  };
  RevolutionMap map(case_, *model_, *workspace_);
  const int n = map.state_size();
  // Long coupled film solves ask the stop request too, once per iteration (a run stuck in
  // failing solves answers a signal within one of them, not at its next sample).
  struct StopGuard {
    dynamics::MotionWorkspace& ws;
    ~StopGuard() { ws.set_stop(nullptr); }
  } stop_guard{*workspace_};
  if (stop) workspace_->set_stop(&stop);
  std::vector<double> y(static_cast<std::size_t>(n));
  try {
    initial_state(y.data(), result, on_progress, stop);
  } catch (const Interrupted& e) {
    result.status = RunStatus::kInterrupted;
    result.failure = std::string(e.what()) + " (during the coarse-mesh start)";
    result.wall_time_s = elapsed();
    return result;
  }
  Progress progress;
  progress.max_revolutions = case_.periodic.max_revolutions;
  PumpPeriodMap pmap(case_, *model_, map, [&](int rev, int k) {
    if (stop) {
      if (std::string why = stop(); !why.empty()) {
        throw Interrupted(fmt::format("{} during revolution {} at {:.1f} deg", why, rev,
                                      k * case_.output.sample_interval * 180.0 / std::numbers::pi));
      }
    }
    if (!on_progress) return;
    progress.revolution = rev;
    progress.shaft_angle_deg = k * case_.output.sample_interval * 180.0 / std::numbers::pi;
    progress.elapsed_s = elapsed();
    on_progress(progress);
  });
  dynamics::PeriodicOptions po;
  po.method = case_.periodic.method;
  po.tolerance = case_.periodic.tolerance;
  po.max_periods = case_.periodic.max_revolutions;
  po.floquet = case_.periodic.stability == io::PeriodicStability::kFloquet;
  // The film is evaluated at the sample states (one force balance or film solve each) only
  // for the revolution that is kept: the converged one, the last one, or the one that failed.
  auto evaluate_samples = [&](int rev) {
    result.samples.clear();
    result.sample_references.clear();
    if (evaluate_samples_ && rev > 0) {
      map.evaluate_samples(rev, result.samples);
      // A transient deformation: each stored sample's reference, for the snapshots.
      const auto& refs = map.sample_references();
      if (!refs.empty()) {
        result.sample_references.assign(refs.begin(), refs.begin() + map.stored_samples());
      }
    }
  };
  int last_rev = 0;
  std::vector<double> changes;
  auto on_period = [&](const dynamics::PeriodRecord& r) {
    last_rev = r.period;
    result.revolutions = r.period;
    result.history.push_back({r.period, r.change, elapsed(), r.step, r.sensitivities, r.accepted});
    if (r.accepted && r.change >= 0) {
      changes.push_back(r.change);
      progress.last_change = r.change;
    }
  };
  auto finish_periodic = [&](const dynamics::PeriodicSolution& sol) {
    result.periodic.sensitivity_revolutions = sol.sensitivity_periods;
    result.periodic.newton_iterations = sol.newton_iterations;
    result.periodic.notes = sol.notes;
    result.periodic.tail = pmap.tail();
    if (!sol.end.empty()) result.final_state = sol.end;
    result.periodic.estimated =
        dynamics::estimate_floquet(sol.starts, sol.ends, pmap.scales()).multipliers;
  };
  // The periodic-orbit method (periodic.method) from the initial state (docs/model.md §8).
  try {
    const dynamics::PeriodicSolution sol = dynamics::solve_periodic(pmap, y, po, on_period);
    finish_periodic(sol);
    evaluate_samples(sol.last_period);
    if (sol.converged) {
      result.status = RunStatus::kConverged;
      if (!sol.monodromy.empty() && case_.periodic.stability != io::PeriodicStability::kNone) {
        result.periodic.stability = analyse_stability(
            case_, *model_, sol.start, dynamics::analyse_monodromy(n, sol.monodromy), "monodromy");
      } else if (case_.periodic.stability == io::PeriodicStability::kEstimate) {
        auto est = dynamics::estimate_floquet(sol.starts, sol.ends, pmap.scales());
        // The estimate sees only the modes the revolutions excited, through differences that
        // the map's nonlinearity and the integration error blur: one that says the orbit the
        // solve converged to is not attracting contradicts that convergence, and is reported
        // as such, never as an unstable orbit (docs/theory.md "Periodic orbits").
        if (est.verdict != dynamics::FloquetVerdict::kStable) {
          est.verdict = dynamics::FloquetVerdict::kUndetermined;
        }
        if (!est.multipliers.empty()) {
          result.periodic.stability = analyse_stability(case_, *model_, sol.start, est, "estimate");
        }
      }
      if (result.periodic.stability &&
          result.periodic.stability->verdict == dynamics::FloquetVerdict::kUnstable) {
        result.status = RunStatus::kPeriodicUnstable;
      }
    } else {
      result.status = RunStatus::kNotPeriodic;
      result.periodic.diagnosis =
          diagnose(case_, changes, result.periodic.estimated, result.periodic.tail);
      result.failure = fmt::format(
          "the motion did not become periodic to ε = {} within {} revolutions (last change "
          "{:.3g}); {}",
          case_.periodic.tolerance, case_.periodic.max_revolutions,
          changes.empty() ? 0.0 : changes.back(), result.periodic.diagnosis->text);
    }
  } catch (const Interrupted& e) {
    // What this revolution computed up to the stop is kept, as for a failure (a second
    // signal more than a second later ends the process at once, app/interrupt.hpp).
    result.status = RunStatus::kInterrupted;
    result.failure = e.what();
    result.periodic.tail = pmap.tail();
    workspace_->set_stop(nullptr);  // the samples' film solves run to their end
    try {
      evaluate_samples(last_rev + 1);
    } catch (const std::exception&) {
    }
  } catch (const std::exception& e) {
    result.status = RunStatus::kFailed;
    result.failure = e.what();
    result.periodic.tail = pmap.tail();
    // Keep what this revolution computed before the failure: the samples whose film
    // evaluation succeeds, up to the first that does not.
    try {
      evaluate_samples(last_rev + 1);
    } catch (const std::exception&) {
      // result.samples holds the samples evaluated before the one that failed.
    }
  }
  result.integrator = map.integrator().stats();
  result.film_solves = workspace_->film_solves();
  result.film_factorizations = workspace_->film_factorizations();
  result.coupled = workspace_->coupled_counts();
  result.wall_time_s = elapsed();
  return result;
}

}  // namespace pg::sim
