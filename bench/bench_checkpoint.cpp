// Checkpoint cost: write (sync of the contact list + HDF5 file + fsync + rename) and read (with
// checksum verification) of settled beds of 6000 and 100000 rods (d = 5, Bo = 1e4), file size,
// and the overhead at the default interval (checkpoint.every_minutes = 10).
#include <benchmark/benchmark.h>

#include <filesystem>
#include <utility>

#include "bed_cache.hpp"
#include "graph_stepper.hpp"
#include "checkpoint.hpp"
#include "graph_stepper.hpp"
#include "packed_bed.hpp"
#include "random.hpp"

namespace {

using namespace rods;

constexpr double kDefaultIntervalSeconds = 600.0;

// The 6000-rod bed is the cached settled one; 100000 rods would take minutes to settle, so that
// one is a brick lattice run for 200 steps (its rows rest on each other: 2-3 contacts per rod).
WorldState bed(int n) {
  if (n <= 24000) return bench::settledBed(n, 5.0, 1e4, 0.5, BedKind::Brick);
  PackedBedSpec spec;
  spec.count = n;
  spec.aspect_ratio = 5.0;
  spec.bond_number = 1e4;
  WorldState s{makePackedBed(spec), {}};
  GraphStepper stepper(s.world);
  stepper.run(200);
  s.contacts = stepper.contacts();
  return s;
}

// Emptied first: a newer checkpoint left by another benchmark would make keep = 1 delete ours.
std::string scratchDir() {
  const auto p = std::filesystem::temp_directory_path() / "rods-bench-checkpoint";
  std::filesystem::remove_all(p);
  std::filesystem::create_directories(p);
  return p.string();
}

RunProgress progressFor(const World& w) {
  RunProgress pr;
  pr.run_id = "bench";
  pr.feeder_random = Random(1).state();
  pr.feeder_inserted = w.particles.mobileCount();
  return pr;
}

void BM_CheckpointWrite(benchmark::State& state) {
  WorldState start = bed(static_cast<int>(state.range(0)));
  World& w = start.world;
  GraphStepper stepper(w, {}, std::move(start.contacts));
  stepper.step();
  CheckpointFolder folder(scratchDir());
  const RunProgress pr = progressFor(w);
  std::string path;
  for (auto _ : state) path = folder.write(w, stepper.contacts(), pr, "[scene]", 1);
  const double bytes = double(std::filesystem::file_size(path));
  state.counters["file_MB"] = bytes / 1e6;
  state.counters["bytes_per_rod"] = bytes / w.particles.mobileCount();
  state.counters["contacts_per_rod"] = double(stepper.contacts().size()) / w.particles.mobileCount();
  state.counters["write_MB_per_s"] = benchmark::Counter(bytes / 1e6, benchmark::Counter::kIsIterationInvariantRate);
  // 100 * (seconds per write) / interval: an inverted rate gives seconds per iteration / value.
  state.counters["overhead_percent_at_10min"] =
      benchmark::Counter(kDefaultIntervalSeconds / 100.0, benchmark::Counter::kIsIterationInvariantRate |
                                                              benchmark::Counter::kInvert);
}

void BM_CheckpointRead(benchmark::State& state) {
  const WorldState s = bed(static_cast<int>(state.range(0)));
  const std::string path = scratchDir() + "/read.h5";
  writeCheckpoint(path, s.world, s.contacts, progressFor(s.world), "[scene]");
  for (auto _ : state) benchmark::DoNotOptimize(readCheckpoint(path));
  state.counters["read_MB_per_s"] = benchmark::Counter(double(std::filesystem::file_size(path)) / 1e6,
                                                       benchmark::Counter::kIsIterationInvariantRate);
}

}  // namespace

BENCHMARK(BM_CheckpointWrite)->ArgName("n")->Arg(6000)->Arg(100000)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_CheckpointRead)->ArgName("n")->Arg(6000)->Arg(100000)->Unit(benchmark::kMillisecond)->UseRealTime();

BENCHMARK_MAIN();
