#pragma once
// `rods bench`: the step's speed on a standard settled bed at a list of thread counts, for a
// person who wants to know what a new workstation does (particle-steps per second, speed-up and
// parallel efficiency), with the machine's load beside it since a busy machine gives numbers that
// mean little, and the round trip of a cache line between two cores, which decides what several
// threads gain.
#include <string>
#include <vector>

#include "settled_bed.hpp"

namespace rods {

struct ScalingBenchOptions {
  int count = 6000;
  double aspect_ratio = 5.0;
  double bond_number = 0.0;
  BedKind bed = BedKind::Deposited;
  std::vector<int> threads;  // empty: 1, 2, 4, ... up to the cores, and the cores
  double seconds = 2.0;      // timed per thread count and round (after a short warm-up)
  int rounds = 1;            // each round times every thread count in turn; the median round is kept
  std::string cache_dir;     // settled beds; empty: defaultBedCache()
  bool progress = true;      // a line per thread count on stderr, and one while a bed is built
};

struct ScalingPoint {
  int threads = 1;
  std::uint64_t steps = 0;  // of the median round (the lower one of an even count)
  double seconds = 0;
  double particle_steps_per_s = 0;
  double speedup = 1, efficiency = 1;  // against the first point
  std::vector<double> round_rates;    // particle-steps/s of every round, in their order
};

struct ScalingResult {
  int rods = 0;
  double aspect_ratio = 0, bond_number = 0;
  BedKind bed = BedKind::Deposited;
  int cores = 0;
  double load_average = -1;  // 1-minute load average before the run (-1: unknown)
  // A cache line's round trip between the first two allowed CPUs before and after the run, in ns
  // (core_round_trip.hpp; -1: one CPU, or could not pin): on a VM it can change while it runs.
  int round_trip_cpus[2] = {-1, -1};
  double round_trip_ns_before = -1, round_trip_ns_after = -1;
  std::string bed_file;
  bool bed_built = false;
  std::vector<ScalingPoint> points;
};

// $RODS_BED_CACHE, else $XDG_CACHE_HOME/rods/beds, else ~/.cache/rods/beds.
std::string defaultBedCache();
// The thread counts tried by default on a machine with this many cores.
std::vector<int> defaultThreadCounts(int cores);
// The load average at or above which a warning is given: another process is using a core.
inline constexpr double kBusyLoad = 0.5;

ScalingResult runScalingBench(const ScalingBenchOptions& o);
std::string scalingTable(const ScalingResult& r);  // the printed table
std::string scalingJson(const ScalingResult& r);

}  // namespace rods
