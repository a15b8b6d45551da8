// One time step on settled dense beds (deposited random piles; the brick lattices as a labelled
// extra case, bed:1): the graph stepper at 1..N threads and the serial reference. Reports particle-steps per second, feature contacts per particle, candidate pairs
// per feature contact and bytes per particle.
#include <benchmark/benchmark.h>

#include <map>
#include <thread>
#include <tuple>

#include "bed_cache.hpp"
#include "graph_stepper.hpp"
#include "serial_stepper.hpp"

using namespace rods;

namespace {

const WorldState& bed(int n, double d, double bo, BedKind kind = BedKind::Deposited) {
  static std::map<std::tuple<int, double, double, BedKind>, WorldState> cache;
  const auto key = std::make_tuple(n, d, bo, kind);
  auto it = cache.find(key);
  if (it == cache.end()) it = cache.emplace(key, bench::settledBed(n, d, bo, 0.5, kind)).first;
  return it->second;
}

// Times stepper.step() and reports the counters; bytes(): heap bytes of the stepper (0: unknown),
// asked after the timed steps, when every buffer has grown to what stepping needs.
template <class Stepper, class Bytes>
void timeSteps(benchmark::State& state, const World& w, Stepper& stepper, Bytes&& bytes) {
  stepper.step();  // warm up the buffers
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
  state.counters["bytes_per_particle"] = double(bytes()) / mobile;
}

void BM_GraphStep(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  const double d = static_cast<double>(state.range(1));
  const double bo = static_cast<double>(state.range(2));
  const WorldState& start = bed(n, d, bo, state.range(4) == 1 ? BedKind::Brick : BedKind::Deposited);
  World w = start.world;
  GraphOptions o;
  o.threads = static_cast<int>(state.range(3));
  o.forces_on_request = true;  // as a deposition steps: forces kept only for its output steps
  // Layout experiments; results do not depend on either.
  if (const char* c = std::getenv("RODS_BENCH_CELL")) o.cell_size = std::atof(c);
  if (const char* b = std::getenv("RODS_BENCH_BANDS_PER_THREAD")) o.bands_per_thread = std::atoi(b);
  if (const char* k = std::getenv("RODS_BENCH_SKIN")) o.skin = std::atof(k);
  GraphStepper stepper(w, o, start.contacts);
  state.counters["bands"] = stepper.bandCount();
  const std::uint64_t findings_before = stepper.pairFindings();
  timeSteps(state, w, stepper, [&] { return stepper.memoryBytes(); });
  // Steps per pair finding (the Verlet skin's reuse); the warm-up step is not counted.
  state.counters["steps_per_pair_finding"] =
      double(state.iterations()) / double(std::max<std::uint64_t>(1, stepper.pairFindings() - findings_before - 1));
}

void BM_SerialStep(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  const double d = static_cast<double>(state.range(1));
  const double bo = static_cast<double>(state.range(2));
  const WorldState& start = bed(n, d, bo, state.range(3) == 1 ? BedKind::Brick : BedKind::Deposited);
  World w = start.world;
  SerialStepper stepper(w, {}, start.contacts);
  timeSteps(state, w, stepper, [] { return std::size_t{0}; });
}

// What the pruned graphs and compile-time laws save, on one bed (6000 rods, d = 5, settled with
// Bo = 1e4, mu = 0.5), 1 thread: 0 = everything on (cohesion, friction; analysis off),
// 1 = cohesion off (no cohesion nodes), 2 = friction off (no spring nodes, the frictionless law),
// 3 = everything on plus the in-situ analysis nodes.
void BM_GraphPruning(benchmark::State& state) {
  const WorldState& start = bed(6000, 5, 10000, BedKind::Brick);  // the bed of the published pruning table
  World w = start.world;
  GraphOptions o;
  o.threads = 1;
  const int variant = static_cast<int>(state.range(0));
  if (variant == 1) w.params.cohesion_force = 0;
  if (variant == 2) w.params.mu = 0;
  o.analysis = variant == 3;
  GraphStepper stepper(w, o, start.contacts);
  state.counters["nodes"] = double(stepper.nodeNames().size());
  timeSteps(state, w, stepper, [&] { return stepper.memoryBytes(); });
}

void graphArgs(benchmark::internal::Benchmark* b) {
  b->ArgNames({"n", "d", "Bo", "threads", "bed"});  // bed 0: deposited, 1: brick lattice
  const int max_threads = static_cast<int>(std::thread::hardware_concurrency());
  for (int n : {1500, 6000, 24000})
    for (int d : {2, 5, 10})
      for (int bo : {0, 10000})
        for (int t = 1; t <= max_threads; t *= 2) b->Args({n, d, bo, t, 0});
  for (int d : {2, 5, 10}) b->Args({6000, d, 0, 1, 1});
}

}  // namespace

BENCHMARK(BM_GraphStep)->Apply(graphArgs)->Unit(benchmark::kMillisecond)->MinTime(1.0)->UseRealTime();
BENCHMARK(BM_GraphPruning)->ArgName("variant")->DenseRange(0, 3)->Unit(benchmark::kMillisecond)->MinTime(1.0)->UseRealTime();
BENCHMARK(BM_SerialStep)
    ->ArgNames({"n", "d", "Bo", "bed"})
    ->Args({6000, 5, 0, 0})
    ->Args({6000, 5, 10000, 0})
    ->Unit(benchmark::kMillisecond)
    ->MinTime(1.0);

BENCHMARK_MAIN();
