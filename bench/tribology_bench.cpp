// Cost of the roughness and contact factors, evaluated per quadrature point in the film
// solver (docs/model.md §4–5).
#include <benchmark/benchmark.h>

#include "tribology/contact.hpp"
#include "tribology/flow_factors.hpp"

namespace {

void BM_FlowFactorsAtPoint(benchmark::State& state) {
  const auto& c = pg::tribology::coefficients(1.0);
  double H = 0.3;
  for (auto _ : state) {
    double s = pg::tribology::pressure_flow_x(H, c) + pg::tribology::pressure_flow_y(H, c) +
               pg::tribology::shear_flow(H, c) + pg::tribology::contact_factor(H) +
               pg::tribology::shear_stress_f(H) + pg::tribology::shear_stress_fs(H, c) +
               pg::tribology::shear_stress_fp(H, c);
    benchmark::DoNotOptimize(s);
    H = H < 8.0 ? H + 0.01 : 0.3;
  }
}
BENCHMARK(BM_FlowFactorsAtPoint);

void BM_F52(benchmark::State& state) {
  const auto form =
      state.range(0) == 0 ? pg::tribology::F52Form::kFit : pg::tribology::F52Form::kExact;
  double H = 0.0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(pg::tribology::f52(H, form));
    H = H < 4.5 ? H + 0.001 : 0.0;
  }
  state.SetLabel(state.range(0) == 0 ? "fit" : "exact (table)");
}
BENCHMARK(BM_F52)->Arg(0)->Arg(1);

}  // namespace
