#pragma once
// The round trip of one cache line between two cores: one thread writes a counter, another,
// pinned to the other core, answers by writing it again. Every join of a parallel step and every
// band edge hands lines over like this, so the figure tells what two threads can gain on a
// machine: on the Zen 5 VM of bench/README.md, whose vCPUs the host placed now near (105-122 ns)
// and now far apart (342-420 ns), the two-thread step ran 1.95x and 1.75x as fast as one thread.
#include <optional>
#include <utility>

namespace rods {

// The first two CPUs this process may run on, if it may run on two.
std::optional<std::pair<int, int>> twoAllowedCpus();

// Mean round trip in nanoseconds over `rounds` exchanges between threads pinned to cpu_a and
// cpu_b, or over those done within max_seconds (on a busy core each exchange can wait for a time
// slice); empty when a thread cannot be pinned (a restricted cpuset).
std::optional<double> cacheLineRoundTripNs(int cpu_a, int cpu_b, long rounds, double max_seconds = 0.2);

}  // namespace rods
