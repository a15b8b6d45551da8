#include "slurm_launcher.hpp"

#include <sys/stat.h>
#include <sys/wait.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <sstream>

#include "durable_file.hpp"
#include "scene_config.hpp"

namespace rods {

namespace fs = std::filesystem;

std::string shellQuote(const std::string& w) {
  if (!w.empty() && w.find_first_not_of("abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789_-./=:@%+,") ==
                        std::string::npos)
    return w;
  std::string q = "'";
  for (char ch : w) {
    if (ch == '\'') q += "'\\''";
    else q += ch;
  }
  return q + "'";
}

std::string arrayRange(const std::vector<std::size_t>& v) {
  std::string s;
  for (std::size_t i = 0; i < v.size();) {
    std::size_t j = i;
    while (j + 1 < v.size() && v[j + 1] == v[j] + 1) ++j;
    if (!s.empty()) s += ',';
    s += std::to_string(v[i]);
    if (j > i) s.append(1, '-').append(std::to_string(v[j]));
    i = j + 1;
  }
  return s;
}

namespace {

// A path in an #SBATCH line: double-quoted (sbatch strips the quotes, so spaces are kept) and
// with % doubled (a literal % in Slurm's file name patterns).
std::string sbatchPath(const std::string& path, const std::string& pattern) {
  std::string p;
  for (char ch : path) {
    p += ch;
    if (ch == '%') p += '%';  // doubled
  }
  return "\"" + p + "/" + pattern + "\"";
}

// The options the scripts set themselves, which an --sbatch-option must not change.
void checkSbatchOption(const std::string& opt) {
  const std::string where = "--sbatch-option " + opt;
  if (opt.size() < 2 || opt[0] != '-')
    throw ConfigError(where + ": expected one sbatch option as it is written after #SBATCH, e.g. --time=12:00:00 "
                              "or --partition=long");
  if (opt.find('\n') != std::string::npos || opt.find('"') != std::string::npos)
    throw ConfigError(where + ": must be one line without double quotes");
  static const char* const owned[][2] = {{"--array", "the runs still to do"},
                                         {"-a", "the runs still to do"},
                                         {"--signal", "--signal-before SECONDS"},
                                         {"--output", "OUT/slurm/task_INDEX.out"},
                                         {"-o", "OUT/slurm/task_INDEX.out"},
                                         {"--error", "the task's output file"},
                                         {"-e", "the task's output file"},
                                         {"--open-mode", "append (a requeued task adds to its output)"},
                                         {"--dependency", "the summary after the array (afterany)"},
                                         {"-d", "the summary after the array (afterany)"},
                                         {"--cpus-per-task", "campaign.threads_per_run"},
                                         {"-c", "campaign.threads_per_run"}};
  const std::string name = opt.substr(0, opt.find_first_of("= "));
  for (const auto& o : owned) {
    const std::string flag = o[0];
    const bool short_flag = flag.size() == 2;
    if (name == flag || (short_flag && opt.rfind(flag, 0) == 0))
      throw ConfigError(where + ": set by rods campaign itself (" + o[1] + "); allowed are the other sbatch options, "
                                "e.g. --time, --partition, --account, --mem, --qos");
  }
}

void checkSlurmOptions(const SlurmOptions& o) {
  if (o.signal_seconds < 1 || o.signal_seconds > 65535)
    throw ConfigError("--signal-before " + std::to_string(o.signal_seconds) +
                      ": must be from 1 to 65535 seconds (Slurm's --signal range)");
  for (const std::string& opt : o.sbatch_options) checkSbatchOption(opt);
}

// The scripts' folder and paths, and the plan's runs still to do (the array's task indices).
SlurmScripts scriptPaths(const CampaignSpec& c, const std::vector<PlannedRun>& plan, const std::string& work_dir) {
  SlurmScripts s;
  const fs::path out = fs::path(work_dir) / c.out;
  s.folder = (out.lexically_normal() / "slurm").string();
  s.array_path = s.folder + "/array.sh";
  s.summary_path = s.folder + "/summary.sh";
  s.submit_path = s.folder + "/submit.sh";
  s.jobs_path = s.folder + "/jobs.txt";
  for (std::size_t i = 0; i < plan.size(); ++i)
    if (plan[i].state != RunState::Done) s.tasks.push_back(i);
  return s;
}

// What the array and the summary scripts share.
struct ScriptContext {
  const CampaignSpec& c;
  std::string campaign_file;
  std::string work_dir;
  std::string extra_sbatch;   // the user's --sbatch-option lines
  std::string rods_campaign;  // `rods campaign FILE`, quoted for bash
};

// The array script's #SBATCH lines, read by sbatch up to the first command.
void writeArrayHeader(std::ostream& a, const ScriptContext& x, const SlurmScripts& s, int signal_seconds) {
  // threads_per_run = 0 means every core: the task takes a whole node.
  const std::string cpus = x.c.threads_per_run > 0
                               ? "#SBATCH --cpus-per-task=" + std::to_string(x.c.threads_per_run) + "\n"
                               : "#SBATCH --exclusive\n";
  a << "#!/bin/bash\n"
    << "# Campaign " << x.c.name << " (" << x.campaign_file << ") on Slurm, one array task per run; written by\n"
    << "# `rods campaign FILE --scheduler slurm`. Submit it with submit.sh (the summary job follows it).\n"
    << "#SBATCH --job-name=rods-" << x.c.name << "\n"
    << "#SBATCH --array=" << arrayRange(s.tasks) << "\n"
    << cpus
    << "#SBATCH --signal=B:USR1@" << signal_seconds << "\n"
    << "#SBATCH --requeue\n"
    << "#SBATCH --open-mode=append\n"
    << "#SBATCH --output=" << sbatchPath(s.folder, "task_%a.out") << "\n"
    << x.extra_sbatch
    << "\n";
}

// The task's run: its name from the task index, in the folder the campaign was launched from.
void writeArrayTask(std::ostream& a, const ScriptContext& x, const std::vector<PlannedRun>& plan) {
  a << ": \"${SLURM_ARRAY_TASK_ID:?this is a Slurm job array script: submit it with sbatch}\"\n"
    << "# The task index is the run's place in the campaign's grid (d, then Bo, then seed).\n"
    << "runs=(";
  for (std::size_t i = 0; i < plan.size(); ++i) a << (i ? " " : "") << shellQuote(plan[i].name);
  a << ")\n"
    << "run=${runs[$SLURM_ARRAY_TASK_ID]}\n"
    << "cd " << shellQuote(x.work_dir) << " || exit 1\n"
    << "\n";
}

// rods under the time limit signal: a checkpoint, then a requeue of the task.
void writeArraySignals(std::ostream& a, const ScriptContext& x) {
  a << "# USR1 (--signal above) comes only to this shell, some minutes before the time limit: pass a\n"
    << "# TERM to rods, which stops with a checkpoint, then requeue the task. On scancel, scontrol\n"
    << "# requeue or preemption Slurm sends TERM to every process of the job, rods included: only\n"
    << "# wait for its checkpoint (a second TERM would kill it before the checkpoint is written).\n"
    << "time_limit=0\n"
    << "signalled=0\n"
    << "on_time_limit() { time_limit=1; signalled=1; kill -TERM -- \"-$pid\" 2>/dev/null || kill -TERM \"$pid\"; }\n"
    << "trap on_time_limit USR1\n"
    << "trap 'signalled=1' TERM INT\n"
    << "# Its own process group (setsid), so that the TERM above reaches rods and its run at once.\n"
    << "setsid -w " << x.rods_campaign << " --run \"$run\" &\n"
    << "pid=$!\n"
    << "while :; do\n"
    << "  signalled=0\n"
    << "  wait \"$pid\"\n"
    << "  status=$?\n"
    << "  # A trapped signal ends `wait` early (status > 128) while rods is still checkpointing.\n"
    << "  if [ \"$signalled\" = 1 ] && [ \"$status\" -gt 128 ]; then continue; fi\n"
    << "  break\n"
    << "done\n"
    << "if [ \"$time_limit\" = 1 ] && [ \"$status\" -eq 143 ]; then\n"
    << "  echo \"rods: $run stopped with a checkpoint before the time limit: requeueing task "
       "${SLURM_ARRAY_JOB_ID}_${SLURM_ARRAY_TASK_ID}\"\n"
    << "  scontrol requeue \"${SLURM_ARRAY_JOB_ID}_${SLURM_ARRAY_TASK_ID}\"\n"
    << "fi\n"
    << "exit \"$status\"\n";
}

std::string summaryScript(const ScriptContext& x, const SlurmScripts& s) {
  std::ostringstream m;
  m << "#!/bin/bash\n"
    << "# Campaign " << x.c.name << ": summary and figures once every task of the array has ended\n"
    << "# (submitted with --dependency=afterany:ARRAY_JOB by submit.sh); lists the runs that did not finish.\n"
    << "#SBATCH --job-name=rods-" << x.c.name << "-summary\n"
    << "#SBATCH --cpus-per-task=1\n"
    << "#SBATCH --output=" << sbatchPath(s.folder, "summary_%j.out") << "\n"
    << x.extra_sbatch
    << "\n"
    << "cd " << shellQuote(x.work_dir) << " || exit 1\n"
    << "exec " << x.rods_campaign << " --summary\n";
  return m.str();
}

std::string submitScript(const CampaignSpec& c, const SlurmScripts& s) {
  std::ostringstream u;
  u << "#!/bin/bash\n"
    << "# Submits campaign " << c.name << ": the job array, then the summary job after it; appends the\n"
    << "# job ids to jobs.txt (rods campaign FILE --status reads them).\n"
    << "set -euo pipefail\n"
    << "array=$(sbatch --parsable " << shellQuote(s.array_path) << ")\n"
    << "array=${array%%;*}  # --parsable prints ID;CLUSTER on federated clusters\n"
    << "summary=$(sbatch --parsable --dependency=afterany:\"$array\" " << shellQuote(s.summary_path) << ")\n"
    << "summary=${summary%%;*}\n"
    << "printf 'array %s\\nsummary %s\\n' \"$array\" \"$summary\" >> " << shellQuote(s.jobs_path) << "\n"
    << "echo \"submitted: array job $array (" << s.tasks.size() << " tasks: " << arrayRange(s.tasks)
    << "), summary job $summary after it\"\n";
  return u.str();
}

}  // namespace

SlurmScripts slurmScripts(const CampaignSpec& c, const std::vector<PlannedRun>& plan, const std::string& rods,
                          const std::string& campaign_file, const std::string& work_dir, const SlurmOptions& o) {
  checkSlurmOptions(o);
  SlurmScripts s = scriptPaths(c, plan, work_dir);
  std::string extra;
  for (const std::string& opt : o.sbatch_options) extra += "#SBATCH " + opt + "\n";
  const ScriptContext x{c, campaign_file, work_dir, extra, shellQuote(rods) + " campaign " + shellQuote(campaign_file)};
  std::ostringstream a;
  writeArrayHeader(a, x, s, o.signal_seconds);
  writeArrayTask(a, x, plan);
  writeArraySignals(a, x);
  s.array_text = a.str();
  s.summary_text = summaryScript(x, s);
  s.submit_text = submitScript(c, s);
  return s;
}

int launchOnSlurm(const std::string& campaign_toml, const std::string& rods, const SlurmOptions& o, bool submit) {
  const CampaignSpec c = loadCampaign(campaign_toml);
  const std::vector<PlannedRun> plan = planCampaign(c, rods);
  const std::string work_dir = fs::current_path().string();
  const SlurmScripts s = slurmScripts(c, plan, rods, fs::absolute(campaign_toml).lexically_normal().string(),
                                      work_dir, o);
  if (s.tasks.empty()) {
    std::printf("campaign %s: all %zu runs are finished and analysed; nothing to submit (the summary: rods campaign "
                "%s --summary)\n",
                c.name.c_str(), plan.size(), campaign_toml.c_str());
    return 0;
  }
  fs::create_directories(s.folder);
  writeFileAtomically(s.array_path, s.array_text);
  writeFileAtomically(s.summary_path, s.summary_text);
  writeFileAtomically(s.submit_path, s.submit_text);
  for (const std::string& p : {s.array_path, s.summary_path, s.submit_path}) ::chmod(p.c_str(), 0755);
  std::printf("campaign %s: %zu runs, %zu to do: Slurm array %s (%s), then the summary job\n"
              "wrote %s\n      %s\n      %s\n",
              c.name.c_str(), plan.size(), s.tasks.size(), arrayRange(s.tasks).c_str(),
              c.threads_per_run > 0 ? (std::to_string(c.threads_per_run) + " CPU(s) per task").c_str()
                                    : "a whole node per task",
              s.array_path.c_str(), s.summary_path.c_str(), s.submit_path.c_str());
  std::fflush(stdout);
  if (!submit) {
    std::printf("submit with: %s\n", shellQuote(s.submit_path).c_str());
    return 0;
  }
  // submit.sh itself, so that --submit does exactly what the user would do by hand.
  const int rc = std::system(("/bin/bash " + shellQuote(s.submit_path)).c_str());
  if (rc != 0) {
    std::printf("submission failed (%s exit %d); the scripts are in %s\n", s.submit_path.c_str(),
                WIFEXITED(rc) ? WEXITSTATUS(rc) : rc, s.folder.c_str());
    return 1;
  }
  std::printf("follow it with: rods campaign %s --status\n", campaign_toml.c_str());
  return 0;
}

}  // namespace rods
