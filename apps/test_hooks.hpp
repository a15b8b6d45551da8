#pragma once
// The hooks that the command-line tests (tests/check_resume.py, check_data_safety.py,
// check_slurm.py) set through the environment. They drive the real rods binary (a campaign
// starts it again in child processes), so a variable is their only way in; everything else
// injects hooks directly (io/checkpoint.hpp, CheckpointHooks). Production runs never set these:
//   RODS_CHECKPOINT_STALL_SECONDS=S  hold each checkpoint file open, half-written, for S seconds
//                                    (so that a kill lands mid-write)
//   RODS_RUN_FILE_STALL_SECONDS=S    hold each run file flush for S seconds after its data are
//                                    written and before HDF5 writes its index of them, saying
//                                    "rods: test hook: run file flush held" on stderr first
#include <functional>

#include "checkpoint.hpp"

namespace rods {

CheckpointHooks checkpointHooksFromEnvironment();
std::function<void()> runFileFlushHookFromEnvironment();

}  // namespace rods
