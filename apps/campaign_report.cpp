#include "campaign_report.hpp"

#include <sys/wait.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>

#include "analysis_record.hpp"
#include "hdf5_file.hpp"
#include "run_file.hpp"
#include "run_schema.hpp"

namespace rods {

namespace rs = run_schema;
namespace fs = std::filesystem;

std::string clockTime(double seconds) {
  const long s = std::lround(seconds);
  char b[32];
  if (s >= 3600) std::snprintf(b, sizeof b, "%ldh%02ldm%02lds", s / 3600, s / 60 % 60, s % 60);
  else if (s >= 60) std::snprintf(b, sizeof b, "%ldm%02lds", s / 60, s % 60);
  else std::snprintf(b, sizeof b, "%.1fs", seconds);
  return b;
}

namespace {

// One analysed run: its /analysis record and what /final says of it.
struct RunResult {
  std::string name;
  AnalysisRecord analysis;
  double wall = NAN;     // /final's wall seconds
  bool settled = true;   // /final's settlement (runs before rods 0.6.0 do not say: taken as settled)
};

RunResult readResult(const PlannedRun& r) {
  const h5::File f(r.dir + "/run.h5", h5::File::ReadOnly);
  RunResult x;
  x.name = r.name;
  x.analysis = readAnalysisRecord(f);
  try { x.wall = f.attributeReal(rs::kFinal, rs::kWallSeconds); } catch (const std::exception&) {}
  x.settled = readSettlement(f).settled;
  return x;
}

std::string num(double x, const char* fmt = "%.6g") {
  if (!std::isfinite(x)) return "";
  char b[40];
  std::snprintf(b, sizeof b, fmt, x);
  return b;
}

// One line per analysed run, from its /analysis record.
void writeCsv(const std::string& path, const std::vector<RunResult>& rows) {
  std::ofstream o(path);
  o << "run,aspect_ratio,bond_number,seed,rods,bulk_fraction,janssen_sigma_m,janssen_sigma_m_error,"
       "janssen_h_s,janssen_h_s_error,janssen_converged,load_sigma_m,load_h_s,load_h_s_error,load_converged,"
       "wall_seconds,average_seconds,force_residual_median,settled\n";
  for (const RunResult& r : rows) {
    const AnalysisRecord& a = r.analysis;
    const double residual = a.averaged() ? a.averaging.residual_median : NAN;
    o << r.name << ',' << num(a.aspect_ratio, "%.10g") << ',' << num(a.bond_number, "%.10g") << ',' << a.seed << ','
      << a.rods << ',' << num(a.bulk_fraction, "%.8g") << ',' << num(a.janssen.sigma_m, "%.8g") << ','
      << num(a.janssen.sigma_m_error, "%.8g") << ',' << num(a.janssen.h_s, "%.8g") << ','
      << num(a.janssen.h_s_error, "%.8g") << ',' << (a.janssen.converged ? 1 : 0) << ','
      << num(a.janssen_load.sigma_m, "%.8g") << ',' << num(a.janssen_load.h_s, "%.8g") << ','
      << num(a.janssen_load.h_s_error, "%.8g") << ',' << (a.janssen_load.converged ? 1 : 0) << ','
      << num(r.wall, "%.1f") << ',' << num(a.averaging.seconds, "%.6g") << ',' << num(residual, "%.4g") << ','
      << (r.settled ? 1 : 0) << '\n';
  }
  if (!o) throw std::runtime_error("cannot write " + path);
}

// The campaign's part of summary.md: what ran, how and for how long. The seed-averaged table
// below it is apps/figures/campaign_table.py's.
void writeMarkdownHeader(const std::string& path, const CampaignSpec& c, const std::vector<RunResult>& rows,
                         std::size_t planned, double campaign_wall) {
  std::ofstream o(path);
  double run_wall = 0;
  for (const RunResult& r : rows)
    if (std::isfinite(r.wall)) run_wall += r.wall;
  o << "# Campaign " << c.name << "\n\n"
    << rows.size() << " of " << planned << " runs analysed (" << c.source << "). ";
  if (std::isfinite(campaign_wall))
    o << "Wall time of this campaign command: " << clockTime(campaign_wall) << "; the runs' own wall times add up to "
      << clockTime(run_wall) << " (" << c.parallel_runs << " at once, " << c.threads_per_run << " thread(s) each).";
  else  // a Slurm job array: the tasks ran when the scheduler chose
    o << "Run as a Slurm job array; the runs' own wall times add up to " << clockTime(run_wall) << " ("
      << c.threads_per_run << " thread(s) each).";
  o << " Each run was analysed with `rods analyze --average " << c.average.argument() << "`.\n\n";
  if (!o) throw std::runtime_error("cannot write " + path);
}

// Runs apps/figures/SCRIPT ARGS... RUN.h5... with its output appended to `log`; returns its exit
// code (0 also when skipped: the reason is printed).
int runFigureScript(const std::string& script_name, std::vector<std::string> argv,
                    const std::vector<std::string>& run_files, const std::string& log, const SignalScope& signals,
                    int& interrupted_by) {
#ifdef RODS_SOURCE_DIR
  const std::string script = std::string(RODS_SOURCE_DIR) + "/apps/figures/" + script_name;
  if (!fs::exists(script)) {
    std::printf("%s: skipped (%s not found)\n", script_name.c_str(), script.c_str());
    return 0;
  }
  argv.insert(argv.begin(), {"/usr/bin/python3", script});
  argv.insert(argv.end(), run_files.begin(), run_files.end());
  std::string error;
  const pid_t pid = spawn(argv, log, signals.oldMask(), error);
  if (pid < 0) {
    std::printf("%s: cannot start python3: %s\n", script_name.c_str(), error.c_str());
    return 1;
  }
  int status = 0;
  while (waitpid(pid, &status, WNOHANG) == 0)
    if (const int sig = signals.wait(1.0)) {
      interrupted_by = sig;
      kill(pid, sig);
    }
  const Exit e = exitOf(status);
  if (e.code != 0) std::printf("%s failed (exit %d), see %s\n", script_name.c_str(), e.code, log.c_str());
  return e.code;
#else
  (void)argv, (void)run_files, (void)log, (void)signals, (void)interrupted_by;
  std::printf("%s: skipped (this build does not know the source folder holding apps/figures)\n", script_name.c_str());
  return 0;
#endif
}

}  // namespace

std::size_t writeSummary(const CampaignSpec& c, const std::vector<PlannedRun>& plan, double campaign_wall,
                         const SignalScope& signals, int& stop_signal, std::vector<std::string>& failed,
                         int& figures) {
  std::vector<RunResult> rows;
  std::vector<std::string> run_files;
  for (const PlannedRun& r : plan) {
    if (!runFileHasGroup(r.dir + "/run.h5", rs::kAnalysis)) continue;
    try {
      rows.push_back(readResult(r));
      run_files.push_back(r.dir + "/run.h5");
    } catch (const std::exception& e) {
      failed.push_back(r.name + ": cannot read /analysis: " + e.what());
      std::printf("failed: %s: cannot read /analysis: %s\n", r.name.c_str(), e.what());
    }
  }
  const std::string csv = (fs::path(c.out) / "summary.csv").string(), md = (fs::path(c.out) / "summary.md").string();
  writeCsv(csv, rows);
  writeMarkdownHeader(md, c, rows, plan.size(), campaign_wall);
  std::printf("campaign %s: %zu of %zu runs finished and analysed%s; wrote %s\n", c.name.c_str(), rows.size(),
              plan.size(), std::isfinite(campaign_wall) ? (" in " + clockTime(campaign_wall)).c_str() : "",
              csv.c_str());
  std::fflush(stdout);
  figures = 0;
  if (run_files.empty()) return 0;
  const std::string dir = (fs::path(c.out) / "figures").string(), log = dir + "/log.txt";
  fs::create_directories(dir);
  const int table = runFigureScript("campaign_table.py", {"--append", md}, run_files, log, signals, stop_signal);
  if (table == 0) {
    std::printf("wrote %s\n", md.c_str());
  } else {
    std::ofstream(md, std::ios::app) << "(The table was not made: campaign_table.py failed, see " << log << ".)\n";
  }
  figures = runFigureScript("make_all.py", {dir}, run_files, log, signals, stop_signal);
  if (figures == 0) std::printf("figures: written to %s\n", dir.c_str());
  if (table != 0 && figures == 0) figures = table;
  return rows.size();
}

}  // namespace rods
