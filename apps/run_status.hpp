#pragma once
// FOLDER/status.toml: what the campaign process in charge of a run did last (started a step,
// saw it end). `rods campaign FILE --status` reads it because a live run.h5 is closed to readers
// (HDF5's file lock), and because it says where and under which Slurm job the run is going on.
#include <optional>
#include <string>

namespace rods {

struct RunStatus {
  std::string state;      // "running", "stopped" (checkpointed), "failed", "simulated", "done"
  std::string step;       // "deposit", "resume" or "analyze": the step running or last run
  int exit_code = 0;      // of that step once it ended (128 + signal when stopped by one)
  std::string host;       // where it runs or ran
  long long pid = 0;      // of the process in charge (the campaign's, not the step's)
  std::string slurm_job;  // "ARRAYJOB_TASK" under Slurm, else empty
  std::string updated;    // local time of this record, "2025-01-31 12:00:00"
};

constexpr const char* kRunStatusFile = "status.toml";

// This host, this process, the Slurm task from the environment (SLURM_ARRAY_JOB_ID,
// SLURM_ARRAY_TASK_ID, else SLURM_JOB_ID) and the time now, with `state` and `step`.
RunStatus currentRunStatus(const std::string& state, const std::string& step, int exit_code = 0);

// Replaces FOLDER/status.toml atomically; a failure is reported on stderr, not thrown (the run
// itself matters more than its status line).
void writeRunStatus(const std::string& folder, const RunStatus& s);

// nullopt when the folder has none or it cannot be read.
std::optional<RunStatus> readRunStatus(const std::string& folder);

}  // namespace rods
