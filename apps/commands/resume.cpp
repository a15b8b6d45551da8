// rods resume: a run continued from its newest good checkpoint (or a given one).
#include "command.hpp"
#include "deposition_run.hpp"
#include "run_report.hpp"
#include "test_hooks.hpp"

namespace rods {

namespace {

int resume(const std::string& path, const std::vector<std::string>& sets, int threads, bool quiet) {
  rods::DepositionOptions o;
  o.threads = threads;
  o.quiet = quiet;
  o.checkpoint_hooks = rods::checkpointHooksFromEnvironment();
  o.run_file_flush_hook = rods::runFileFlushHookFromEnvironment();
  return reportRun(rods::resumeDeposition(path, sets, o), path);
}

class ResumeCommand final : public Command {
 public:
  CLI::App* add(CLI::App& app) override {
    CLI::App* cmd = app.add_subcommand("resume", "continue an interrupted (or finished) run from its newest good checkpoint");
    cmd->add_option("run", path_, "run folder (its checkpoints/) or one checkpoint file")->required();
    cmd->add_option("--set", sets_, "change an output, stop or checkpoint key: section.key=value (repeatable)");
    cmd->add_option("--threads", threads_, "worker threads (0: all cores, fewer bands for a small scene; default: the scene's run.threads)")
        ->check(CLI::Range(0, 4096));
    cmd->add_flag("--quiet", quiet_, "no progress lines");
    return cmd;
  }
  int run() override { return resume(path_, sets_, threads_, quiet_); }

 private:
  std::string path_;
  std::vector<std::string> sets_;
  int threads_ = -1;
  bool quiet_ = false;
};

}  // namespace

std::unique_ptr<Command> resumeCommand() { return std::make_unique<ResumeCommand>(); }

}  // namespace rods
