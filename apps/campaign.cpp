#include "campaign.hpp"

#include <sys/wait.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <optional>
#include <utility>

#include "campaign_report.hpp"
#include "process_pool.hpp"
#include "run_file.hpp"
#include "run_lock.hpp"
#include "run_status.hpp"

namespace rods {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

namespace {

double since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

const char* stepName(const PlannedRun& r, bool analysing) {
  return analysing ? "analyze" : r.state == RunState::Resume ? "resume" : "deposit";
}

// The run's status.toml state once a step ended so. A run that ran to its stop without settling
// is finished (analysed, and marked in the summary).
const char* stateAfter(const Exit& e, bool analysing) {
  if (e.code == 0 || (!analysing && e.code == kExitNotSettled)) return analysing ? "done" : "simulated";
  return e.interrupted() ? "stopped" : "failed";
}

}  // namespace

// ---------------------------------------------------------------------------------------------
// The campaign
// ---------------------------------------------------------------------------------------------
namespace {

struct Running {
  pid_t pid;
  std::size_t run;   // index into the plan
  bool analysing;    // false: deposit or resume
  Clock::time_point start;
};

void printPlan(const CampaignSpec& c, const std::vector<PlannedRun>& plan) {
  std::printf("campaign %s: %zu runs (%zu aspect ratios x %zu Bond numbers x %zu seeds), %d at once, "
              "%d thread(s) each -> %s\n",
              c.name.c_str(), plan.size(), c.aspect_ratios.size(), c.bond_numbers.size(), c.seeds.size(),
              c.parallel_runs, c.threads_per_run, c.out.c_str());
  for (const PlannedRun& r : plan) {
    std::printf("  %-24s %-8s %s\n", r.name.c_str(), toString(r.state), r.dir.c_str());
    if (!r.simulate.empty()) std::printf("      %s\n", commandLine(r.simulate).c_str());
    if (!r.analyze.empty()) std::printf("      %s\n", commandLine(r.analyze).c_str());
  }
  std::printf("then: %s/summary.csv, %s/summary.md, figures in %s/figures\n", c.out.c_str(), c.out.c_str(),
              c.out.c_str());
}

// The plan's runs not finished and analysed yet, in plan order.
std::vector<std::size_t> runsToDo(const std::vector<PlannedRun>& plan) {
  std::vector<std::size_t> todo;
  for (std::size_t i = 0; i < plan.size(); ++i)
    if (plan[i].state != RunState::Done) todo.push_back(i);
  return todo;
}

// The local campaign's process pool: at most parallel_runs children at once, each run deposited
// (or resumed) and then analysed; a signal is forwarded once and stops what has not started.
// What became of each run is kept for the closing report.
class LocalCampaign {
 public:
  LocalCampaign(const CampaignSpec& c, const std::vector<PlannedRun>& plan, std::vector<std::size_t> todo,
                const SignalScope& signals, const CampaignOptions& o)
      : c_(c), plan_(plan), todo_(std::move(todo)), signals_(signals), o_(o) {}

  // Until every run to do has ended, or a signal stopped the running ones (none is started then).
  void run() {
    while ((next_ < todo_.size() && !stop_signal_) || !running_.empty()) {
      while (!stop_signal_ && next_ < todo_.size() && running_.size() < static_cast<std::size_t>(c_.parallel_runs)) {
        const std::size_t i = todo_[next_++];
        start(i, plan_[i].simulate.empty());
      }
      forwardSignal();
      reapEnded();
    }
  }

  // The runs that failed, did not settle or were interrupted, and how to resume the last.
  void printOutcome(const std::string& campaign_toml) const {
    for (const std::string& f : failed_) std::printf("failed: %s\n", f.c_str());
    for (const std::string& n : not_settled_) std::printf("not settled: %s\n", n.c_str());
    if (!stop_signal_ && interrupted_.empty()) return;
    std::printf("interrupted:");
    for (const std::string& n : interrupted_) std::printf(" %s", n.c_str());
    if (next_ < todo_.size())
      std::printf("%s%zu run(s) not started", interrupted_.empty() ? " " : "; ", todo_.size() - next_);
    std::printf("\nrun the same command again to resume them: rods campaign %s\n", campaign_toml.c_str());
  }

  int stopSignal() const { return stop_signal_; }
  const std::vector<std::string>& failed() const { return failed_; }  // "name: why"
  bool anyInterrupted() const { return !interrupted_.empty(); }

 private:
  void start(std::size_t i, bool analysing);
  void forwardSignal();
  void reapEnded();
  void onEnded(const Running& done, const Exit& e);
  void printEnded(const Running& done, const Exit& e, bool unsettled) const;

  const CampaignSpec& c_;
  const std::vector<PlannedRun>& plan_;
  const std::vector<std::size_t> todo_;
  const SignalScope& signals_;
  const CampaignOptions& o_;
  std::vector<Running> running_;
  std::vector<std::string> failed_, interrupted_;  // "name: why"
  std::vector<std::string> not_settled_;
  std::size_t next_ = 0;  // into todo_
  int stop_signal_ = 0;
};

void LocalCampaign::start(std::size_t i, bool analysing) {
  const PlannedRun& r = plan_[i];
  fs::create_directories(r.dir);
  const std::string log = r.dir + "/log.txt";
  std::string error;
  const pid_t pid = spawn(analysing ? r.analyze : r.simulate, log, signals_.oldMask(), error);
  if (pid < 0) {
    failed_.push_back(r.name + ": " + error);
    std::printf("FAILED %s: %s\n", r.name.c_str(), error.c_str());
    return;
  }
  running_.push_back({pid, i, analysing, Clock::now()});
  writeRunStatus(r.dir, currentRunStatus("running", stepName(r, analysing)));
  if (!o_.quiet) std::printf("start  %-24s %s\n", r.name.c_str(), stepName(r, analysing));
  std::fflush(stdout);
}

// The children have their own process groups (a terminal's Ctrl-C reaches only the campaign):
// pass the signal on, so that each stops at its next checkpoint.
void LocalCampaign::forwardSignal() {
  const int sig = signals_.wait(1.0);
  if (!sig) return;
  if (!stop_signal_)
    std::printf("campaign: signal %d: stopping the %zu running run(s) at their next checkpoint\n", sig,
                running_.size());
  stop_signal_ = sig;
  for (const Running& r : running_) kill(r.pid, sig);  // a second signal kills them at once
  std::fflush(stdout);
}

void LocalCampaign::reapEnded() {
  for (std::size_t k = 0; k < running_.size();) {
    int status = 0;
    if (waitpid(running_[k].pid, &status, WNOHANG) != running_[k].pid) {
      ++k;
      continue;
    }
    const Running done = running_[k];
    running_.erase(running_.begin() + k);
    onEnded(done, exitOf(status));
    std::fflush(stdout);
  }
}

// A deposit that ended well is followed by its analysis; any other end is recorded.
void LocalCampaign::onEnded(const Running& done, const Exit& e) {
  const PlannedRun& r = plan_[done.run];
  const char* what = stepName(r, done.analysing);
  writeRunStatus(r.dir, currentRunStatus(stateAfter(e, done.analysing), what, e.code));
  // A run that ran to its stop without settling is finished: analysed, marked in the summary.
  const bool unsettled = !done.analysing && e.code == kExitNotSettled;
  if (unsettled) not_settled_.push_back(r.name);
  printEnded(done, e, unsettled);
  if ((e.code == 0 || unsettled) && !done.analysing) {
    if (!stop_signal_) start(done.run, true);
    else interrupted_.push_back(r.name + " (finished; analysis not started)");
  } else if (e.code == 0) {
    // finished and analysed
  } else if (e.interrupted()) {
    interrupted_.push_back(r.name);
  } else {
    const std::string why = e.signal ? "killed by signal " + std::to_string(e.signal) : "exit " + std::to_string(e.code);
    failed_.push_back(r.name + " (" + what + " " + why + "): see " + r.dir + "/log.txt");
    std::printf("       log: %s/log.txt\n", r.dir.c_str());
  }
}

// With --quiet only a failed or stopped step has its line; an unsettled deposit always has its warning.
void LocalCampaign::printEnded(const Running& done, const Exit& e, bool unsettled) const {
  const PlannedRun& r = plan_[done.run];
  if (!o_.quiet || (e.code != 0 && !unsettled))
    std::printf("%s %-24s %s exit %d, %s\n",
                e.code == 0 ? "done  " : unsettled ? "UNSETTLED" : e.interrupted() ? "stop  " : "FAILED",
                r.name.c_str(), stepName(r, done.analysing), e.code, clockTime(since(done.start)).c_str());
  if (unsettled)
    std::printf("warning: %s did not settle (rods in flight or KE far from the criterion, see %s/log.txt); "
                "analysed anyway and marked in the summary\n", r.name.c_str(), r.dir.c_str());
}

}  // namespace

int runCampaign(const std::string& campaign_toml, const std::string& rods, const CampaignOptions& o) {
  const CampaignSpec c = loadCampaign(campaign_toml);
  if (o.dry_run) {
    printPlan(c, planCampaign(c, rods, o.reanalyze));
    return 0;
  }
  const Clock::time_point t0 = Clock::now();
  fs::create_directories(c.out);
  // One campaign per folder; each run's child locks its own run folder as well.
  const RunLock lock(c.out, "campaign");
  const std::vector<PlannedRun> plan = planCampaign(c, rods, o.reanalyze);  // read under the lock
  std::vector<std::size_t> todo = runsToDo(plan);
  std::printf("campaign %s: %zu runs, %zu to do (%zu finished already), %d at once -> %s\n", c.name.c_str(),
              plan.size(), todo.size(), plan.size() - todo.size(), c.parallel_runs, c.out.c_str());
  std::fflush(stdout);

  const SignalScope signals;
  LocalCampaign campaign(c, plan, std::move(todo), signals, o);
  campaign.run();
  campaign.printOutcome(campaign_toml);
  int stop_signal = campaign.stopSignal();
  if (stop_signal) return 128 + stop_signal;

  std::vector<std::string> failed = campaign.failed();
  int figures = 0;
  const std::size_t rows = writeSummary(c, plan, since(t0), signals, stop_signal, failed, figures);
  if (stop_signal) return 128 + stop_signal;
  return failed.empty() && !campaign.anyInterrupted() && rows == plan.size() && figures == 0 ? 0 : 1;
}

// ---------------------------------------------------------------------------------------------
// One run in the foreground (a Slurm task), and the summary alone (the job after the array)
// ---------------------------------------------------------------------------------------------
namespace {

// Waits for a step of a run in the foreground. A stop signal is noted, once, and not forwarded:
// the step shares this process group, so a signal to the group (the batch script's TERM, Slurm's
// own) reached it already, and a second one would kill it mid-checkpoint.
Exit waitNotingStop(pid_t pid, const SignalScope& signals, const PlannedRun& r, int& stop_signal) {
  int status = 0;
  while (waitpid(pid, &status, WNOHANG) == 0)
    if (const int sig = signals.wait(1.0); sig && !stop_signal) {
      stop_signal = sig;
      std::printf("signal %d: %s stops at its next checkpoint\n", sig, r.name.c_str());
      std::fflush(stdout);
    }
  return exitOf(status);
}

// Records how the step ended in status.toml and prints its line (and, for a deposit that did not
// settle, the warning); returns the run's state after it (stateAfter).
std::string recordStepEnd(const PlannedRun& r, const char* what, bool analysing, const Exit& e,
                          Clock::time_point start) {
  const char* state = stateAfter(e, analysing);
  writeRunStatus(r.dir, currentRunStatus(state, what, e.code));
  std::printf("%-9s %s %s exit %d, %s\n", state, r.name.c_str(), what, e.code, clockTime(since(start)).c_str());
  if (!analysing && e.code == kExitNotSettled)
    std::printf("warning: %s did not settle (see %s/log.txt); analysed anyway and marked in the summary\n",
                r.name.c_str(), r.dir.c_str());
  std::fflush(stdout);
  return state;
}

}  // namespace

int runCampaignRun(const std::string& campaign_toml, const std::string& run_name, const std::string& rods) {
  const CampaignSpec c = loadCampaign(campaign_toml);
  // Only this run's folder is read: the other tasks' live run files are not to be touched.
  PlannedRun r = planOneRun(c, run_name, rods);
  fs::create_directories(r.dir);
  const SignalScope signals;
  int stop_signal = 0;
  // Two steps at most: deposit or resume, then analyze.
  for (bool analysing = r.simulate.empty(); r.state != RunState::Done; analysing = true) {
    const char* what = stepName(r, analysing);
    std::string error;
    // In this process group: see waitNotingStop.
    const pid_t pid = spawn(analysing ? r.analyze : r.simulate, r.dir + "/log.txt", signals.oldMask(), error,
                            /*own_group=*/false);
    if (pid < 0) {
      std::printf("FAILED %s: %s\n", r.name.c_str(), error.c_str());
      writeRunStatus(r.dir, currentRunStatus("failed", what, 127));
      return 1;
    }
    writeRunStatus(r.dir, currentRunStatus("running", what));
    std::printf("start  %s %s\n", r.name.c_str(), what);
    std::fflush(stdout);
    const Clock::time_point t0 = Clock::now();
    const Exit e = waitNotingStop(pid, signals, r, stop_signal);
    const std::string state = recordStepEnd(r, what, analysing, e, t0);
    if (state == "failed") {
      std::printf("log: %s/log.txt\n", r.dir.c_str());
      return e.code == 0 ? 1 : e.code;
    }
    if (state == "stopped") return e.code;
    if (analysing) break;
    if (stop_signal) return 128 + stop_signal;  // simulated; the analysis waits for the next start
  }
  if (r.state == RunState::Done) {
    writeRunStatus(r.dir, currentRunStatus("done", "analyze"));
    std::printf("%s: finished and analysed already\n", r.name.c_str());
  }
  return 0;
}

int summarizeCampaign(const std::string& campaign_toml, const std::string& rods) {
  const CampaignSpec c = loadCampaign(campaign_toml);
  fs::create_directories(c.out);
  const RunLock lock(c.out, "campaign --summary");
  const std::vector<PlannedRun> plan = planCampaign(c, rods);
  const SignalScope signals;
  std::vector<std::string> failed;
  int stop_signal = 0, figures = 0;
  const std::size_t rows = writeSummary(c, plan, NAN, signals, stop_signal, failed, figures);
  std::size_t unfinished = 0;
  for (const PlannedRun& r : plan) {
    if (r.state == RunState::Done) continue;
    ++unfinished;
    const std::optional<RunStatus> st = readRunStatus(r.dir);
    std::string last = st ? st->state + " after " + st->step + " (exit " + std::to_string(st->exit_code) + ")" : "never started";
    std::printf("not finished: %s: %s, %s; see %s/log.txt\n", r.name.c_str(),
                r.state == RunState::Resume ? "has checkpoints" : r.state == RunState::Analyze ? "not analysed" : "no checkpoint",
                last.c_str(), r.dir.c_str());
  }
  if (unfinished)
    std::printf("%zu run(s) did not finish; resubmit them with: rods campaign %s --scheduler slurm --submit\n",
                unfinished, campaign_toml.c_str());
  if (stop_signal) return 128 + stop_signal;
  return failed.empty() && unfinished == 0 && rows == plan.size() && figures == 0 ? 0 : 1;
}

}  // namespace rods
