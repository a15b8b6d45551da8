// Round trip of one cache line between two cores: thread A writes a counter, thread B, pinned to
// another core, answers by writing it again, and so on. Each round trip moves the line twice, so
// it is the price of the handovers a parallel step makes at its joins and band edges. A VM's
// vCPUs can sit close (one core complex) or far apart, and its placement can change while it
// runs: bench/README.md quotes this figure beside each two-thread measurement.
// Usage: core_latency [CPU_A CPU_B] [ROUNDS]  (default CPUs 0 and 1, 200000 rounds)
#include <pthread.h>
#include <sched.h>

#include <atomic>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <thread>

namespace {

bool pinTo(int cpu) {
  cpu_set_t set;
  CPU_ZERO(&set);
  CPU_SET(cpu, &set);
  return pthread_setaffinity_np(pthread_self(), sizeof set, &set) == 0;
}

alignas(64) std::atomic<long> counter{0};

}  // namespace

int main(int argc, char** argv) {
  if (argc != 1 && argc != 3 && argc != 4) {
    std::fprintf(stderr, "usage: core_latency [CPU_A CPU_B] [ROUNDS]\n");
    return 2;
  }
  const int cpu_a = argc >= 3 ? std::atoi(argv[1]) : 0;
  const int cpu_b = argc >= 3 ? std::atoi(argv[2]) : 1;
  const long rounds = argc == 4 ? std::atol(argv[3]) : 200000;
  if (cpu_a < 0 || cpu_b < 0 || cpu_a == cpu_b || rounds < 1) {
    std::fprintf(stderr, "core_latency: need two different CPUs >= 0 and ROUNDS >= 1\n");
    return 2;
  }
  bool pinned_b = false;
  std::thread answer([&] {
    pinned_b = pinTo(cpu_b);
    for (long r = 0; r < rounds; ++r) {
      while (counter.load(std::memory_order_acquire) != 2 * r + 1) {
      }
      counter.store(2 * r + 2, std::memory_order_release);
    }
  });
  const bool pinned_a = pinTo(cpu_a);
  const auto t0 = std::chrono::steady_clock::now();
  for (long r = 0; r < rounds; ++r) {
    counter.store(2 * r + 1, std::memory_order_release);
    while (counter.load(std::memory_order_acquire) != 2 * r + 2) {
    }
  }
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  answer.join();
  if (!pinned_a || !pinned_b) {
    std::fprintf(stderr, "core_latency: could not pin to CPUs %d and %d\n", cpu_a, cpu_b);
    return 1;
  }
  std::printf("cpus %d %d: round trip %.1f ns (%ld rounds)\n", cpu_a, cpu_b, 1e9 * seconds / rounds, rounds);
  return 0;
}
