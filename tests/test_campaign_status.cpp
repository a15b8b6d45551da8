// `rods campaign FILE --status`: the verdict on a run from its folder, its status.toml and what
// Slurm says of its task; and status.toml written and read back.
#include "test_dir.hpp"
#include <catch2/catch.hpp>

#include <filesystem>

#include "campaign_status.hpp"
#include "run_status.hpp"

using namespace rods;
using Catch::Contains;
namespace fs = std::filesystem;

namespace {

RunStatus status(const std::string& state, const std::string& step, int code = 0, const std::string& job = "") {
  RunStatus s;
  s.state = state;
  s.step = step;
  s.exit_code = code;
  s.host = "node7";
  s.pid = 4242;
  s.slurm_job = job;
  s.updated = "2025-01-31 12:00:00";
  return s;
}

}  // namespace

TEST_CASE("status.toml is written and read back", "[status]") {
  const fs::path dir = test::scratchDir("rods_test_run_status");
  fs::remove_all(dir);
  CHECK(!readRunStatus(dir.string()));
  fs::create_directories(dir);
  writeRunStatus(dir.string(), status("stopped", "resume", 143, "12_3"));
  const std::optional<RunStatus> s = readRunStatus(dir.string());
  REQUIRE(s);
  CHECK(s->state == "stopped");
  CHECK(s->step == "resume");
  CHECK(s->exit_code == 143);
  CHECK(s->host == "node7");
  CHECK(s->pid == 4242);
  CHECK(s->slurm_job == "12_3");
  CHECK(s->updated == "2025-01-31 12:00:00");
  // The environment of a Slurm array task names the task.
  setenv("SLURM_ARRAY_JOB_ID", "99", 1);
  setenv("SLURM_ARRAY_TASK_ID", "4", 1);
  const RunStatus now = currentRunStatus("running", "deposit");
  unsetenv("SLURM_ARRAY_JOB_ID");
  unsetenv("SLURM_ARRAY_TASK_ID");
  CHECK(now.slurm_job == "99_4");
  CHECK(now.pid == getpid());
  CHECK(!now.host.empty());
  fs::remove_all(dir);
}

TEST_CASE("a run's progress follows its folder, its status and the Slurm queue", "[status]") {
  RunEvidence e;
  CHECK(judgeRun(e).progress == RunVerdict::NotStarted);
  e.disk = RunState::Resume;
  CHECK(judgeRun(e).progress == RunVerdict::Stopped);
  e.disk = RunState::Analyze;
  CHECK_THAT(judgeRun(e).detail, Contains("not analysed"));

  // Slurm's queue comes first: a pending or requeued task is waiting, whatever the folder says.
  e = RunEvidence();
  e.disk = RunState::Resume;
  e.job = "12_1";
  e.queue_known = true;
  e.queue_state = "PENDING";
  e.queue_reason = "BeginTime";
  CHECK(judgeRun(e).progress == RunVerdict::Waiting);
  CHECK_THAT(judgeRun(e).detail, Contains("12_1") && Contains("BeginTime"));
  e.queue_state = "RUNNING";
  e.status = status("running", "resume", 0, "12_1");
  CHECK(judgeRun(e).progress == RunVerdict::Running);
  CHECK_THAT(judgeRun(e).detail, Contains("resume on node7"));

  // A status that says running while the task has left the queue, or the process is gone: failed.
  e.queue_state.clear();
  CHECK(judgeRun(e).progress == RunVerdict::Failed);
  e.accounting_state = "OUT_OF_MEMORY";
  CHECK_THAT(judgeRun(e).detail, Contains("left the queue") && Contains("OUT_OF_MEMORY"));
  e = RunEvidence();
  e.status = status("running", "deposit");
  CHECK(judgeRun(e).progress == RunVerdict::Running);  // a local run on another host: taken at its word
  e.process_alive = false;
  CHECK(judgeRun(e).progress == RunVerdict::Failed);
  CHECK_THAT(judgeRun(e).detail, Contains("4242") && Contains("node7"));
  e.process_alive = true;
  CHECK(judgeRun(e).progress == RunVerdict::Running);

  // How the last step ended.
  e = RunEvidence();
  e.disk = RunState::Resume;
  e.status = status("stopped", "resume", 143);
  CHECK(judgeRun(e).progress == RunVerdict::Stopped);
  CHECK_THAT(judgeRun(e).detail, Contains("checkpointed") && Contains("exit 143"));
  e.status = status("failed", "deposit", 2);
  CHECK(judgeRun(e).progress == RunVerdict::Failed);
  CHECK_THAT(judgeRun(e).detail, Contains("deposit exit 2"));
  e.disk = RunState::Done;  // finished since (resubmitted): done
  CHECK(judgeRun(e).progress == RunVerdict::Done);
}
