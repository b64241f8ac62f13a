// The revolution map's rollback to a sample (docs/theory.md, "Rollback to a sample"): a
// sample interval whose integration fails for good (the integrator's own restarts included)
// is integrated once more from the sample it started at, in shorter steps; a second failure
// is final and names both. Coarse baseline, dynamic model.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "core/error.hpp"
#include "dynamics/micro_motion.hpp"
#include "film/film_model.hpp"
#include "io/loader.hpp"
#include "sim/revolution_map.hpp"
#include "test_support.hpp"

namespace {

namespace dyn = pg::dynamics;

// The case's dynamic model, whose right-hand side fails recoverably (as a coupled film solve
// that stalls, docs/results-ehd.md) at every evaluation once one beyond t_fail has: until
// the map has rolled back, or (`forever`) always.
class FailingModel final : public dyn::MicroMotionModel {
 public:
  FailingModel(const pg::io::Case& c, const std::shared_ptr<const pg::film::FilmModel>& f,
               double t_fail, bool forever)
      : MicroMotionModel(c, f),
        inner_(dyn::make_micro_motion_model(c, f)),
        t_fail_(t_fail),
        forever_(forever) {}
  const pg::sim::RevolutionMap* map = nullptr;
  mutable int failures = 0;

  pg::io::DynamicsModel kind() const override { return inner_->kind(); }
  int state_size() const override { return inner_->state_size(); }
  std::unique_ptr<dyn::MotionWorkspace> make_workspace() const override {
    return inner_->make_workspace();
  }
  void state_from_micro(const std::array<double, 4>& position,
                        const std::array<double, 4>& velocity, double* y) const override {
    inner_->state_from_micro(position, velocity, y);
  }
  void rhs(double t, const double* y, double* ydot, dyn::MotionWorkspace& ws) const override {
    failing_ = failing_ || t > t_fail_;
    if (failing_ && (forever_ || map->rollbacks() == 0)) {
      ++failures;
      throw pg::RecoverableSolverError("the test's film solve stalled");
    }
    inner_->rhs(t, y, ydot, ws);
  }
  bool has_jacobian() const override { return inner_->has_jacobian(); }
  void jacobian(double t, const double* y, double* jac, dyn::MotionWorkspace& ws) const override {
    inner_->jacobian(t, y, jac, ws);
  }
  const dyn::PistonSnapshot& evaluate(double t, const double* y,
                                      dyn::MotionWorkspace& ws) const override {
    return inner_->evaluate(t, y, ws);
  }
  void state_scales(double* scale) const override { inner_->state_scales(scale); }
  void film_pose(double t, const double* y, pg::film::FilmState& s) const override {
    inner_->film_pose(t, y, s);
  }
  std::array<double, 4> micro_position(double t, const double* y) const override {
    return inner_->micro_position(t, y);
  }
  std::optional<std::array<double, 4>> micro_velocity(double t, const double* y) const override {
    return inner_->micro_velocity(t, y);
  }

 protected:
  int position_count() const override { return inner_->state_size() / 2; }  // q, then q̇

 private:
  std::unique_ptr<dyn::MicroMotionModel> inner_;
  double t_fail_;
  bool forever_;
  mutable bool failing_ = false;
};

struct CoarsePump {
  pg::io::Case c = pg::io::load_case(pg::testing::baseline_case(),
                                     {"film.elements_circumferential=16", "film.elements_axial=10"})
                       .value;
  std::shared_ptr<const pg::film::FilmModel> film = std::make_shared<const pg::film::FilmModel>(c);
};

// Sample interval 40 → 41 (20°–20.5°), where the piston is pressed into the bore by the
// pumping stroke's rising load: the failure comes halfway through it.
constexpr int kSample = 40;

}  // namespace

namespace {
// The largest difference of two revolutions of the same model from the same start: the
// eccentricities at every sample [c], and the end states in their scales.
double revolution_difference(const dyn::MicroMotionModel& m, const pg::sim::RevolutionMap& a,
                             const std::vector<double>& ya, const pg::sim::RevolutionMap& b,
                             const std::vector<double>& yb, double clearance) {
  const int n = m.state_size();
  const double dt = a.period() / a.samples();
  double worst = 0.0;
  for (int k = 0; k < std::min(a.stored_samples(), b.stored_samples()); ++k) {
    const auto at = static_cast<std::ptrdiff_t>(k) * n;
    const auto pa = m.micro_position(k * dt, a.sample_states().data() + at);
    const auto pb = m.micro_position(k * dt, b.sample_states().data() + at);
    for (std::size_t i = 0; i < 2; ++i) {
      worst = std::max(worst, std::abs(pa[i] - pb[i]) / clearance);
    }
  }
  std::vector<double> scales(static_cast<std::size_t>(n));
  m.state_scales(scales.data());
  for (std::size_t i = 0; i < scales.size(); ++i) {
    worst = std::max(worst, std::abs(ya[i] - yb[i]) / scales[i]);
  }
  return worst;
}

// One revolution of `model` from the concentric start.
std::vector<double> revolution(pg::sim::RevolutionMap& map, const dyn::MicroMotionModel& model) {
  std::vector<double> y(static_cast<std::size_t>(map.state_size()));
  model.initial_state(y.data());
  map.restart(0.0, y.data());
  map.advance(1, y, {});
  return y;
}
}  // namespace

TEST(RevolutionRollback, AFailedIntervalIsIntegratedAgainFromItsSampleAndGivesTheSameRevolution) {
  const CoarsePump s;
  const auto reference = dyn::make_micro_motion_model(s.c, s.film);
  const auto ws_ref = reference->make_workspace();
  pg::sim::RevolutionMap ref_map(s.c, *reference, *ws_ref);
  const double dt = ref_map.period() / ref_map.samples();
  FailingModel failing(s.c, s.film, (kSample + 0.5) * dt, false);
  const auto ws = failing.make_workspace();
  pg::sim::RevolutionMap map(s.c, failing, *ws);
  failing.map = &map;
  // The solution itself, to far tighter tolerances than the case's.
  CoarsePump tight_pump;
  tight_pump.c =
      pg::io::load_case(pg::testing::baseline_case(),
                        {"film.elements_circumferential=16", "film.elements_axial=10",
                         "dynamics.relative_tolerance=1e-8", "dynamics.absolute_tolerance=1e-7",
                         "dynamics.rate_absolute_tolerance=1e-6"})
          .value;
  tight_pump.film = std::make_shared<const pg::film::FilmModel>(tight_pump.c);
  const auto tight = dyn::make_micro_motion_model(tight_pump.c, tight_pump.film);
  const auto ws_tight = tight->make_workspace();
  pg::sim::RevolutionMap tight_map(tight_pump.c, *tight, *ws_tight);

  const auto y_ref = revolution(ref_map, *reference);
  const auto y = revolution(map, failing);
  const auto y_tight = revolution(tight_map, *tight);
  EXPECT_GT(failing.failures, 10);  // CVODE's own retries and restart failed first
  EXPECT_EQ(map.rollbacks(), 1);
  bool recorded = false;
  for (const auto& r : map.integrator().stats().restarts) {
    if (!r.reason.starts_with(pg::sim::kRollbackReason)) continue;
    EXPECT_EQ(r.reason.find("rolled back to the sample at revolution 1, shaft angle "), 0u);
    recorded = true;
    // To the sample before the failure: at most two before the interval the failure is in
    // (the step that failed may have started before sample kSample).
    const double k = r.time / dt;
    EXPECT_NEAR(k, std::round(k), 1e-9) << r.reason;
    EXPECT_LE(k, kSample + 0.5) << r.reason;
    EXPECT_GE(k, kSample - 2.0) << r.reason;
    EXPECT_NE(r.reason.find("the test's film solve stalled"), std::string::npos) << r.reason;
  }
  EXPECT_TRUE(recorded);
  EXPECT_EQ(pg::sim::count_rollbacks(map.integrator().stats().restarts), 1);
  // The rolled-back revolution is as near the solution as the undisturbed one: both are
  // within the case's integrator tolerances (rtol 1e-5, positions 1e-4 and rates 1e-3 of
  // their scales) of it, the rolled-back one on another path of steps. A rollback that lost
  // the state or restarted from the wrong sample would be off by the motion over a sample
  // interval (0.01–0.1 of c here). Another path of steps, restarted at order 1, has an error
  // of the same order, not the same: at most 3× (measured 1.65×).
  const double e_ref =
      revolution_difference(*reference, ref_map, y_ref, tight_map, y_tight, s.c.bore.clearance);
  const double e_rb =
      revolution_difference(*reference, map, y, tight_map, y_tight, s.c.bore.clearance);
  std::printf(
      "[ measured ] largest difference from the tight run: undisturbed %.3g, rolled "
      "back %.3g\n",
      e_ref, e_rb);
  EXPECT_LE(e_rb, 3.0 * e_ref);
}

TEST(RevolutionRollback, ASecondFailureIsFinalAndNamesBoth) {
  const CoarsePump s;
  const auto probe = dyn::make_micro_motion_model(s.c, s.film);
  const auto ws_probe = probe->make_workspace();
  const pg::sim::RevolutionMap probe_map(s.c, *probe, *ws_probe);
  const double dt = probe_map.period() / probe_map.samples();
  FailingModel failing(s.c, s.film, (kSample + 0.5) * dt, true);
  const auto ws = failing.make_workspace();
  pg::sim::RevolutionMap map(s.c, failing, *ws);
  failing.map = &map;
  std::vector<double> y(static_cast<std::size_t>(map.state_size()));
  failing.initial_state(y.data());
  map.restart(0.0, y.data());
  std::string what;
  try {
    map.advance(1, y, {});
  } catch (const pg::SolverError& e) {
    what = e.what();
  }
  ASSERT_FALSE(what.empty()) << "the revolution did not fail";
  EXPECT_EQ(map.rollbacks(), 1);
  EXPECT_NE(what.find("the second attempt, after a rollback to the sample at revolution 1, "
                      "shaft angle "),
            std::string::npos)
      << what;
  EXPECT_NE(what.find("(the first: integration failed at revolution 1, shaft angle "),
            std::string::npos)
      << what;
  EXPECT_NE(what.find("with steps of at most 1/8 of the sample interval"), std::string::npos)
      << what;
  // The samples up to the failed interval are kept (a failed run writes what it has).
  EXPECT_GE(map.stored_samples(), kSample - 1);
  EXPECT_LE(map.stored_samples(), kSample + 1);
}
