#include "campaign_status.hpp"

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cerrno>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include "slurm_launcher.hpp"

namespace rods {

namespace fs = std::filesystem;

// In the enum's order, which the totals line of printCampaignStatus counts in as well.
const char* toString(RunVerdict p) {
  static const char* const names[] = {"done", "running", "waiting", "stopped", "failed", "not started"};
  return names[static_cast<int>(p)];
}

RunJudgement judgeRun(const RunEvidence& e) {
  const std::string job = e.job.empty() ? "" : "Slurm job " + e.job;
  if (e.disk == RunState::Done) return {RunVerdict::Done, "finished and analysed"};
  const std::string& q = e.queue_state;
  if (q == "RUNNING" || q == "COMPLETING")
    return {RunVerdict::Running, job + " " + q + (e.status ? " (" + e.status->step + " on " + e.status->host + ")" : "")};
  if (q == "PENDING" || q == "REQUEUED" || q == "REQUEUE_HOLD" || q == "REQUEUE_FED" || q == "CONFIGURING" ||
      q == "SUSPENDED" || q == "RESIZING")
    return {RunVerdict::Waiting, job + " " + q + (e.queue_reason.empty() ? "" : " (" + e.queue_reason + ")")};
  const std::string acct = e.accounting_state.empty() ? "" : " (sacct: " + e.accounting_state + ")";
  if (e.status) {
    const RunStatus& s = *e.status;
    const std::string step = s.step + " exit " + std::to_string(s.exit_code);
    if (s.state == "running") {
      if (e.process_alive == false)
        return {RunVerdict::Failed, "its campaign process " + std::to_string(s.pid) + " on " + s.host +
                                         " ended during " + s.step + " without a word (killed?)"};
      if (!s.slurm_job.empty() && e.queue_known)
        return {RunVerdict::Failed, job + " left the queue during " + s.step + acct + " (killed, out of memory?)"};
      return {RunVerdict::Running, s.step + " on " + s.host + (job.empty() ? "" : ", " + job) + " since " + s.updated};
    }
    if (s.state == "failed") return {RunVerdict::Failed, step + acct + "; see the run's log.txt"};
    if (s.state == "stopped")
      return {RunVerdict::Stopped, "checkpointed (" + step + ", " + s.updated + ")" + acct + "; carries on when resubmitted"};
    if (s.state == "simulated") return {RunVerdict::Stopped, "simulated, not analysed yet" + acct};
  }
  if (e.disk == RunState::Resume) return {RunVerdict::Stopped, "has checkpoints; carries on when resubmitted" + acct};
  if (e.disk == RunState::Analyze) return {RunVerdict::Stopped, "simulated, not analysed yet" + acct};
  return {RunVerdict::NotStarted, acct.empty() ? "" : acct.substr(1)};
}

namespace {

// The output of a shell command that exited 0, else nullopt (not installed, no such job, ...).
std::optional<std::string> commandOutput(const std::string& cmd) {
  FILE* p = ::popen((cmd + " 2>/dev/null").c_str(), "r");
  if (!p) return std::nullopt;
  std::string out;
  std::array<char, 4096> b;
  while (std::size_t n = std::fread(b.data(), 1, b.size(), p)) out.append(b.data(), n);
  const int rc = ::pclose(p);
  if (rc == -1 || !WIFEXITED(rc) || WEXITSTATUS(rc) != 0) return std::nullopt;
  return out;
}

// The newest array job id in OUT/slurm/jobs.txt ("array ID" lines), "" when none.
std::string lastArrayJob(const std::string& jobs_file) {
  std::ifstream in(jobs_file);
  std::string kind, id, last;
  while (in >> kind >> id)
    if (kind == "array") last = id;
  return last;
}

struct QueueEntry {
  std::string state, reason;
};

// squeue's tasks of these jobs, one per array task ("12_3"), or nullopt when squeue is absent.
std::optional<std::map<std::string, QueueEntry>> queueOf(const std::vector<std::string>& jobs) {
  if (!commandOutput("command -v squeue")) return std::nullopt;
  std::map<std::string, QueueEntry> m;
  for (const std::string& j : jobs) {
    // A job that has left the queue is an error to squeue: it simply adds nothing.
    const std::optional<std::string> out = commandOutput("squeue -h -r -o '%i %T %r' -j " + shellQuote(j));
    if (!out) continue;
    std::istringstream in(*out);
    std::string line;
    while (std::getline(in, line)) {
      std::istringstream w(line);
      std::string id;
      QueueEntry e;
      if (w >> id >> e.state) {
        std::getline(w >> std::ws, e.reason);
        if (e.reason == "None") e.reason.clear();
        m[id] = e;
      }
    }
  }
  return m;
}

// sacct's state of a task (where accounting is kept), "" otherwise.
std::string accountingOf(const std::string& task) {
  const std::optional<std::string> out = commandOutput("sacct -n -X -P -o JobID,State -j " + shellQuote(task));
  if (!out) return "";
  std::istringstream in(*out);
  std::string line;
  while (std::getline(in, line))
    if (line.rfind(task + "|", 0) == 0) return line.substr(task.size() + 1);
  return "";
}

std::string thisHost() {
  char b[256] = {};
  return gethostname(b, sizeof b - 1) == 0 ? b : "";
}

// The Slurm jobs to ask about: the newest array's, and each run's own from its status.
std::vector<std::string> jobsToAsk(const std::string& array_job, const std::vector<RunEvidence>& ev) {
  std::vector<std::string> jobs;
  if (!array_job.empty()) jobs.push_back(array_job);
  for (const RunEvidence& e : ev)
    if (e.status && !e.status->slurm_job.empty()) {
      const std::string owner = e.status->slurm_job.substr(0, e.status->slurm_job.find('_'));
      if (std::find(jobs.begin(), jobs.end(), owner) == jobs.end()) jobs.push_back(owner);
    }
  return jobs;
}

// The run's task: the newest array's task for this run (index i), else the one that last ran it;
// the first of them that squeue lists, with its state.
void findTask(RunEvidence& e, std::size_t i, const std::string& array_job,
              const std::optional<std::map<std::string, QueueEntry>>& queue) {
  std::vector<std::string> candidates;
  if (!array_job.empty()) candidates.push_back(array_job + "_" + std::to_string(i));
  if (e.status && !e.status->slurm_job.empty()) candidates.push_back(e.status->slurm_job);
  e.queue_known = queue.has_value();
  for (const std::string& t : candidates) {
    if (e.job.empty()) e.job = t;
    if (!queue) continue;
    const auto q = queue->find(t);
    if (q != queue->end()) {
      e.job = t;
      e.queue_state = q->second.state;
      e.queue_reason = q->second.reason;
      break;
    }
  }
}

// A run file may be open in a running task or local process: then it is not read. A Slurm task
// counts as running only while squeue lists it; a local process while its pid lives.
void readUnlessLive(RunEvidence& e, const CampaignSpec& c, const std::string& name, const std::string& host) {
  if (e.status && e.status->state == "running" && e.status->host == host && e.status->pid > 0)
    e.process_alive = ::kill(static_cast<pid_t>(e.status->pid), 0) == 0 || errno == EPERM;
  const bool says_running = e.status && e.status->state == "running";
  const bool slurm_task = says_running && !e.status->slurm_job.empty() && e.queue_known;
  const bool live = e.queue_state == "RUNNING" || (says_running && !slurm_task && e.process_alive != false);
  if (live) return;
  e.disk = planOneRun(c, name, "rods").state;
  if (e.disk != RunState::Done && e.queue_state.empty() && !e.job.empty() && e.queue_known)
    e.accounting_state = accountingOf(e.job);
}

}  // namespace

int printCampaignStatus(const std::string& campaign_toml) {
  const CampaignSpec c = loadCampaign(campaign_toml);
  const std::vector<std::string> names = runNames(c);
  const std::string array_job = lastArrayJob((fs::path(c.out) / "slurm" / "jobs.txt").string());
  std::vector<RunEvidence> ev(names.size());
  for (std::size_t i = 0; i < names.size(); ++i) ev[i].status = readRunStatus((fs::path(c.out) / names[i]).string());
  const std::vector<std::string> jobs = jobsToAsk(array_job, ev);
  const std::optional<std::map<std::string, QueueEntry>> queue = jobs.empty() ? std::nullopt : queueOf(jobs);
  const std::string host = thisHost();

  int count[6] = {};
  std::printf("campaign %s (%s): %zu runs -> %s%s\n", c.name.c_str(), campaign_toml.c_str(), names.size(),
              c.out.c_str(), array_job.empty() ? "" : (", Slurm array job " + array_job).c_str());
  for (std::size_t i = 0; i < names.size(); ++i) {
    findTask(ev[i], i, array_job, queue);
    readUnlessLive(ev[i], c, names[i], host);
    const RunJudgement j = judgeRun(ev[i]);
    ++count[static_cast<int>(j.progress)];
    std::printf("  %-24s %-11s %s\n", names[i].c_str(), toString(j.progress), j.detail.c_str());
  }
  std::printf("%d done, %d running, %d waiting, %d stopped, %d failed, %d not started\n", count[0], count[1], count[2],
              count[3], count[4], count[5]);
  return 0;
}

}  // namespace rods
