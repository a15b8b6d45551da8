#pragma once
// `rods campaign FILE --status`: what each run of a campaign is doing (done, running, waiting,
// stopped, failed, not started), from its folder (status.toml and checkpoints; the run file
// only when no process has it open, since HDF5's lock keeps a live run.h5 closed to readers) and,
// where Slurm's commands are present, from squeue and sacct for the jobs in OUT/slurm/jobs.txt.
#include <optional>
#include <string>

#include "campaign.hpp"
#include "run_status.hpp"

namespace rods {

enum class RunVerdict { Done, Running, Waiting, Stopped, Failed, NotStarted };
const char* toString(RunVerdict p);

// What is known of one run.
struct RunEvidence {
  RunState disk = RunState::New;      // from its folder (read only when it is not running)
  std::optional<RunStatus> status;    // its status.toml
  std::string job;                    // its Slurm task ("ARRAYJOB_INDEX") if known
  std::string queue_state;            // squeue's state of that task ("PENDING", ...; "": not queued)
  std::string queue_reason;           // squeue's reason ("BeginTime", "Dependency", ...)
  bool queue_known = false;           // squeue answered
  std::string accounting_state;       // sacct's final state of the task, if it has one
  std::optional<bool> process_alive;  // status.toml's pid, when it is on this host
};

struct RunJudgement {
  RunVerdict progress;
  std::string detail;
};

// The verdict for one run; the evidence is gathered by printCampaignStatus.
RunJudgement judgeRun(const RunEvidence& e);

// Prints a line per run and the totals; returns 0 (1 when the campaign file is unreadable: a
// ConfigError is thrown).
int printCampaignStatus(const std::string& campaign_toml);

}  // namespace rods
