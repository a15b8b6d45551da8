// The round trip of a cache line between two pinned cores (apps/core_round_trip.hpp), the figure
// bench/README.md quotes beside each two-thread measurement: a VM's vCPUs can sit near or far
// apart, and the host can move them while it runs.
// Usage: core_latency [CPU_A CPU_B] [ROUNDS]  (default: the first two allowed CPUs, 200000 rounds)
#include <cstdio>
#include <cstdlib>

#include "core_round_trip.hpp"

int main(int argc, char** argv) {
  if (argc != 1 && argc != 3 && argc != 4) {
    std::fprintf(stderr, "usage: core_latency [CPU_A CPU_B] [ROUNDS]\n");
    return 2;
  }
  const auto allowed = rods::twoAllowedCpus();
  if (argc == 1 && !allowed) {
    std::fprintf(stderr, "core_latency: this process may run on one CPU only\n");
    return 1;
  }
  const int cpu_a = argc >= 3 ? std::atoi(argv[1]) : allowed->first;
  const int cpu_b = argc >= 3 ? std::atoi(argv[2]) : allowed->second;
  const long rounds = argc == 4 ? std::atol(argv[3]) : 200000;
  if (cpu_a < 0 || cpu_b < 0 || cpu_a == cpu_b || rounds < 1) {
    std::fprintf(stderr, "core_latency: need two different CPUs >= 0 and ROUNDS >= 1\n");
    return 2;
  }
  const auto ns = rods::cacheLineRoundTripNs(cpu_a, cpu_b, rounds);
  if (!ns) {
    std::fprintf(stderr, "core_latency: could not pin to CPUs %d and %d\n", cpu_a, cpu_b);
    return 1;
  }
  std::printf("cpus %d %d: round trip %.1f ns (at most %ld rounds, at most 0.2 s)\n", cpu_a, cpu_b, *ns, rounds);
  return 0;
}
