// Kernel benchmarks: rod-rod narrowphase per pair, contact law per contact, Gear predict +
// correct per particle.
#include <benchmark/benchmark.h>

#include <vector>

#include "contact_geometry.hpp"
#include "integrator.hpp"
#include "laws/contact_law.hpp"
#include "random.hpp"
#include "shape.hpp"

using namespace rods;

namespace {

void BM_RodRodNarrowphase(benchmark::State& state) {
  // 1024 random rod pairs near contact (d = 5); half of them touch.
  Random rng(5);
  const int pairs = 1024;
  std::vector<double> vx(4 * pairs), vy(4 * pairs);
  for (int k = 0; k < pairs; ++k) {
    for (int r = 0; r < 2; ++r) {
      const double cx = r * rng.uniform(0, 3), cy = r * rng.uniform(0.5, 1.5);
      const double a = rng.uniform(0, 3.14159);
      vx[4 * k + 2 * r] = cx - 2 * std::cos(a); vy[4 * k + 2 * r] = cy - 2 * std::sin(a);
      vx[4 * k + 2 * r + 1] = cx + 2 * std::cos(a); vy[4 * k + 2 * r + 1] = cy + 2 * std::sin(a);
    }
  }
  std::uint64_t found = 0;
  for (auto _ : state) {
    for (int k = 0; k < pairs; ++k) {
      const WorldShape a{&vx[4 * k], &vy[4 * k], 2, 1, 0.5, 1.0 / 16.0};
      const WorldShape b{&vx[4 * k + 2], &vy[4 * k + 2], 2, 1, 0.5, 1.0 / 16.0};
      forEachFeatureContact(a, b, 1e-4, [&](int, int, int, const VertexEdgeHit& h) {
        found += h.delta > 0;
      });
    }
  }
  benchmark::DoNotOptimize(found);
  state.SetItemsProcessed(state.iterations() * pairs);
}

template <class Tangential>
void BM_ContactLaw(benchmark::State& state) {
  ModelParams p;
  const auto law = laws::makeLaw<Tangential>(p);
  Random rng(9);
  std::vector<Contact> contacts(1024);
  for (Contact& c : contacts) {
    const double a = rng.uniform(0, 6.28);
    c.nx = std::cos(a); c.ny = std::sin(a);
    c.px = rng.uniform(-1, 1); c.py = rng.uniform(-1, 1);
    c.delta = rng.uniform(-1e-5, 1e-3);
  }
  const laws::BodyMotion ma{Vec2(0, 0), Vec2(0.1, -0.2), 0.3}, mb{Vec2(1, 0.5), Vec2(-0.1, 0), -0.2};
  for (auto _ : state) {
    for (Contact& c : contacts) law.apply(c, ma, mb, 2e-6, 5e-6);
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(state.iterations() * contacts.size());
}

void BM_GearPredictCorrect(benchmark::State& state) {
  const int n = 6000;
  GearColumns x, y, th;
  for (auto* c : {&x, &y, &th})
    for (auto& col : *c) col.assign(n, 1e-3);
  std::vector<double> f(n, 1e-5), inv(n, 2e5);
  const Gear5 gear{};
  for (auto _ : state) {
    predictRange<Gear5>(x, 0, n); predictRange<Gear5>(y, 0, n); predictRange<Gear5>(th, 0, n);
    correctRange(gear, x, f.data(), inv.data(), 0.0, 5e-6, 0, n);
    correctRange(gear, y, f.data(), inv.data(), -10.0, 5e-6, 0, n);
    correctRange(gear, th, f.data(), inv.data(), 0.0, 5e-6, 0, n);
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(state.iterations() * n);
}

}  // namespace

BENCHMARK(BM_RodRodNarrowphase);
BENCHMARK_TEMPLATE(BM_ContactLaw, laws::CundallStrack);
BENCHMARK_TEMPLATE(BM_ContactLaw, laws::NoFriction);
BENCHMARK(BM_GearPredictCorrect);

BENCHMARK_MAIN();
