// Serial reference stepper on settled beds: particle-steps per second, one thread.
#include <benchmark/benchmark.h>

#include <map>
#include <tuple>

#include "bed_cache.hpp"

using namespace rods;

namespace {

const World& bed(int n, double d, double bo) {
  static std::map<std::tuple<int, double, double>, World> cache;
  auto key = std::make_tuple(n, d, bo);
  auto it = cache.find(key);
  if (it == cache.end()) it = cache.emplace(key, bench::settledBed(n, d, bo)).first;
  return it->second;
}

void BM_SerialStep(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  const double d = static_cast<double>(state.range(1));
  const double bo = static_cast<double>(state.range(2));
  World w = bed(n, d, bo);
  SerialStepper stepper(w);
  std::uint64_t contacts = 0, candidates = 0, steps = 0;
  for (auto _ : state) {
    stepper.step();
    contacts += stepper.lastStats().contacts;
    candidates += stepper.lastStats().candidate_pairs;
    ++steps;
  }
  const int mobile = w.particles.mobileCount();
  state.SetItemsProcessed(static_cast<int64_t>(steps) * mobile);
  state.counters["particle_steps_per_s"] =
      benchmark::Counter(double(steps) * mobile, benchmark::Counter::kIsRate);
  state.counters["contacts_per_particle"] = double(contacts) / double(steps) / mobile;
  state.counters["candidates_per_contact"] = double(candidates) / double(std::max<std::uint64_t>(contacts, 1));
  state.counters["ke_per_particle"] = w.kineticEnergy() / mobile;
}

}  // namespace

BENCHMARK(BM_SerialStep)
    ->ArgNames({"n", "d", "Bo"})
    ->Args({3000, 5, 0})
    ->Args({3000, 5, 10000})
    ->Args({3000, 2, 0})
    ->Args({3000, 10, 0})
    ->Unit(benchmark::kMillisecond)
    ->MinTime(2.0);

BENCHMARK_MAIN();
