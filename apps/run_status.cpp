#include "run_status.hpp"

#include <unistd.h>

#include <toml++/toml.h>

#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <filesystem>
#include <sstream>

#include "durable_file.hpp"

namespace rods {

namespace {

std::string env(const char* name) {
  const char* v = std::getenv(name);
  return v ? v : "";
}

std::string hostName() {
  char b[256] = {};
  if (gethostname(b, sizeof b - 1) != 0) return "";
  return b;
}

std::string localTimeNow() {
  const std::time_t now = std::time(nullptr);
  char b[32];
  std::strftime(b, sizeof b, "%Y-%m-%d %H:%M:%S", std::localtime(&now));
  return b;
}

}  // namespace

RunStatus currentRunStatus(const std::string& state, const std::string& step, int exit_code) {
  RunStatus s;
  s.state = state;
  s.step = step;
  s.exit_code = exit_code;
  s.host = hostName();
  s.pid = getpid();
  if (!env("SLURM_ARRAY_JOB_ID").empty())
    s.slurm_job = env("SLURM_ARRAY_JOB_ID") + "_" + env("SLURM_ARRAY_TASK_ID");
  else
    s.slurm_job = env("SLURM_JOB_ID");
  s.updated = localTimeNow();
  return s;
}

void writeRunStatus(const std::string& folder, const RunStatus& s) {
  toml::table t{{"state", s.state}, {"step", s.step},           {"exit_code", s.exit_code},
                {"host", s.host},   {"pid", s.pid},             {"slurm_job", s.slurm_job},
                {"updated", s.updated}};
  std::ostringstream o;
  o << "# written by rods campaign; read by rods campaign FILE --status\n" << t << "\n";
  try {
    writeFileAtomically((std::filesystem::path(folder) / kRunStatusFile).string(), o.str());
  } catch (const std::exception& e) {
    std::fprintf(stderr, "rods campaign: cannot record the run's status: %s\n", e.what());
  }
}

std::optional<RunStatus> readRunStatus(const std::string& folder) {
  const std::string path = (std::filesystem::path(folder) / kRunStatusFile).string();
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) return std::nullopt;
  try {
    const toml::table t = toml::parse_file(path);
    RunStatus s;
    s.state = t["state"].value_or(std::string());
    s.step = t["step"].value_or(std::string());
    s.exit_code = t["exit_code"].value_or(0);
    s.host = t["host"].value_or(std::string());
    s.pid = t["pid"].value_or(0LL);
    s.slurm_job = t["slurm_job"].value_or(std::string());
    s.updated = t["updated"].value_or(std::string());
    return s;
  } catch (const std::exception&) {
    return std::nullopt;
  }
}

}  // namespace rods
