#include "core_round_trip.hpp"

#include <pthread.h>
#include <sched.h>

#include <atomic>
#include <chrono>
#include <stdexcept>
#include <thread>
#include <utility>

namespace rods {

namespace {

bool pinTo(int cpu) {
  cpu_set_t set;
  CPU_ZERO(&set);
  CPU_SET(cpu, &set);
  return pthread_setaffinity_np(pthread_self(), sizeof set, &set) == 0;
}

}  // namespace

std::optional<std::pair<int, int>> twoAllowedCpus() {
  cpu_set_t set;
  CPU_ZERO(&set);
  if (sched_getaffinity(0, sizeof set, &set) != 0) return std::nullopt;
  int found[2], count = 0;
  for (int cpu = 0; cpu < CPU_SETSIZE && count < 2; ++cpu)
    if (CPU_ISSET(cpu, &set)) found[count++] = cpu;
  if (count < 2) return std::nullopt;
  return std::make_pair(found[0], found[1]);
}

std::optional<double> cacheLineRoundTripNs(int cpu_a, int cpu_b, long rounds, double max_seconds) {
  if (cpu_a < 0 || cpu_b < 0 || cpu_a == cpu_b || rounds < 1 || !(max_seconds > 0))
    throw std::invalid_argument(
        "cache-line round trip: need two different CPUs >= 0, rounds >= 1 and max_seconds > 0");
  // Its own line, so that nothing else shares it.
  struct alignas(64) Line {
    std::atomic<long> counter{0};
  };
  Line line;
  std::atomic<bool> answer_pinned{false}, give_up{false};
  std::thread answer([&] {
    if (!pinTo(cpu_b)) {
      give_up.store(true);
      return;
    }
    answer_pinned.store(true);
    for (long r = 0; r < rounds; ++r) {
      while (line.counter.load(std::memory_order_acquire) != 2 * r + 1)
        if (give_up.load(std::memory_order_relaxed)) return;
      line.counter.store(2 * r + 2, std::memory_order_release);
    }
  });
  // The calling thread moves to cpu_a for the measurement and back to its old CPUs after.
  cpu_set_t old;
  const bool had_old = pthread_getaffinity_np(pthread_self(), sizeof old, &old) == 0;
  const bool pinned = pinTo(cpu_a);
  while (pinned && !answer_pinned.load() && !give_up.load()) std::this_thread::yield();
  std::optional<double> result;
  if (pinned && answer_pinned.load()) {
    const auto t0 = std::chrono::steady_clock::now();
    auto elapsed = [&] { return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(); };
    long done = 0;
    for (; done < rounds; ++done) {
      if (done % 1024 == 1023 && elapsed() > max_seconds) break;
      line.counter.store(2 * done + 1, std::memory_order_release);
      while (line.counter.load(std::memory_order_acquire) != 2 * done + 2) {
      }
    }
    result = 1e9 * elapsed() / double(done);
    if (done < rounds) give_up.store(true);  // the answering thread waits for an exchange no more
  } else {
    give_up.store(true);
  }
  answer.join();
  if (had_old) pthread_setaffinity_np(pthread_self(), sizeof old, &old);
  return result;
}

}  // namespace rods
