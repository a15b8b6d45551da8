// rods deposit: a deposition from a scene file (or the defaults), with --set overrides.
#include <cmath>
#include <cstdio>
#include <optional>

#include "command.hpp"
#include "deposition_run.hpp"
#include "run_report.hpp"
#include "scene_config.hpp"
#include "test_hooks.hpp"

namespace rods {

namespace {

int deposit(const std::optional<std::string>& scene_path, const std::vector<std::string>& sets, int threads,
            const std::string& out, bool quiet, const std::string& dt, bool allow_unsafe_dt, bool overwrite) {
  rods::SceneConfig scene = scene_path ? rods::SceneConfig::fromFile(*scene_path) : rods::SceneConfig();
  for (const std::string& s : sets) scene.set(s);
  rods::DepositionSpec spec = rods::DepositionSpec::from(scene);
  const rods::TimeStepAdvice advice = spec.timeStepAdvice();
  if (dt == "auto") {
    char a[64];
    if (!(advice.auto_dt >= 1e-12) || !std::isfinite(advice.auto_dt)) {
      char m[512];
      std::snprintf(m, sizeof m,
                    "--dt auto: this scene's safe time step is %.3g s (%s), too small to run; the fastest impact "
                    "comes from feed.max_speed = %g and the fall from the feed height (feed.drop_height, "
                    "feed.insert_height), the stiffest contact from model.k_n = %g and model.bond_number = %g",
                    advice.safe_dt, advice.summary().c_str(), spec.feed.max_speed, spec.params.k_n,
                    spec.bond_number);
      throw rods::ConfigError(m);
    }
    std::snprintf(a, sizeof a, "integration.dt=%.17g", advice.auto_dt);
    scene.set(a);
  } else if (!dt.empty()) {
    scene.set("integration.dt=" + dt);
  }
  spec = rods::DepositionSpec::from(scene);  // with the time step
  rods::DepositionOptions o;
  o.out_dir = out;
  o.threads = threads;
  o.quiet = quiet;
  o.allow_unsafe_dt = allow_unsafe_dt;
  o.overwrite = overwrite;
  o.checkpoint_hooks = rods::checkpointHooksFromEnvironment();
  o.run_file_flush_hook = rods::runFileFlushHookFromEnvironment();
  std::printf("rods %s: deposit %d rods, d = %g, Bo = %g, mu = %g, dt = %g, feed %s at %g rods/s -> %s\n",
              rods::kRodsVersion, spec.count, spec.aspect_ratio, spec.bond_number, spec.params.mu, spec.params.dt,
              scene.text("feed.mode").c_str(), spec.feed.rate, out.c_str());
  std::printf("time step %g s (%.0f steps per contact period); %s\n", spec.params.dt, advice.period / spec.params.dt,
              advice.summary().c_str());
  std::printf("%s\n", spec.stopRuleSummary().c_str());
  if (const std::string e = spec.largeRunEstimate(); !e.empty()) std::printf("%s\n", e.c_str());
  std::fflush(stdout);
  return reportRun(rods::runDeposition(scene, o), out);
}

class DepositCommand final : public Command {
 public:
  CLI::App* add(CLI::App& app) override {
    cmd_ = app.add_subcommand("deposit", "deposit rods into the paper's box from a scene file");
    cmd_->add_option("scene", scene_path_, "scene file (TOML); omitted: all defaults");
    cmd_->add_option("--set", sets_, "override a scene key: section.key=value (repeatable)");
    cmd_->add_option("--threads", threads_, "worker threads (0: all cores, fewer bands for a small scene; default: the scene's run.threads)")
        ->check(CLI::Range(0, 4096));
    cmd_->add_option("--out", out_, "output folder (created)")->capture_default_str();
    cmd_->add_flag("--print-defaults", print_defaults_, "print a complete annotated scene file and exit");
    cmd_->add_flag("--quiet", quiet_, "no progress lines");
    cmd_->add_option("--dt", dt_,
                     "time step in s, or 'auto': the safe step of this scene rounded down to 1, 2 or 5 x 10^k");
    cmd_->add_flag("--allow-unsafe-dt", allow_unsafe_dt_, "run even if the time step is above the safe one");
    cmd_->add_flag("--overwrite", overwrite_, "delete the run the output folder holds first (otherwise deposit refuses)");
    return cmd_;
  }
  int run() override {
    if (print_defaults_) {
      std::fputs(annotatedDefaults().c_str(), stdout);
      return 0;
    }
    std::optional<std::string> scene;
    if (cmd_->count("scene")) scene = scene_path_;
    return deposit(scene, sets_, threads_, out_, quiet_, dt_, allow_unsafe_dt_, overwrite_);
  }

 private:
  CLI::App* cmd_ = nullptr;
  std::string scene_path_, out_ = "out", dt_;
  std::vector<std::string> sets_;
  int threads_ = -1;
  bool print_defaults_ = false, quiet_ = false, allow_unsafe_dt_ = false, overwrite_ = false;
};

}  // namespace

std::unique_ptr<Command> depositCommand() { return std::make_unique<DepositCommand>(); }

}  // namespace rods
