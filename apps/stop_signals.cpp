#include "stop_signals.hpp"

#include <signal.h>

#include <atomic>

namespace rods {

namespace {
std::atomic<int> received_signal{0};
std::atomic<int> live_scopes{0};
struct sigaction old_int {}, old_term {};
extern "C" void onStopSignal(int sig) { received_signal.store(sig, std::memory_order_relaxed); }
}  // namespace

StopSignals::StopSignals() {
  if (live_scopes.fetch_add(1) > 0) return;  // nested: the outer scope's handlers stay
  received_signal.store(0);
  struct sigaction sa {};
  sa.sa_handler = onStopSignal;
  sigemptyset(&sa.sa_mask);
  sa.sa_flags = SA_RESETHAND;
  sigaction(SIGINT, &sa, &old_int);
  sigaction(SIGTERM, &sa, &old_term);
}

StopSignals::~StopSignals() {
  if (live_scopes.fetch_sub(1) > 1) return;
  sigaction(SIGINT, &old_int, nullptr);
  sigaction(SIGTERM, &old_term, nullptr);
}

int StopSignals::received() const { return received_signal.load(std::memory_order_relaxed); }

int stopRequested() { return live_scopes.load() > 0 ? received_signal.load(std::memory_order_relaxed) : 0; }

}  // namespace rods
