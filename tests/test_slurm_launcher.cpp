// The Slurm batch scripts of a campaign: the array maps task indices to run folders, the time
// limit signal and requeue, the summary job's dependency, quoting of paths with spaces. The
// array script's signal handling is run under bash with a stand-in rods and scontrol (no Slurm
// needed; tests/check_slurm.py runs a real one).
#include "test_dir.hpp"
#include <catch2/catch.hpp>

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <thread>

#include "campaign.hpp"
#include "hdf5_file.hpp"
#include "scene_config.hpp"
#include "slurm_launcher.hpp"

using namespace rods;
using Catch::Contains;
namespace fs = std::filesystem;

namespace {

std::string campaignText(const std::string& out, int threads = 2) {
  return "[campaign]\nname = \"grid\"\nout = \"" + out +
         "\"\naspect_ratios = [2.0, 5.0]\nbond_numbers = [0.0, 1e4]\nseeds = [1, 2]\nthreads_per_run = " +
         std::to_string(threads) + "\n[scene]\n\"particles.count\" = 300\n";
}

std::string read(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

void write(const fs::path& p, const std::string& text, bool executable = false) {
  std::ofstream(p) << text;
  if (executable) fs::permissions(p, fs::perms::owner_all, fs::perm_options::add);
}

// bash -n: the script parses.
bool bashAccepts(const std::string& script, const fs::path& where) {
  write(where, script);
  return std::system(("bash -n '" + where.string() + "' 2>/dev/null").c_str()) == 0;
}

// Waits (up to two minutes, a loaded machine) until `pred` holds.
template <class Pred>
bool eventually(Pred pred) {
  for (int i = 0; i < 1200; ++i) {
    if (pred()) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
  return false;
}

int countOf(const std::string& text, const std::string& word) {
  int n = 0;
  for (std::size_t at = text.find(word); at != std::string::npos; at = text.find(word, at + 1)) ++n;
  return n;
}

}  // namespace

TEST_CASE("array ranges and shell words", "[slurm]") {
  CHECK(arrayRange({}) == "");
  CHECK(arrayRange({0}) == "0");
  CHECK(arrayRange({0, 1, 2, 3}) == "0-3");
  CHECK(arrayRange({0, 1, 2, 5, 7, 8}) == "0-2,5,7-8");
  CHECK(shellQuote("d2_bo0_seed1") == "d2_bo0_seed1");
  CHECK(shellQuote("/a b/c") == "'/a b/c'");
  CHECK(shellQuote("it's") == "'it'\\''s'");
  CHECK(shellQuote("") == "''");
  CHECK(shellQuote("$HOME") == "'$HOME'");
}

TEST_CASE("the array script has a task per run still to do, the time limit signal and requeue", "[slurm]") {
  const fs::path dir = test::scratchDir("rods_test_slurm_plan");
  fs::remove_all(dir);
  fs::create_directories(dir);
  const CampaignSpec c = parseCampaign(campaignText((dir / "out").string()), "grid.toml");
  // d2_bo1e4_seed1 (index 2) is finished and analysed: it is left out of the array.
  {
    const fs::path run = dir / "out" / "d2_bo1e4_seed1";
    fs::create_directories(run);
    h5::File f((run / "run.h5").string(), h5::File::Create);
    SceneConfig s;
    for (const char* a : {"particles.aspect_ratio=2.0", "model.bond_number=1e4", "run.seed=1"}) s.set(a);
    for (const std::string& a : c.scene_sets) s.set(a);
    f.setAttribute("/", "scene_toml", s.toToml());
    f.createGroup("/final");
    f.createGroup("/analysis");
  }
  const std::vector<PlannedRun> plan = planCampaign(c, "/x/rods");
  SlurmOptions o;
  o.signal_seconds = 600;
  o.sbatch_options = {"--time=12:00:00", "--partition=long"};
  const SlurmScripts s = slurmScripts(c, plan, "/x/rods", "/w/grid.toml", "/w", o);

  CHECK(s.tasks == std::vector<std::size_t>{0, 1, 3, 4, 5, 6, 7});
  CHECK(s.folder == (dir / "out" / "slurm").string());
  CHECK_THAT(s.array_text, Contains("#SBATCH --array=0-1,3-7\n"));
  CHECK_THAT(s.array_text, Contains("#SBATCH --job-name=rods-grid\n"));
  CHECK_THAT(s.array_text, Contains("#SBATCH --cpus-per-task=2\n"));
  CHECK_THAT(s.array_text, Contains("#SBATCH --signal=B:USR1@600\n"));
  CHECK_THAT(s.array_text, Contains("#SBATCH --requeue\n"));
  CHECK_THAT(s.array_text, Contains("#SBATCH --open-mode=append\n"));
  CHECK_THAT(s.array_text, Contains("#SBATCH --output=\"" + s.folder + "/task_%a.out\"\n"));
  CHECK_THAT(s.array_text, Contains("#SBATCH --time=12:00:00\n#SBATCH --partition=long\n"));
  // Every run in grid order, so that index i is plan[i] whatever is left to do.
  CHECK_THAT(s.array_text, Contains("runs=(d2_bo0_seed1 d2_bo0_seed2 d2_bo1e4_seed1 d2_bo1e4_seed2 d5_bo0_seed1 "
                                    "d5_bo0_seed2 d5_bo1e4_seed1 d5_bo1e4_seed2)\n"));
  CHECK_THAT(s.array_text, Contains("setsid -w /x/rods campaign /w/grid.toml --run \"$run\" &\n"));
  CHECK_THAT(s.array_text, Contains("trap on_time_limit USR1\n"));
  CHECK_THAT(s.array_text, Contains("scontrol requeue \"${SLURM_ARRAY_JOB_ID}_${SLURM_ARRAY_TASK_ID}\"\n"));
  // #SBATCH lines are read only up to the first command.
  const std::string head = s.array_text.substr(0, s.array_text.find("\n\n"));
  CHECK(countOf(head, "#SBATCH") == 9);
  CHECK(countOf(s.array_text, "#SBATCH") == 9);
  CHECK(bashAccepts(s.array_text, dir / "array.sh"));

  // The summary after the whole array, whatever became of its tasks; the user's options too.
  CHECK_THAT(s.submit_text, Contains("array=$(sbatch --parsable " + s.array_path + ")\n"));
  CHECK_THAT(s.submit_text,
             Contains("summary=$(sbatch --parsable --dependency=afterany:\"$array\" " + s.summary_path + ")\n"));
  CHECK_THAT(s.submit_text, Contains(">> " + s.jobs_path));
  CHECK_THAT(s.summary_text, Contains("exec /x/rods campaign /w/grid.toml --summary\n"));
  CHECK_THAT(s.summary_text, Contains("#SBATCH --time=12:00:00\n"));
  CHECK_THAT(s.summary_text, Contains("#SBATCH --output=\"" + s.folder + "/summary_%j.out\"\n"));
  CHECK(bashAccepts(s.submit_text, dir / "submit.sh"));
  CHECK(bashAccepts(s.summary_text, dir / "summary.sh"));
  CHECK(!fs::exists(s.folder));  // only launchOnSlurm writes
  fs::remove_all(dir);
}

// The scripts' text as written, line by line: the summary and submit scripts whole, the array
// script's #SBATCH block and its task selection, so that any change to what sbatch and bash read
// shows here (the signal handling is run under bash below).
TEST_CASE("the summary, submit and array scripts as written", "[slurm]") {
  const CampaignSpec c = parseCampaign(campaignText("out"), "grid.toml");
  const std::vector<PlannedRun> plan = planCampaign(c, "/x/rods");  // "out" does not exist: all new
  SlurmOptions o;
  o.signal_seconds = 600;
  o.sbatch_options = {"--time=12:00:00", "--partition=long"};
  const SlurmScripts s = slurmScripts(c, plan, "/x/rods", "/w/grid.toml", "/w", o);
  REQUIRE(s.folder == "/w/out/slurm");
  CHECK(s.summary_text ==
        "#!/bin/bash\n"
        "# Campaign grid: summary and figures once every task of the array has ended\n"
        "# (submitted with --dependency=afterany:ARRAY_JOB by submit.sh); lists the runs that did not finish.\n"
        "#SBATCH --job-name=rods-grid-summary\n"
        "#SBATCH --cpus-per-task=1\n"
        "#SBATCH --output=\"/w/out/slurm/summary_%j.out\"\n"
        "#SBATCH --time=12:00:00\n"
        "#SBATCH --partition=long\n"
        "\n"
        "cd /w || exit 1\n"
        "exec /x/rods campaign /w/grid.toml --summary\n");
  CHECK(s.submit_text ==
        "#!/bin/bash\n"
        "# Submits campaign grid: the job array, then the summary job after it; appends the\n"
        "# job ids to jobs.txt (rods campaign FILE --status reads them).\n"
        "set -euo pipefail\n"
        "array=$(sbatch --parsable /w/out/slurm/array.sh)\n"
        "array=${array%%;*}  # --parsable prints ID;CLUSTER on federated clusters\n"
        "summary=$(sbatch --parsable --dependency=afterany:\"$array\" /w/out/slurm/summary.sh)\n"
        "summary=${summary%%;*}\n"
        "printf 'array %s\\nsummary %s\\n' \"$array\" \"$summary\" >> /w/out/slurm/jobs.txt\n"
        "echo \"submitted: array job $array (8 tasks: 0-7), summary job $summary after it\"\n");
  const std::string head =
      "#!/bin/bash\n"
      "# Campaign grid (/w/grid.toml) on Slurm, one array task per run; written by\n"
      "# `rods campaign FILE --scheduler slurm`. Submit it with submit.sh (the summary job follows it).\n"
      "#SBATCH --job-name=rods-grid\n"
      "#SBATCH --array=0-7\n"
      "#SBATCH --cpus-per-task=2\n"
      "#SBATCH --signal=B:USR1@600\n"
      "#SBATCH --requeue\n"
      "#SBATCH --open-mode=append\n"
      "#SBATCH --output=\"/w/out/slurm/task_%a.out\"\n"
      "#SBATCH --time=12:00:00\n"
      "#SBATCH --partition=long\n"
      "\n"
      ": \"${SLURM_ARRAY_TASK_ID:?this is a Slurm job array script: submit it with sbatch}\"\n"
      "# The task index is the run's place in the campaign's grid (d, then Bo, then seed).\n"
      "runs=(d2_bo0_seed1 d2_bo0_seed2 d2_bo1e4_seed1 d2_bo1e4_seed2 d5_bo0_seed1 d5_bo0_seed2 d5_bo1e4_seed1 "
      "d5_bo1e4_seed2)\n"
      "run=${runs[$SLURM_ARRAY_TASK_ID]}\n"
      "cd /w || exit 1\n"
      "\n"
      "# USR1 (--signal above) comes only to this shell";
  CHECK(s.array_text.substr(0, head.size()) == head);
  CHECK(countOf(s.array_text, "\n") == 44);
  CHECK_THAT(s.array_text, Catch::EndsWith("  scontrol requeue \"${SLURM_ARRAY_JOB_ID}_${SLURM_ARRAY_TASK_ID}\"\n"
                                           "fi\n"
                                           "exit \"$status\"\n"));
}

TEST_CASE("paths with spaces, quotes and % are quoted for bash and for sbatch", "[slurm]") {
  const CampaignSpec c = parseCampaign(campaignText("out 1", 0), "grid.toml");
  const std::vector<PlannedRun> plan = planCampaign(c, "/x/rods");  // "out 1" does not exist: all new
  const SlurmScripts s = slurmScripts(c, plan, "/opt/my rods/rods", "/home/it's me/100% grid.toml",
                                      "/home/it's me", SlurmOptions());
  CHECK(s.folder == "/home/it's me/out 1/slurm");
  CHECK_THAT(s.array_text, Contains("#SBATCH --output=\"/home/it's me/out 1/slurm/task_%a.out\"\n"));
  CHECK_THAT(s.array_text, Contains("cd '/home/it'\\''s me' || exit 1\n"));
  CHECK_THAT(s.array_text,
             Contains("setsid -w '/opt/my rods/rods' campaign '/home/it'\\''s me/100% grid.toml' --run \"$run\" &\n"));
  CHECK_THAT(s.submit_text, Contains("sbatch --parsable '/home/it'\\''s me/out 1/slurm/array.sh'"));
  // threads_per_run = 0 (every core): a whole node per task.
  CHECK_THAT(s.array_text, Contains("#SBATCH --exclusive\n"));
  CHECK_THAT(s.array_text, !Contains("--cpus-per-task"));
  CHECK_THAT(s.array_text, Contains("#SBATCH --signal=B:USR1@300\n"));  // the default
  const fs::path scratch = test::scratchDir("rods_test_slurm_quote");
  fs::create_directories(scratch);
  CHECK(bashAccepts(s.array_text, scratch / "a.sh"));
  CHECK(bashAccepts(s.submit_text, scratch / "s.sh"));
  fs::remove_all(scratch);
  // A literal % in an #SBATCH path is %% (Slurm's file name patterns).
  const CampaignSpec pc = parseCampaign(campaignText("100%"), "grid.toml");
  CHECK_THAT(slurmScripts(pc, planCampaign(pc, "/x/rods"), "/x/rods", "/w/c.toml", "/w", {}).array_text,
             Contains("#SBATCH --output=\"/w/100%%/slurm/task_%a.out\"\n"));
}

TEST_CASE("bad sbatch options and signal times are refused naming them", "[slurm]") {
  const CampaignSpec c = parseCampaign(campaignText("out"), "grid.toml");
  const std::vector<PlannedRun> plan = planCampaign(c, "/x/rods");
  const auto errorOf = [&](const std::vector<std::string>& opts, int seconds = 300) -> std::string {
    SlurmOptions o;
    o.sbatch_options = opts;
    o.signal_seconds = seconds;
    try {
      slurmScripts(c, plan, "/x/rods", "/w/c.toml", "/w", o);
    } catch (const ConfigError& e) {
      return e.what();
    }
    return "(no error)";
  };
  CHECK(errorOf({"--time=1:00:00", "--mem=4G", "--qos=normal"}) == "(no error)");
  CHECK_THAT(errorOf({"--array=0-3"}), Contains("--sbatch-option --array=0-3") && Contains("set by rods campaign"));
  CHECK_THAT(errorOf({"-a", "1"}), Contains("--sbatch-option -a") && Contains("set by rods campaign"));
  CHECK_THAT(errorOf({"--signal=B:TERM@60"}), Contains("--signal-before"));
  CHECK_THAT(errorOf({"--output=x"}), Contains("--sbatch-option --output=x"));
  CHECK_THAT(errorOf({"-c4"}), Contains("campaign.threads_per_run"));
  CHECK_THAT(errorOf({"--dependency=afterok:1"}), Contains("afterany"));
  CHECK_THAT(errorOf({"time=1:00:00"}), Contains("--sbatch-option time=1:00:00") && Contains("e.g. --time"));
  CHECK_THAT(errorOf({"--comment=\"x\""}), Contains("double quotes"));
  CHECK_THAT(errorOf({}, 0), Contains("--signal-before 0") && Contains("1 to 65535"));
  CHECK_THAT(errorOf({}, 70000), Contains("--signal-before 70000"));
}

// The array script under bash, with a stand-in for rods (records each TERM it gets, then exits
// 143 as a checkpointed rods does) and for scontrol (records its arguments).
TEST_CASE("the array script checkpoints and requeues on the time limit signal, and only waits on Slurm's TERM",
          "[slurm]") {
  const fs::path dir = test::scratchDir("rods_test_slurm_signals") / "with space";
  fs::remove_all(dir.parent_path());
  fs::create_directories(dir / "bin");
  const fs::path log = dir / "rods.log", requeue = dir / "scontrol.log";
  write(dir / "bin" / "scontrol", "#!/bin/bash\necho \"$*\" >> '" + requeue.string() + "'\n", true);
  write(dir / "fake rods",
        "#!/bin/bash\n"
        "echo \"start $$ $(ps -o pgid= $$) $*\" >> '" + log.string() + "'\n"
        "terms=0\n"
        "trap 'terms=$((terms + 1)); echo TERM >> \"" + log.string() + "\"' TERM\n"
        "while [ \"$terms\" = 0 ]; do sleep 0.05; done\n"
        "sleep 1  # a checkpoint being written: a second TERM would show in the log\n"
        "exit 143\n",
        true);
  const CampaignSpec c = parseCampaign(campaignText((dir / "out").string()), "grid.toml");
  const SlurmScripts s = slurmScripts(c, planCampaign(c, "/x/rods"), (dir / "fake rods").string(),
                                      (dir / "grid.toml").string(), dir.string(), SlurmOptions());
  write(dir / "array.sh", s.array_text);

  const auto startTask = [&]() {
    fs::remove(log);
    fs::remove(requeue);
    const pid_t pid = fork();
    if (pid == 0) {
      const std::string path = (dir / "bin").string() + ":" + std::getenv("PATH");
      setenv("PATH", path.c_str(), 1);
      setenv("SLURM_ARRAY_JOB_ID", "77", 1);
      setenv("SLURM_ARRAY_TASK_ID", "3", 1);
      setpgid(0, 0);
      execl("/bin/bash", "bash", (dir / "array.sh").c_str(), static_cast<char*>(nullptr));
      _exit(127);
    }
    REQUIRE(pid > 0);
    REQUIRE(eventually([&] { return read(log).find("start ") != std::string::npos; }));
    return pid;
  };
  const auto exitOf = [](pid_t pid) {
    int status = 0;
    waitpid(pid, &status, 0);
    return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  };

  SECTION("USR1 before the time limit: one TERM to rods, then scontrol requeue of the task") {
    const pid_t bash = startTask();
    const std::string started = read(log);
    CHECK_THAT(started, Contains("campaign " + (dir / "grid.toml").string() + " --run d2_bo1e4_seed2"));  // index 3
    kill(bash, SIGUSR1);
    CHECK(exitOf(bash) == 143);
    CHECK(countOf(read(log), "TERM") == 1);
    CHECK(read(requeue) == "requeue 77_3\n");
  }
  SECTION("TERM to every process (scancel, requeue, preemption): rods gets it once, no requeue") {
    const pid_t bash = startTask();
    std::istringstream w(read(log));
    std::string word;
    long rods_pid = 0, rods_group = 0;
    w >> word >> rods_pid >> rods_group;
    REQUIRE(rods_pid > 0);
    CHECK(rods_group == rods_pid);  // its own group (setsid), apart from the batch shell's
    kill(bash, SIGTERM);
    kill(static_cast<pid_t>(rods_pid), SIGTERM);
    CHECK(exitOf(bash) == 143);
    CHECK(countOf(read(log), "TERM") == 1);
    CHECK(!fs::exists(requeue));
  }
  fs::remove_all(dir.parent_path());
}
