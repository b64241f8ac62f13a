// Film solve (assembly, factorisation, solve, loads) against a bare factorise + solve of the
// same constrained matrix in the same binary: the overhead of the film around its linear
// algebra (docs/performance.md).
#include <benchmark/benchmark.h>

#include <Eigen/SparseCholesky>
#include <cstdlib>
#include <numbers>
#include <string>
#include <vector>

#include "fem/band_ldlt.hpp"
#include "film/film_solver.hpp"
#include "io/loader.hpp"

namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

// The baseline case at n × n elements, on its own (mapped, graded) mesh; PG_BENCH_MESH=snapped
// for the paper's snapped mesh (ungraded, as that mesh requires).
pg::io::Case bench_case(int n) {
  std::vector<std::string> sets = {"film.elements_circumferential=" + std::to_string(n),
                                   "film.elements_axial=" + std::to_string(n)};
  const char* mesh = std::getenv("PG_BENCH_MESH");
  if (mesh && std::string(mesh) == "snapped") {
    sets.insert(sets.end(),
                {"film.mesh=\"snapped\"", "film.edge_grading=0", "film.circumferential_grading=0"});
  }
  return pg::io::load_case(PG_SOURCE_DIR "/cases/zhao2021_baseline.toml", sets).value;
}

// A pose without cavitation (the example pose) and one with an active set.
pg::film::FilmState pose(const pg::film::FilmSolver& solver, bool cavitating) {
  if (!cavitating) {
    pg::film::FilmState s = solver.nominal_state(37 * kDeg);
    s.ecc_x = 2e-6;
    s.ecc_y = -4e-6;
    s.tilt_x = 1e-4;
    return s;
  }
  pg::film::FilmState s = solver.nominal_state(90 * kDeg);
  s.ecc_x = 6e-6;
  s.ecc_y = -8e-6;
  s.tilt_x = 2e-4;
  s.ecc_x_rate = 2e-4;
  return s;
}

void BM_FilmSolve(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  const bool cavitating = state.range(1) != 0;
  pg::film::FilmSolver solver(bench_case(n));
  const auto s = pose(solver, cavitating);
  // Two poses 1 nm apart, alternately: every iteration is a new geometry (an identical state
  // would reuse the last factorisation and the per-point caches), with the active set of
  // the previous solve as the warm start, as in a time step.
  pg::film::FilmState other = s;
  other.ecc_x += 1e-9;
  solver.solve(s);
  int factorizations = 0;
  bool flip = false;
  for (auto _ : state) {
    flip = !flip;
    const auto& loads = solver.solve(flip ? other : s);
    factorizations += loads.factorizations;
    benchmark::DoNotOptimize(loads.force_y);
  }
  state.counters["nodes"] = solver.fem().num_nodes();
  state.counters["gap_nodes"] =
      solver.fem().n_theta() * (solver.fem().row_hi() - solver.fem().row_lo() + 1);
  state.counters["factorizations"] =
      benchmark::Counter(factorizations, benchmark::Counter::kAvgIterations);
  state.counters["cavitated"] = solver.loads().cavitated_area_fraction;
  state.SetLabel(cavitating ? "cavitating" : "full film");
}
BENCHMARK(BM_FilmSolve)->ArgsProduct({{20, 40, 80, 160}, {0, 1}})->Unit(benchmark::kMicrosecond);

// The coupled film at 40 × 40 (docs/theory.md, "Elastohydrodynamic gap"), warm-started as in
// a time step: arg 0 local bodies (Winkler, the derived compliances), 1 Roelands oil with
// rigid bodies, 2 both; the same two poses as BM_FilmSolve. The counter is the Reynolds
// solves per coupled solve; the rigid solve of the same pose is BM_FilmSolve/40/…
void BM_CoupledFilmSolve(benchmark::State& state) {
  const int kind = static_cast<int>(state.range(0));
  const bool cavitating = state.range(1) != 0;
  std::vector<std::string> sets = {"film.elements_circumferential=40", "film.elements_axial=40"};
  if (kind != 1) sets.emplace_back("elastic.model=\"local\"");
  if (kind != 0) sets.emplace_back("fluid.viscosity_law=\"roelands\"");
  pg::film::FilmSolver solver(
      pg::io::load_case(PG_SOURCE_DIR "/cases/zhao2021_baseline.toml", sets).value);
  const auto s = pose(solver, cavitating);
  pg::film::FilmState other = s;
  other.ecc_x += 1e-9;
  solver.solve(s);
  long iterations = 0;
  bool flip = false;
  for (auto _ : state) {
    flip = !flip;
    const auto& loads = solver.solve(flip ? other : s);
    iterations += loads.coupled_iterations;
    benchmark::DoNotOptimize(loads.force_y);
  }
  state.counters["reynolds_solves"] =
      benchmark::Counter(static_cast<double>(iterations), benchmark::Counter::kAvgIterations);
  state.SetLabel(std::string(kind == 0   ? "local"
                             : kind == 1 ? "roelands"
                                         : "local+roelands") +
                 (cavitating ? ", cavitating" : ", full film"));
}
BENCHMARK(BM_CoupledFilmSolve)->ArgsProduct({{0, 1, 2}, {0, 1}})->Unit(benchmark::kMicrosecond);

void BM_BareFactorizeSolve(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  const bool cavitating = state.range(1) != 0;
  pg::film::FilmSolver solver(bench_case(n));
  solver.solve(pose(solver, cavitating));
  const Eigen::SparseMatrix<double> k = solver.fem().constrained_matrix();
  const Eigen::VectorXd f = solver.fem().constrained_rhs();
  Eigen::VectorXd p(f.size());
  // Third argument: 0 = Eigen's sparse LDLᵀ with AMD ordering, 1 = the dense band
  // (fem/band_ldlt.hpp); the strip solver picks the band up to kMaxDenseBandwidth.
  if (state.range(2) == 0) {
    Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>, Eigen::Lower, Eigen::AMDOrdering<int>> ldlt;
    ldlt.analyzePattern(k);
    for (auto _ : state) {
      ldlt.factorize(k);
      p = ldlt.solve(f);
      benchmark::DoNotOptimize(p.data());
    }
  } else {
    pg::fem::BandLdlt band;
    band.analyze(k);
    for (auto _ : state) {
      band.factorize(k);
      p = f;
      band.solve_in_place(p);
      benchmark::DoNotOptimize(p.data());
    }
  }
  state.counters["nodes"] = static_cast<double>(k.rows());
  state.SetLabel(std::string(state.range(2) == 0 ? "sparse AMD, " : "dense band, ") +
                 (cavitating ? "cavitating" : "full film"));
}
BENCHMARK(BM_BareFactorizeSolve)
    ->ArgsProduct({{20, 40, 80, 160}, {0, 1}, {0, 1}})
    ->Unit(benchmark::kMicrosecond);

}  // namespace
