#include "test_hooks.hpp"

#include <chrono>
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

}  // namespace rods
