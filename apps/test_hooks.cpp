#include "test_hooks.hpp"

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <thread>

namespace rods {

CheckpointHooks checkpointHooksFromEnvironment() {
  CheckpointHooks hooks;
  if (const char* stall = std::getenv("RODS_CHECKPOINT_STALL_SECONDS")) {
    const double seconds = std::atof(stall);
    hooks.before_close = [seconds] { std::this_thread::sleep_for(std::chrono::duration<double>(seconds)); };
  }
  return hooks;
}

std::function<void()> runFileFlushHookFromEnvironment() {
  const char* stall = std::getenv("RODS_RUN_FILE_STALL_SECONDS");
  if (!stall) return {};
  const double seconds = std::atof(stall);
  return [seconds] {
    std::fputs("rods: test hook: run file flush held\n", stderr);
    std::fflush(stderr);
    std::this_thread::sleep_for(std::chrono::duration<double>(seconds));
  };
}

}  // namespace rods
