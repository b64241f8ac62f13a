// "Nothing allocates in the time loop": the film solve, its velocity derivatives, and both
// micro-motion models' right-hand sides and the dynamic model's Jacobian, over a revolution
// of the baseline, make no heap allocation once their workspaces are built. malloc is
// interposed for the whole executable (so that Eigen's allocations count too); this
// executable is therefore not built under the sanitizers, which interpose malloc themselves.
#include <gtest/gtest.h>

#include <array>
#include <atomic>
#include <cmath>
#include <cstddef>
#include <numbers>

#include "dynamics/dynamic_model.hpp"
#include "dynamics/quasistatic_model.hpp"
#include "film/elastic_bodies.hpp"
#include "film/film_solver.hpp"
#include "io/loader.hpp"
#include "test_support.hpp"

extern "C" {
void* __libc_malloc(std::size_t);
void* __libc_calloc(std::size_t, std::size_t);
void* __libc_realloc(void*, std::size_t);
void* __libc_memalign(std::size_t, std::size_t);
}

namespace {
std::atomic<long> g_allocations{0};
std::atomic<bool> g_counting{false};
void count() {
  if (g_counting.load(std::memory_order_relaxed)) g_allocations.fetch_add(1);
}

// Allocations made while `f` runs.
template <class F>
long allocations_during(F&& f) {
  g_allocations = 0;
  g_counting = true;
  f();
  g_counting = false;
  return g_allocations.load();
}
}  // namespace

extern "C" {
void* malloc(std::size_t n) {
  count();
  return __libc_malloc(n);
}
void* calloc(std::size_t n, std::size_t size) {
  count();
  return __libc_calloc(n, size);
}
void* realloc(void* p, std::size_t n) {
  count();
  return __libc_realloc(p, n);
}
int posix_memalign(void** p, std::size_t alignment, std::size_t n) {
  count();
  *p = __libc_memalign(alignment, n);
  return *p != nullptr ? 0 : 12;  // ENOMEM
}
void* aligned_alloc(std::size_t alignment, std::size_t n) {
  count();
  return __libc_memalign(alignment, n);
}
}

namespace {

constexpr double kTwoPi = 2.0 * std::numbers::pi;
constexpr int kAngles = 72;  // every 5° of shaft angle

pg::io::Case baseline() { return pg::io::load_case(pg::testing::baseline_case()).value; }

}  // namespace

TEST(NoAllocation, FilmSolvesAndVelocityDerivativesOverARevolution) {
  // The baseline case (40 × 40, snapped rows, graded columns, Reynolds cavitation) with the
  // piston tilted into the bore edges, so that contact, cavitation and changing band heights
  // all occur.
  pg::film::FilmSolver solver(baseline());
  ASSERT_GT(allocations_during([] {
              void* volatile p = std::malloc(8);
              std::free(p);
            }),
            0)
      << "the allocation counter counts nothing";
  const long n = allocations_during([&] {
    for (int k = 0; k < kAngles; ++k) {
      pg::film::FilmState s = solver.nominal_state(kTwoPi * k / kAngles);
      s.ecc_y = 5e-6;
      s.tilt_x = 8e-4;
      s.ecc_y_rate = 1e-4;
      solver.solve(s);
      solver.velocity_derivatives();
    }
  });
  EXPECT_EQ(n, 0);
}

TEST(NoAllocation, MicroMotionModelsOverARevolution) {
  const pg::io::Case c = baseline();
  const auto film = std::make_shared<const pg::film::FilmModel>(c);
  const pg::dynamics::DynamicModel dynamic(c, film);
  const pg::dynamics::QuasistaticModel quasistatic(c, film);
  const auto dws = dynamic.make_workspace();
  const auto qws = quasistatic.make_workspace();
  std::array<double, 12> y{};
  std::array<double, 12> ydot{};
  std::array<double, 144> jac{};
  std::array<double, 4> e{};
  std::array<double, 4> edot{};
  dynamic.state_from_micro({1e-6, 4e-6, 5e-4, -1e-4}, {1e-4, -1e-4, 1e-3, 1e-3}, y.data());
  quasistatic.state_from_micro({1e-6, 4e-6, 5e-4, -1e-4}, {}, e.data());
  const double period = kTwoPi / dynamic.omega();
  const long n = allocations_during([&] {
    for (int k = 0; k < kAngles; ++k) {
      const double t = period * k / kAngles;
      dynamic.rhs(t, y.data(), ydot.data(), *dws);
      dynamic.jacobian(t, y.data(), jac.data(), *dws);
      quasistatic.rhs(t, e.data(), edot.data(), *qws);
    }
  });
  EXPECT_EQ(n, 0);
}

TEST(NoAllocation, CoupledFilmSolvesOverARevolution) {
  // A Roelands oil with rigid bodies (one solve in the reduced pressure, its table and
  // velocity sensitivities) and with deformable ones (the finite-element path with a synthetic
  // circulant operator, and the local bed: Newton–Krylov): the iterations, the transfers and the
  // FFTs allocate nothing once the workspace is built.
  // The transient deformation's history (docs/theory.md) too: solves a third of the lag
  // apart, each accepted, so that both of its branches (one step from the newest entry, and
  // interpolation between two) run, and a sample's reference kept (also without a solve) and
  // pinned.
  struct Variant {
    const char* model;
    bool transient;
  };
  for (const Variant v :
       {Variant{"rigid", false}, Variant{"local", false}, Variant{"finite_element", false},
        Variant{"local", true}, Variant{"finite_element", true}}) {
    const char* model = v.model;
    const bool transient = v.transient;
    const pg::io::Case c = pg::io::load_case(pg::testing::baseline_case(),
                                             {std::string("elastic.model=\"") + model + "\"",
                                              "fluid.viscosity_law=\"roelands\"",
                                              std::string("elastic.deformation_rate=\"") +
                                                  (transient ? "transient" : "ignored") + "\""})
                               .value;
    auto g = std::make_shared<pg::film::GapElasticity>();
    g->model = c.elastic.model;
    g->bore_compliance = c.elastic.bore_compliance.value_or(0.0);
    g->piston_compliance = c.elastic.piston_compliance.value_or(0.0);
    if (c.elastic.model == pg::io::ElasticModel::kFiniteElement) {
      for (const auto& spec : {pg::film::bushing_body(c), pg::film::piston_body(c)}) {
        auto d = std::make_shared<pg::elastic::OperatorData>();
        d->form = pg::elastic::OperatorForm::kCirculant;
        d->grid = spec.grid();
        const int nt = d->grid.n_theta;
        const int na = d->grid.n_axial;
        d->coefficients.assign(static_cast<std::size_t>(nt) * na * na, 0.0);
        for (int l = 0; l < na; ++l) {
          d->coefficients[static_cast<std::size_t>((l * na + l) * nt)] = 1e-14;
        }
        d->chamber_response.assign(static_cast<std::size_t>(d->grid.size()), 0.0);
        d->patch_area.assign(static_cast<std::size_t>(d->grid.size()), d->grid.patch_area());
        (spec.kind == pg::elastic::BodyKind::kBushing ? g->bushing : g->piston) = d;
      }
    }
    if (c.elastic.model == pg::io::ElasticModel::kRigid) g = nullptr;  // μ(p) alone
    pg::film::FilmSolver solver(std::make_shared<const pg::film::FilmModel>(c, nullptr, g));
    const double lag = solver.model().transient_lag();
    auto state = [&](int k) {
      pg::film::FilmState s = solver.nominal_state(kTwoPi * k / kAngles);
      s.ecc_y = 3e-6;
      s.tilt_x = 2e-4;
      s.time = k * lag / 3.0;
      return s;
    };
    auto& ws = solver.workspace();
    pg::film::DeformationReference kept = ws.make_deformation_reference();
    pg::film::DeformationReference sampled = ws.make_deformation_reference();
    pg::film::DeformationClock at_sample;
    ws.save_deformation_clock(at_sample);  // sized here, as sim::RevolutionMap does
    solver.solve(state(0));                // first use of the bands
    ws.accept_deformation(0.0);
    int stepped = 0;
    const long n = allocations_during([&] {
      for (int k = 1; k < kAngles; ++k) {
        const auto& r = solver.solve(state(k));
        EXPECT_GE(r.coupled_iterations, g ? 1 : 0);
        if (!g) solver.velocity_derivatives();
        if (transient) {
          if (ws.deformation_rate_weight() > 0.0) ++stepped;
          ws.save_deformation_clock(at_sample);  // a rollback's copy at every sample
          ws.accept_deformation(state(k).time);
          if (k == kAngles / 2) ws.last_reference(kept);
          if (k == kAngles / 2 + 1) ws.reference_at(solver.model(), state(k + 1), sampled);
          if (k == kAngles - 1) ws.restore_deformation_clock(at_sample, state(k - 1).time);
        }
      }
      if (transient) {
        ws.pin_deformation_reference(kept);
        solver.solve(state(kAngles / 2));
      }
    });
    EXPECT_EQ(n, 0) << model << (transient ? " (transient)" : "");
    if (transient) {
      EXPECT_TRUE(kept.valid);
      EXPECT_TRUE(sampled.valid);  // an output sample's reference, recorded without a solve
      EXPECT_GE(stepped, kAngles - 4) << model;  // all but the first lag's
    }
  }
}
