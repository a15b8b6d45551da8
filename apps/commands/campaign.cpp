// rods campaign: a grid of depositions run here (child processes) or on Slurm, its status, one
// run of it, or its summary.
#include <filesystem>

#include "campaign.hpp"
#include "campaign_status.hpp"
#include "command.hpp"
#include "scene_config.hpp"
#include "slurm_launcher.hpp"

namespace rods {

namespace {

class CampaignCommand final : public Command {
 public:
  CLI::App* add(CLI::App& app) override {
    cmd_ = app.add_subcommand("campaign", "a grid of depositions (d x Bo x seeds), resumable, then summary and figures");
    cmd_->add_option("file", path_, "campaign file (TOML)")->required();
    cmd_->add_flag("--dry-run", dry_, "print the runs and their commands only");
    cmd_->add_flag("--quiet", quiet_, "no per-run start/finish lines");
    cmd_->add_flag("--reanalyze", reanalyze_,
                   "analyse finished runs again (from their stored averaged packing where they have one)");
    cmd_->add_option("--scheduler", scheduler_,
                     "local: the runs as child processes here; slurm: a Slurm job array script per campaign "
                     "(OUT/slurm/), one task per run, checkpointing before its time limit and requeued")
        ->check(CLI::IsMember({"local", "slurm"}))
        ->capture_default_str();
    cmd_->add_flag("--submit", submit_, "with --scheduler slurm: submit the scripts (sbatch) and print the job ids");
    cmd_->add_option("--sbatch-option", slurm_.sbatch_options,
                     "with --scheduler slurm: an extra sbatch option for the jobs, written as "
                     "--sbatch-option=--time=12:00:00 (repeatable)");
    cmd_->add_option("--signal-before", slurm_.signal_seconds,
                     "with --scheduler slurm: seconds before a task's time limit at which it checkpoints and requeues")
        ->capture_default_str()
        ->check(CLI::Range(1, 65535));
    auto* status_flag = cmd_->add_flag("--status", status_,
                                       "print what each run is doing: done, running, waiting, stopped, failed, not started");
    auto* run_opt = cmd_->add_option("--run", run_,
                                     "run one run of the campaign in the foreground (deposit or resume, then analyze), "
                                     "as a Slurm task does");
    auto* summary_flag = cmd_->add_flag("--summary", summary_,
                                        "only the summary and figures of the runs analysed so far (the Slurm job after the array)");
    status_flag->excludes(run_opt)->excludes(summary_flag);
    run_opt->excludes(summary_flag);
    return cmd_;
  }

  int run() override {
    const std::string self = std::filesystem::canonical("/proc/self/exe").string();
    if (scheduler_ != "slurm")
      for (const char* o : {"--submit", "--sbatch-option", "--signal-before"})
        if (cmd_->count(o)) throw ConfigError(std::string(o) + ": only with --scheduler slurm");
    if (status_) return printCampaignStatus(path_);
    if (cmd_->count("--run")) return runCampaignRun(path_, run_, self);
    if (summary_) return summarizeCampaign(path_, self);
    if (scheduler_ == "slurm") {
      if (dry_ || reanalyze_)
        throw ConfigError("--scheduler slurm: --dry-run and --reanalyze are for the local campaign (without "
                          "--submit the scripts are only written, for you to read and submit)");
      return launchOnSlurm(path_, self, slurm_, submit_);
    }
    return runCampaign(path_, self, {quiet_, dry_, reanalyze_});
  }

 private:
  CLI::App* cmd_ = nullptr;
  std::string path_, scheduler_ = "local", run_;
  bool dry_ = false, quiet_ = false, reanalyze_ = false, submit_ = false, status_ = false, summary_ = false;
  SlurmOptions slurm_;
};

}  // namespace

std::unique_ptr<Command> campaignCommand() { return std::make_unique<CampaignCommand>(); }

}  // namespace rods
