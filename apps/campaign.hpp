#pragma once
// `rods campaign CAMPAIGN.toml`: a grid of depositions (aspect ratio d x Bond number Bo x seed),
// each run a child `rods` process in OUT/d<d>_bo<Bo>_seed<s>/, several at once. A run with a
// finished run file is skipped, one with checkpoints is resumed, and every finished run is
// analysed (`rods analyze`); then OUT/summary.csv, OUT/summary.md and the figures are written.
// Running the same command again after an interruption carries on where it stopped.
#include <cstdint>
#include <string>
#include <vector>

#include "campaign_spec.hpp"

namespace rods {

// What a run folder holds now, hence what the campaign does with it.
enum class RunState {
  New,       // nothing usable: deposit from scratch
  Resume,    // checkpoints but no finished run file: `rods resume`
  Analyze,   // finished, not analysed yet
  Done,      // finished and analysed: skipped
};
const char* toString(RunState s);

struct PlannedRun {
  std::string name;  // d<d>_bo<Bo>_seed<s>
  std::string dir;   // OUT/name
  double aspect_ratio = 0, bond_number = 0;
  std::int64_t seed = 0;
  RunState state = RunState::New;
  std::vector<std::string> simulate;  // argv of deposit or resume (empty: finished already)
  std::vector<std::string> analyze;   // argv of `rods analyze RUN.h5`
};

// The runs in grid order (d, then Bo, then seed), with their state read from disk. With
// `reanalyze`, finished and analysed runs are analysed again (after an upgrade of the analysis):
// from their stored averaged packing (`--average stored`) where they have one, else as new.
std::vector<PlannedRun> planCampaign(const CampaignSpec& c, const std::string& rods_executable, bool reanalyze = false);

// The runs' names in plan order, and the plan of one run by name (a ConfigError listing the
// campaign's runs when it has none of that name); only that run's folder is read.
std::vector<std::string> runNames(const CampaignSpec& c);
PlannedRun planOneRun(const CampaignSpec& c, const std::string& name, const std::string& rods_executable);

struct CampaignOptions {
  bool quiet = false;    // no per-run progress lines (the final report is still printed)
  bool dry_run = false;  // print the plan only
  bool reanalyze = false;  // analyse finished runs again (planCampaign)
};

// Runs the campaign; returns the process exit code: 0 when every run finished and was analysed
// (and the figures were made), 1 when a run, its analysis or the figures failed (the others
// still ran), 128 + signal when interrupted (the children are checkpointed). Throws ConfigError
// for a bad campaign file.
int runCampaign(const std::string& campaign_toml, const std::string& rods_executable, const CampaignOptions& o);

// `rods campaign FILE --run NAME`, what a Slurm task runs: that run's deposit or resume, then its
// analysis, in the foreground, recording each step in the run's status.toml. Its children share
// its process group and get no forwarded signal (a signal to the group reaches each once).
// Returns 0 when the run is finished and analysed, 128 + signal when stopped with a checkpoint,
// else the failed step's exit code.
int runCampaignRun(const std::string& campaign_toml, const std::string& run_name, const std::string& rods_executable);

// `rods campaign FILE --summary`, the job after a Slurm array: summary.csv, summary.md and the
// figures of the analysed runs, and a line for each run that did not finish (then exit 1).
int summarizeCampaign(const std::string& campaign_toml, const std::string& rods_executable);

}  // namespace rods
