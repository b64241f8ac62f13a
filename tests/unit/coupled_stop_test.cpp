// A stop request (a signal, a Python stop callback) is asked inside coupled film solves, not
// only at the run's samples: a run stuck in long failing coupled solves ends within one
// iteration (until 2026-12-17 a SIGTERM waited for the next sample, minutes away).
#include <gtest/gtest.h>

#include <string>

#include "core/error.hpp"
#include "film/film_solver.hpp"
#include "io/loader.hpp"
#include "sim/simulation.hpp"
#include "test_support.hpp"

namespace {

pg::io::Case local_bed_case() {
  return pg::io::load_case(pg::testing::baseline_case(),
                           {"film.elements_circumferential=12", "film.elements_axial=8",
                            "elastic.model=\"local\""})
      .value;
}

}  // namespace

TEST(CoupledStop, AFilmSolveAsksTheStopAtEveryIterationAndKeepsNoHalfResult) {
  pg::film::FilmSolver solver(local_bed_case());
  pg::film::FilmState s = solver.nominal_state(0.6);
  s.ecc_y = 8e-6;
  s.tilt_x = 3e-4;
  int asked = 0;
  const pg::StopCheck stop = [&]() -> std::string { return ++asked > 2 ? "test stop" : ""; };
  solver.workspace().set_stop(&stop);
  try {
    solver.solve(s);
    FAIL() << "the solve did not stop";
  } catch (const pg::Interrupted& e) {
    EXPECT_NE(std::string(e.what()).find("test stop during a coupled film solve (iteration 3)"),
              std::string::npos)
        << e.what();
  }
  EXPECT_EQ(asked, 3);
  // Without the stop the next solve starts as a fresh one would (nothing converged yet) and
  // gives its loads exactly.
  solver.workspace().set_stop(nullptr);
  const pg::film::FilmLoads after = solver.solve(s);
  pg::film::FilmSolver fresh(local_bed_case());
  const pg::film::FilmLoads reference = fresh.solve(s);
  EXPECT_GT(after.coupled_iterations, 2);
  EXPECT_EQ(after.force_y, reference.force_y);
  EXPECT_EQ(after.coupled_iterations, reference.coupled_iterations);
}

TEST(CoupledStop, ARunWithACoupledFilmStopsInsideAFilmSolve) {
  pg::sim::Simulation sim(local_bed_case());
  int asked = 0;
  // The first samples' solves take several iterations each: the 40th request falls inside
  // one of them (the samples alone would ask once per 0.5°).
  const pg::sim::RunResult r =
      sim.run({}, [&]() -> std::string { return ++asked >= 40 ? "test stop" : ""; });
  EXPECT_EQ(r.status, pg::RunStatus::kInterrupted);
  EXPECT_NE(r.failure.find("test stop during a coupled film solve"), std::string::npos)
      << r.failure;
  EXPECT_EQ(asked, 40);  // asked no more once stopped (the kept samples' solves run to end)
}
