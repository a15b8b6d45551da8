#include "scaling_bench.hpp"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <sstream>
#include <stdexcept>
#include <thread>

#include "core_round_trip.hpp"
#include "graph_stepper.hpp"
#include "settled_bed.hpp"

namespace rods {

std::string defaultBedCache() {
  if (const char* e = std::getenv("RODS_BED_CACHE"); e && *e) return e;
  if (const char* x = std::getenv("XDG_CACHE_HOME"); x && *x) return std::string(x) + "/rods/beds";
  if (const char* h = std::getenv("HOME"); h && *h) return std::string(h) + "/.cache/rods/beds";
  return "rods-beds";
}

std::vector<int> defaultThreadCounts(int cores) {
  std::vector<int> t;
  for (int k = 1; k <= cores; k *= 2) t.push_back(k);
  if (cores > 0 && t.back() != cores) t.push_back(cores);
  return t;
}

namespace {

// Exchanges per round-trip measurement: some 10-50 ms.
constexpr long kRoundTrips = 100000;

using Clock = std::chrono::steady_clock;

// The options rods bench also checks on its command line, for callers of the library.
void checkOptions(const ScalingBenchOptions& o) {
  if (o.count < 1) throw std::invalid_argument("--n must be at least 1 rod, not " + std::to_string(o.count));
  if (!(o.aspect_ratio >= 1.0 && o.aspect_ratio <= 50.0))
    throw std::invalid_argument("--d must be between 1 and 50, not " + std::to_string(o.aspect_ratio));
  if (!(o.bond_number >= 0.0)) throw std::invalid_argument("--bo must be >= 0");
  if (!(o.seconds > 0.0 && o.seconds <= 3600.0)) throw std::invalid_argument("--seconds must be in (0, 3600]");
  if (o.rounds < 1 || o.rounds > 100)
    throw std::invalid_argument("--rounds must be 1..100, not " + std::to_string(o.rounds));
}

// The thread counts asked for, else the default list for this many cores.
std::vector<int> threadCounts(const ScalingBenchOptions& o, int cores) {
  std::vector<int> threads = o.threads.empty() ? defaultThreadCounts(std::max(1, cores)) : o.threads;
  for (int t : threads)
    if (t < 1 || t > 4096) throw std::invalid_argument("--threads: each count must be 1..4096, not " + std::to_string(t));
  return threads;
}

// The settled bed, from the cache or built into it (a minute or more for a large one, hence the
// line first); records its file, whether it was built and its rods in `r`.
WorldState loadBed(const ScalingBenchOptions& o, ScalingResult& r) {
  const std::string cache = o.cache_dir.empty() ? defaultBedCache() : o.cache_dir;
  r.bed_file = settledBedFile(o.count, o.aspect_ratio, o.bond_number, cache, 0.5, o.bed);
  if (o.progress) {
    std::fprintf(stderr, "rods bench: the settled %s bed of %d rods (d = %g, Bo = %g): %s\n", bedKindName(o.bed), o.count, o.aspect_ratio,
                 o.bond_number, r.bed_file.c_str());
    std::fflush(stderr);
  }
  WorldState bed = settledBed(o.count, o.aspect_ratio, o.bond_number, cache, 0.5, &r.bed_built, o.bed);
  r.rods = bed.world.particles.mobileCount();
  return bed;
}

// Steps a copy of the bed on `threads` threads for at least `seconds` and 10 steps, after a
// warm-up that sizes the buffers and starts the threads; speed-up and efficiency still to come.
ScalingPoint timeSteps(const WorldState& bed, int threads, double seconds, int rods) {
  World w = bed.world;
  GraphOptions go;
  go.threads = threads;
  go.forces_on_request = true;  // as a deposition steps: forces kept only for its output steps
  GraphStepper stepper(w, go, bed.contacts);
  stepper.run(20);
  ScalingPoint p;
  p.threads = threads;
  const auto t0 = Clock::now();
  double elapsed = 0;
  while (elapsed < seconds || p.steps < 10) {
    stepper.run(10);
    p.steps += 10;
    elapsed = std::chrono::duration<double>(Clock::now() - t0).count();
  }
  p.seconds = elapsed;
  p.particle_steps_per_s = double(p.steps) * rods / elapsed;
  return p;
}

// Speed-up and efficiency against the first point (itself when there is none yet).
void compareWithFirst(ScalingPoint& p, const std::vector<ScalingPoint>& earlier) {
  const double base = earlier.empty() ? p.particle_steps_per_s : earlier.front().particle_steps_per_s;
  const int base_threads = earlier.empty() ? p.threads : earlier.front().threads;
  p.speedup = p.particle_steps_per_s / base;
  p.efficiency = p.speedup * base_threads / p.threads;
}

void printPoint(const ScalingPoint& p, int round, int rounds) {
  char of[48] = "";
  if (rounds > 1) std::snprintf(of, sizeof of, " (round %d of %d)", round + 1, rounds);
  std::fprintf(stderr, "rods bench: %d thread%s%s: %.3g M particle-steps/s (%llu steps in %.2f s)\n", p.threads,
               p.threads == 1 ? "" : "s", of, p.particle_steps_per_s / 1e6, static_cast<unsigned long long>(p.steps),
               p.seconds);
  std::fflush(stderr);
}

// The round of median speed among `timed` (the lower median of an even count), with every
// round's speed in round_rates.
ScalingPoint medianRound(const std::vector<ScalingPoint>& timed) {
  std::vector<ScalingPoint> sorted = timed;
  std::sort(sorted.begin(), sorted.end(), [](const ScalingPoint& a, const ScalingPoint& b) {
    return a.particle_steps_per_s < b.particle_steps_per_s;
  });
  ScalingPoint p = sorted[(sorted.size() - 1) / 2];
  p.round_rates.clear();
  for (const ScalingPoint& t : timed) p.round_rates.push_back(t.particle_steps_per_s);
  return p;
}

}  // namespace

ScalingResult runScalingBench(const ScalingBenchOptions& o) {
  checkOptions(o);
  ScalingResult r;
  r.cores = static_cast<int>(std::thread::hardware_concurrency());
  const std::vector<int> threads = threadCounts(o, r.cores);
  // The load before the run: a busy machine makes the numbers mean little (scalingTable warns).
  double load[1];
  if (getloadavg(load, 1) == 1) r.load_average = load[0];
  const auto cpus = twoAllowedCpus();
  auto roundTrip = [&] { return cpus ? cacheLineRoundTripNs(cpus->first, cpus->second, kRoundTrips).value_or(-1) : -1; };
  if (cpus) {
    r.round_trip_cpus[0] = cpus->first;
    r.round_trip_cpus[1] = cpus->second;
  }
  r.round_trip_ns_before = roundTrip();
  r.aspect_ratio = o.aspect_ratio;
  r.bond_number = o.bond_number;
  r.bed = o.bed;
  const WorldState bed = loadBed(o, r);
  // Rounds interleave the thread counts, so that a drift of the machine's speed reaches all alike.
  std::vector<std::vector<ScalingPoint>> timed(threads.size());
  for (int round = 0; round < o.rounds; ++round)
    for (std::size_t k = 0; k < threads.size(); ++k) {
      timed[k].push_back(timeSteps(bed, threads[k], o.seconds, r.rods));
      if (o.progress) printPoint(timed[k].back(), round, o.rounds);
    }
  for (const std::vector<ScalingPoint>& rounds : timed) {
    ScalingPoint p = medianRound(rounds);
    compareWithFirst(p, r.points);
    r.points.push_back(p);
  }
  r.round_trip_ns_after = roundTrip();
  return r;
}

std::string scalingTable(const ScalingResult& r) {
  std::ostringstream s;
  char line[256];
  std::snprintf(line, sizeof line, "settled %s bed: %d rods, d = %g, Bo = %g (%s%s)\n", bedKindName(r.bed), r.rods,
                r.aspect_ratio, r.bond_number, r.bed_file.c_str(), r.bed_built ? ", built now" : "");
  s << line;
  std::snprintf(line, sizeof line, "machine: %d cores, load average %.2f before the run\n", r.cores, r.load_average);
  s << line;
  if (r.round_trip_ns_before > 0 && r.round_trip_ns_after > 0) {
    std::snprintf(line, sizeof line,
                  "a cache line's round trip between CPUs %d and %d: %.0f ns before, %.0f ns after (the price of "
                  "each handover between threads; see the README)\n",
                  r.round_trip_cpus[0], r.round_trip_cpus[1], r.round_trip_ns_before, r.round_trip_ns_after);
    s << line;
  }
  if (r.load_average >= kBusyLoad) {
    std::snprintf(line, sizeof line,
                  "warning: the machine is busy (load average %.2f): other work shares the cores, so these numbers "
                  "are low and the speed-ups are not trustworthy\n",
                  r.load_average);
    s << line;
  }
  const std::size_t rounds = r.points.empty() ? 1 : r.points.front().round_rates.size();
  s << "threads  ms/step  M particle-steps/s  speed-up  efficiency";
  if (rounds > 1) s << "  rounds: min - max";
  s << "\n";
  for (const ScalingPoint& p : r.points) {
    std::snprintf(line, sizeof line, "%7d  %7.3f  %18.3f  %8.2f  %9.0f %%", p.threads,
                  1e3 * p.seconds / double(p.steps), p.particle_steps_per_s / 1e6, p.speedup, 100 * p.efficiency);
    s << line;
    if (rounds > 1) {
      const auto [lo, hi] = std::minmax_element(p.round_rates.begin(), p.round_rates.end());
      std::snprintf(line, sizeof line, "  %8.3f - %.3f", *lo / 1e6, *hi / 1e6);
      s << line;
    }
    s << "\n";
  }
  if (rounds > 1) {
    std::snprintf(line, sizeof line, "(medians of %zu rounds; each round timed every thread count in turn)\n", rounds);
    s << line;
  }
  return s.str();
}

std::string scalingJson(const ScalingResult& r) {
  std::ostringstream s;
  s.precision(10);
  s << "{\n  \"bed\": \"" << bedKindName(r.bed) << "\",\n  \"rods\": " << r.rods << ",\n  \"aspect_ratio\": " << r.aspect_ratio << ",\n  \"bond_number\": "
    << r.bond_number << ",\n  \"cores\": " << r.cores << ",\n  \"load_average\": " << r.load_average
    << ",\n  \"busy\": " << (r.load_average >= kBusyLoad ? "true" : "false");
  s << ",\n  \"round_trip_ns\": ";
  if (r.round_trip_ns_before > 0 && r.round_trip_ns_after > 0)
    s << "{\"cpus\": [" << r.round_trip_cpus[0] << ", " << r.round_trip_cpus[1] << "], \"before\": " << r.round_trip_ns_before
      << ", \"after\": " << r.round_trip_ns_after << "}";
  else
    s << "null";
  s << ",\n  \"points\": [";
  for (std::size_t k = 0; k < r.points.size(); ++k) {
    const ScalingPoint& p = r.points[k];
    s << (k ? "," : "") << "\n    {\"threads\": " << p.threads << ", \"steps\": " << p.steps << ", \"seconds\": " << p.seconds
      << ", \"particle_steps_per_s\": " << p.particle_steps_per_s << ", \"speedup\": " << p.speedup
      << ", \"efficiency\": " << p.efficiency << ", \"rounds\": [";
    for (std::size_t j = 0; j < p.round_rates.size(); ++j) s << (j ? ", " : "") << p.round_rates[j];
    s << "]}";
  }
  s << "\n  ]\n}\n";
  return s.str();
}

}  // namespace rods
