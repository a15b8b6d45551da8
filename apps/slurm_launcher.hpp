#pragma once
// `rods campaign FILE --scheduler slurm`: the campaign as Slurm batch scripts in OUT/slurm/.
//   array.sh    a job array, one task per run still to do; the task index is the run's place in
//               the grid (d, then Bo, then seed), and each task runs `rods campaign FILE --run
//               NAME` (the same deposit or resume, then analyze, as the local campaign runs)
//   summary.sh  summary and figures (`rods campaign FILE --summary`), which lists the runs that
//               did not finish; submitted after the array with --dependency=afterany
//   submit.sh   submits both and appends their job ids to jobs.txt (read by --status)
// Near its time limit a task gets USR1 in its batch shell (--signal=B:USR1@SECONDS), which
// passes a TERM to rods (a checkpointed stop) and requeues the task; Slurm's --requeue covers
// preemption and node failure. A requeued task resumes from the run's newest checkpoint.
#include <string>
#include <vector>

#include "campaign.hpp"

namespace rods {

struct SlurmOptions {
  int signal_seconds = 300;                 // the checkpoint signal comes this long before the time limit
  std::vector<std::string> sbatch_options;  // extra sbatch options for both jobs ("--time=12:00:00")
};

struct SlurmScripts {
  std::string folder;  // OUT/slurm (absolute)
  std::string array_path, summary_path, submit_path, jobs_path;
  std::string array_text, summary_text, submit_text;
  std::vector<std::size_t> tasks;  // indices into the plan of the runs in the array
};

// The scripts' text for `plan` (runs that are done are left out of the array). `rods`,
// `campaign_file` and `work_dir` (where the campaign's relative paths start) are absolute.
// Throws ConfigError for an sbatch option that is malformed or one the launcher sets itself.
SlurmScripts slurmScripts(const CampaignSpec& c, const std::vector<PlannedRun>& plan, const std::string& rods,
                          const std::string& campaign_file, const std::string& work_dir, const SlurmOptions& o);

// Slurm's --array list of indices in increasing order: {0,1,2,5,7,8} -> "0-2,5,7-8".
std::string arrayRange(const std::vector<std::size_t>& indices);

// One word for a POSIX shell: abc stays abc, a b becomes 'a b', it's becomes 'it'\''s'.
std::string shellQuote(const std::string& word);

// Writes the scripts of the campaign in OUT/slurm/ and, with `submit`, runs submit.sh (sbatch)
// and prints the job ids. Returns the exit code (sbatch's failure: 1).
int launchOnSlurm(const std::string& campaign_toml, const std::string& rods, const SlurmOptions& o, bool submit);

}  // namespace rods
