// What a deposition pays beyond the step (issue 15): a settled bed fed from above by the real
// feeder, stepped by the graph stepper, against the same bed stepped alone, in the same build and
// the same process. The feeding case starts 1000 rods behind its schedule (so every step at
// which the feeder tries makes insertion attempts, as in a real feed that the insertion band limits) after a warm-up that fills
// the band; the relaxing case stops the feed after that warm-up and lets the rods in flight land.
// Reports particle-steps per second (over the rods present at each step) and the feeder's share.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <utility>

#include "bed_cache.hpp"
#include "feeder.hpp"
#include "graph_stepper.hpp"

using namespace rods;

namespace {

enum Case { kSettled = 0, kFeeding = 1, kRelaxing = 2 };

// The top of the box's side walls (the walls are the particles before first_mobile).
double wallTop(const World& w) {
  const ParticleStore& p = w.particles;
  double top = 0;
  for (int i = 0; i < p.first_mobile; ++i) {
    const Shape& s = w.shapes[p.shape[i]];
    top = std::max(top, p.y[0][i] + (s.boundingRadius() - s.radius));
  }
  return top;
}

int warmupSteps() {
  const char* e = std::getenv("RODS_BENCH_DEPOSIT_WARMUP");
  return e ? std::atoi(e) : 4000;
}

void BM_Deposit(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  const double d = static_cast<double>(state.range(1));
  const bool fixed = state.range(2) == 1;
  const Case what = static_cast<Case>(state.range(3));
  WorldState start = bench::settledBed(n, d, 0.0, 0.5, BedKind::Brick);
  World& w = start.world;
  FeedSpec f;
  f.count = n + 100000;
  f.aspect_ratio = d;
  f.box_width = 20 * d;
  f.box_height = wallTop(w);
  f.mode = fixed ? FeedMode::FixedHeight : FeedMode::DropHeight;
  f.drop_height = 1.0;  // the shipped campaigns' protocol
  f.rate = 300.0;
  Feeder feeder(f, static_cast<std::uint32_t>(w.shapes.size() - 1));
  feeder.restore(n, feeder.randomState());  // the bed's rods count as inserted
  // 1000 rods behind the schedule (the steppers keep time as step * dt).
  w.step = static_cast<std::uint64_t>((n + 1000) / f.rate / w.params.dt);
  w.time = double(w.step) * w.params.dt;
  GraphOptions o;
  o.threads = 1;  // RODS_BENCH_THREADS: the same cases on more threads
  if (const char* t = std::getenv("RODS_BENCH_THREADS")) o.threads = std::atoi(t);
  if (const char* k = std::getenv("RODS_BENCH_SKIN")) o.skin = std::atof(k);
  GraphStepper stepper(w, o, std::move(start.contacts));
  const auto feedAndStep = [&] {
    if (feeder.feed(w, w.time) > 0) stepper.particlesChanged();
    stepper.step();
  };
  if (what != kSettled)
    for (int k = 0; k < warmupSteps(); ++k) feedAndStep();
  const int inserted_before = feeder.inserted();
  std::uint64_t particle_steps = 0;
  double feed_seconds = 0;
  for (auto _ : state) {
    if (what == kFeeding) {
      const auto t0 = std::chrono::steady_clock::now();
      const bool added = feeder.feed(w, w.time) > 0;
      feed_seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      if (added) stepper.particlesChanged();
    }
    stepper.step();
    particle_steps += w.particles.mobileCount();
  }
  state.counters["particle_steps_per_s"] = benchmark::Counter(double(particle_steps), benchmark::Counter::kIsRate);
  state.counters["rods"] = w.particles.mobileCount();
  state.counters["inserted"] = feeder.inserted() - inserted_before;
  state.counters["feed_time_per_step_us"] = benchmark::Counter(1e6 * feed_seconds, benchmark::Counter::kAvgIterations);
}

void depositArgs(benchmark::internal::Benchmark* b) {
  b->ArgNames({"n", "d", "fixed", "case"});
  for (int n : {1000, 6000})
    for (int d : {2, 5, 10}) {
      b->Args({n, d, 0, kSettled});
      for (int fixed : {0, 1})
        for (int c : {kFeeding, kRelaxing}) b->Args({n, d, fixed, c});
    }
}

}  // namespace

BENCHMARK(BM_Deposit)->Apply(depositArgs)->Unit(benchmark::kMillisecond)->UseRealTime();

BENCHMARK_MAIN();
