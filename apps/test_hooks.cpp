#include "test_hooks.hpp"

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <thread>

namespace rods {

namespace {
// A hook that sleeps for the seconds the environment variable `name` gives (saying `announce` on
// stderr first, when given), or none when it is not set.
std::function<void()> stallFromEnvironment(const char* name, const char* announce) {
  const char* stall = std::getenv(name);
  if (!stall) return {};
  const double seconds = std::atof(stall);
  return [seconds, announce] {
    if (announce) {
      std::fputs(announce, stderr);
      std::fflush(stderr);
    }
    std::this_thread::sleep_for(std::chrono::duration<double>(seconds));
  };
}
}  // namespace

CheckpointHooks checkpointHooksFromEnvironment() {
  CheckpointHooks hooks;
  hooks.before_close = stallFromEnvironment("RODS_CHECKPOINT_STALL_SECONDS", nullptr);
  return hooks;
}

std::function<void()> runFileFlushHookFromEnvironment() {
  return stallFromEnvironment("RODS_RUN_FILE_STALL_SECONDS", "rods: test hook: run file flush held\n");
}

}  // namespace rods
