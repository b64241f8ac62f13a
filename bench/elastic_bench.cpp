// The elastic operators of the baseline case (docs/performance.md): building the bushing's
// and the piston's (mesh, assembly, CHOLMOD factorisation, one solve per ring), loading both
// from the cache, and applying both to a 40 × 40 film pressure field with the transfers to
// and from the film mesh, as the elastic film will every solve. PG_BENCH_ELASTIC_SET
// ("key=value,key=value") overrides case keys (the smoke test's coarse grid); the cache is
// elastic::default_cache_dir() ($PISTONGAP_CACHE_DIR).
#include <benchmark/benchmark.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <numbers>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "app/commands.hpp"
#include "elastic/influence_operator.hpp"
#include "elastic/operator_cache.hpp"
#include "elastic/solid_model.hpp"
#include "elastic/surface_transfer.hpp"
#include "film/elastic_bodies.hpp"

namespace {

namespace fs = std::filesystem;
using pg::elastic::BodySpec;

std::vector<BodySpec> bodies() {
  std::vector<std::string> sets;
  if (const char* e = std::getenv("PG_BENCH_ELASTIC_SET")) {
    std::stringstream in(e);
    for (std::string item; std::getline(in, item, ',');) sets.push_back(item);
  }
  const auto c = pg::app::load_checked_case(PG_SOURCE_DIR "/cases/zhao2021_baseline.toml", sets);
  return {pg::film::bushing_body(c.value), pg::film::piston_body(c.value)};
}

fs::path cache_file(const BodySpec& b) {
  return pg::elastic::default_cache_dir() / pg::elastic::cache_file_name(b);
}

// Builds the operators into the cache if it does not hold them.
void ensure_cached() {
  for (const BodySpec& b : bodies()) {
    const auto r = pg::elastic::read_operator(cache_file(b), pg::elastic::canonical_description(b));
    if (r.status == pg::elastic::CacheStatus::kLoaded) continue;
    pg::elastic::SolidModel m(b);
    pg::elastic::write_operator(cache_file(b), m.build_operator());
  }
}

void BM_ElasticBuild(benchmark::State& state) {
  const BodySpec b = bodies()[static_cast<std::size_t>(state.range(0))];
  for (auto _ : state) {
    pg::elastic::SolidModel m(b);
    const pg::elastic::OperatorData d = m.build_operator();
    benchmark::DoNotOptimize(d.coefficients.data());
    state.counters["dofs"] = static_cast<double>(d.dofs);
    state.counters["factorise_s"] = m.stats().factorisation_seconds;
  }
  state.SetLabel(b.name());
}
BENCHMARK(BM_ElasticBuild)->Arg(0)->Arg(1)->Iterations(1)->Unit(benchmark::kSecond);

void BM_ElasticCacheLoadBoth(benchmark::State& state) {
  ensure_cached();
  const std::vector<BodySpec> b = bodies();
  for (auto _ : state) {
    for (const BodySpec& s : b) {
      auto r = pg::elastic::read_operator(cache_file(s), pg::elastic::canonical_description(s));
      if (r.status != pg::elastic::CacheStatus::kLoaded) state.SkipWithError("cache not loaded");
      pg::elastic::InfluenceOperator op(std::move(r.data));
      benchmark::DoNotOptimize(&op);
    }
  }
}
BENCHMARK(BM_ElasticCacheLoadBoth)->Unit(benchmark::kMillisecond);

void BM_ElasticApplyBoth(benchmark::State& state) {
  ensure_cached();
  const int nt = 40;
  const int rows = 41;  // 40 elements along the gap
  std::vector<pg::elastic::InfluenceOperator> ops;
  std::vector<pg::elastic::SurfaceTransfer> transfers;
  for (const BodySpec& s : bodies()) {
    auto r = pg::elastic::read_operator(cache_file(s), pg::elastic::canonical_description(s));
    ops.emplace_back(std::move(r.data));
    transfers.emplace_back(ops.back().grid(), nt, rows);
  }
  // A film over 40 mm of the 66 mm surfaces, columns clustered as the baseline's film mesh.
  std::vector<double> theta(nt);
  for (int i = 0; i < nt; ++i) {
    const double x = 2 * std::numbers::pi * i / nt;
    theta[i] = x - 0.5 * std::sin(x) / 1.0 * 0.5;
  }
  std::vector<double> s(rows);
  std::vector<double> p(static_cast<std::size_t>(rows) * nt);
  std::mt19937 gen(3);
  std::uniform_real_distribution<double> u(0.0, 50e6);
  for (double& x : p) x = u(gen);
  std::vector<double> patch_p;
  std::vector<double> delta;
  std::vector<double> film(p.size());
  for (auto _ : state) {
    for (std::size_t b = 0; b < ops.size(); ++b) {
      const auto& g = ops[b].grid();
      for (int j = 0; j < rows; ++j) s[j] = 0.1 * g.length + 0.6 * g.length * j / (rows - 1);
      patch_p.resize(g.size());
      delta.resize(g.size());
      transfers[b].to_patches(theta, s, p, 0.0, 16e6, patch_p);
      ops[b].apply(patch_p, 16e6, delta);
      transfers[b].to_film(delta, theta, s, film);
      benchmark::DoNotOptimize(film.data());
    }
  }
}
BENCHMARK(BM_ElasticApplyBoth)->Unit(benchmark::kMicrosecond);

}  // namespace

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
