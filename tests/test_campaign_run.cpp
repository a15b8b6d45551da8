// `rods campaign FILE --run NAME` (runCampaignRun, what a Slurm task runs) with a stand-in for
// rods: a bash script that records each step it is asked for and ends with a chosen exit. Each
// ending of a step (done, not settled, failed, stopped, a stop signal, no log) gives its printed
// lines, its status.toml and the exit code the Slurm task returns.
#include "test_dir.hpp"
#include <catch2/catch.hpp>

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "campaign.hpp"
#include "hdf5_file.hpp"
#include "run_status.hpp"
#include "scene_config.hpp"

using namespace rods;
using Catch::Contains;
namespace fs = std::filesystem;

namespace {

const std::string kRun = "d2_bo0_seed1";

std::string read(const fs::path& p) {
  std::ifstream f(p);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

void writeScript(const fs::path& p, const std::string& text) {
  std::ofstream(p) << text;
  fs::permissions(p, fs::perms::owner_all, fs::perm_options::add);
}

// A one-run campaign in `dir`, with a stand-in rods whose deposit and analyze run these bash lines.
struct Setup {
  fs::path dir, toml, rods, steps, printed;
  std::string run_dir;
  Setup(const std::string& name, const std::string& deposit, const std::string& analyze) {
    dir = test::scratchDir("rods_test_campaign_run_" + name);
    fs::remove_all(dir);
    fs::create_directories(dir);
    toml = dir / "c.toml";
    rods = dir / "fake rods";
    steps = dir / "steps.log";
    printed = dir / "stdout.txt";
    run_dir = (dir / "out" / kRun).string();
    std::ofstream(toml) << "[campaign]\nname = \"one\"\nout = \"" << (dir / "out").string()
                        << "\"\naspect_ratios = [2.0]\nbond_numbers = [0.0]\nseeds = [1]\n"
                           "parallel_runs = 1\nthreads_per_run = 1\n[scene]\n\"particles.count\" = 12\n";
    writeScript(rods, "#!/bin/bash\necho \"$1\" >> '" + steps.string() + "'\ncase \"$1\" in\n  deposit) " + deposit +
                          " ;;\n  analyze) " + analyze + " ;;\nesac\n");
  }
  ~Setup() { fs::remove_all(dir); }
  // runCampaignRun with its stdout in `printed`.
  int run() const {
    std::fflush(stdout);
    const int saved = dup(1);
    const int fd = ::open(printed.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    dup2(fd, 1);
    ::close(fd);
    const int code = runCampaignRun(toml.string(), kRun, rods.string());
    std::fflush(stdout);
    dup2(saved, 1);
    ::close(saved);
    return code;
  }
  std::string output() const { return read(printed); }
  std::string stepsRun() const { return read(steps); }
  RunStatus status() const {
    const std::optional<RunStatus> st = readRunStatus(run_dir);
    REQUIRE(st);
    return *st;
  }
};

void checkStatus(const RunStatus& st, const std::string& state, const std::string& step, int exit_code) {
  CHECK(st.state == state);
  CHECK(st.step == step);
  CHECK(st.exit_code == exit_code);
}

}  // namespace

TEST_CASE("a run deposited then analysed in the foreground ends done", "[campaign]") {
  const Setup s("done", "exit 0", "exit 0");
  CHECK(s.run() == 0);
  const std::string out = s.output();
  CHECK_THAT(out, Contains("start  " + kRun + " deposit\nsimulated " + kRun + " deposit exit 0, "));
  CHECK_THAT(out, Contains("start  " + kRun + " analyze\ndone      " + kRun + " analyze exit 0, "));
  CHECK_THAT(out, !Contains("warning") && !Contains("log:"));
  CHECK(s.stepsRun() == "deposit\nanalyze\n");
  CHECK_THAT(read(s.run_dir + "/log.txt"), Contains("=== rods campaign"));
  checkStatus(s.status(), "done", "analyze", 0);
}

TEST_CASE("an unsettled deposit is analysed anyway, with a warning", "[campaign]") {
  const Setup s("unsettled", "exit 5", "exit 0");
  CHECK(s.run() == 0);
  const std::string out = s.output();
  CHECK_THAT(out, Contains("simulated " + kRun + " deposit exit 5, "));
  CHECK_THAT(out, Contains("warning: " + kRun + " did not settle (see " + s.run_dir +
                           "/log.txt); analysed anyway and marked in the summary\n"));
  CHECK(s.stepsRun() == "deposit\nanalyze\n");
  checkStatus(s.status(), "done", "analyze", 0);
}

TEST_CASE("a failed step ends the run with its exit code and names the log", "[campaign]") {
  SECTION("the deposit") {
    const Setup s("failed_deposit", "exit 3", "exit 0");
    CHECK(s.run() == 3);
    CHECK_THAT(s.output(), Contains("failed    " + kRun + " deposit exit 3, ") &&
                               Contains("\nlog: " + s.run_dir + "/log.txt\n"));
    CHECK(s.stepsRun() == "deposit\n");
    checkStatus(s.status(), "failed", "deposit", 3);
  }
  SECTION("the analysis") {
    const Setup s("failed_analysis", "exit 0", "exit 1");
    CHECK(s.run() == 1);
    CHECK_THAT(s.output(), Contains("failed    " + kRun + " analyze exit 1, "));
    checkStatus(s.status(), "failed", "analyze", 1);
  }
  SECTION("no log can be opened: the step never starts") {
    const Setup s("no_log", "exit 0", "exit 0");
    fs::create_directories(s.run_dir + "/log.txt");  // a folder where the log goes
    CHECK(s.run() == 1);
    CHECK(s.output() == "FAILED " + kRun + ": cannot open " + s.run_dir + "/log.txt\n");
    CHECK(!fs::exists(s.steps));
    checkStatus(s.status(), "failed", "deposit", 127);
  }
}

TEST_CASE("a run stopped with a checkpoint is not analysed", "[campaign]") {
  SECTION("the deposit stopped by a signal of its own (143)") {
    const Setup s("stopped", "exit 143", "exit 0");
    CHECK(s.run() == 143);
    CHECK_THAT(s.output(), Contains("stopped   " + kRun + " deposit exit 143, "));
    CHECK(s.stepsRun() == "deposit\n");
    checkStatus(s.status(), "stopped", "deposit", 143);
  }
  SECTION("a TERM to the task while the deposit runs: noted once, not forwarded, the analysis waits") {
    // The stand-in sends the TERM and finishes once the task has said it saw it.
    const Setup s("signal", "", "exit 0");
    writeScript(s.rods, "#!/bin/bash\necho \"$1\" >> '" + s.steps.string() + "'\nkill -TERM $PPID\n"
                        "for i in $(seq 600); do grep -q '^signal 15' '" + s.printed.string() +
                        "' && exit 0; sleep 0.05; done\nexit 9\n");
    CHECK(s.run() == 128 + 15);
    const std::string out = s.output();
    CHECK_THAT(out, Contains("signal 15: " + kRun + " stops at its next checkpoint\nsimulated " + kRun +
                             " deposit exit 0, "));
    CHECK(s.stepsRun() == "deposit\n");
    checkStatus(s.status(), "simulated", "deposit", 0);
  }
}

TEST_CASE("a finished run is only analysed, an analysed one is left alone", "[campaign]") {
  const Setup s("finished", "exit 0", "exit 0");
  // A finished run file of this run's scene, as rods deposit leaves it.
  fs::create_directories(s.run_dir);
  const auto writeRunFile = [&](bool analysed) {
    h5::File f(s.run_dir + "/run.h5", h5::File::Create);
    SceneConfig scene;
    for (const std::string& a : loadCampaign(s.toml.string()).scene_sets) scene.set(a);
    scene.set("particles.aspect_ratio=2.0");
    scene.set("model.bond_number=0.0");
    scene.set("run.seed=1");
    f.setAttribute("/", "scene_toml", scene.toToml());
    f.createGroup("/final");
    if (analysed) f.createGroup("/analysis");
  };
  writeRunFile(false);
  CHECK(s.run() == 0);
  CHECK_THAT(s.output(), Contains("start  " + kRun + " analyze\ndone      " + kRun + " analyze exit 0, "));
  CHECK(s.stepsRun() == "analyze\n");
  checkStatus(s.status(), "done", "analyze", 0);

  writeRunFile(true);
  fs::remove(s.steps);
  CHECK(s.run() == 0);
  CHECK(s.output() == kRun + ": finished and analysed already\n");
  CHECK(!fs::exists(s.steps));
  checkStatus(s.status(), "done", "analyze", 0);
}
