#include "campaign_report.hpp"

#include <sys/wait.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <set>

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

struct RunResult {
  std::string name;
  double grid_d = 0, grid_bo = 0;  // the campaign's values (the analysis' d is a measured mean)
  double d = 0, bo = 0;
  std::int64_t seed = 0, rods = 0;
  double bulk = NAN, sigma_m = NAN, sigma_m_err = NAN, h_s = NAN, h_s_err = NAN, wall = NAN;
  double average_seconds = 0, residual = NAN;  // time averaging and its force balance (m g)
  bool converged = false;
  bool settled = true;  // /final's settlement (runs before rods 0.6.0 do not say: taken as settled)
  // The Janssen fit of the vertical load across lines (absent before rods 0.5.0).
  double load_sigma_m = NAN, load_h_s = NAN, load_h_s_err = NAN;
  bool load_converged = false;
};

RunResult readResult(const PlannedRun& r) {
  const h5::File f(r.dir + "/run.h5", h5::File::ReadOnly);
  const auto a = [&](const std::string& k) { return f.attributeReal(rs::kAnalysis, k); };
  RunResult x;
  x.name = r.name;
  x.grid_d = r.aspect_ratio;
  x.grid_bo = r.bond_number;
  x.d = a(rs::kAnalysisAspectRatio);
  x.bo = a(rs::kAnalysisBondNumber);
  x.seed = f.attributeInt(rs::kAnalysis, rs::kAnalysisSeed);
  x.rods = f.attributeInt(rs::kAnalysis, rs::kAnalysisRods);
  x.bulk = a(rs::kAnalysisBulkFraction);
  x.sigma_m = a(std::string(rs::kJanssenPrefix) + rs::kFitSigmaM);
  x.sigma_m_err = a(std::string(rs::kJanssenPrefix) + rs::kFitSigmaMError);
  x.h_s = a(std::string(rs::kJanssenPrefix) + rs::kFitHS);
  x.h_s_err = a(std::string(rs::kJanssenPrefix) + rs::kFitHSError);
  x.converged = f.attributeInt(rs::kAnalysis, std::string(rs::kJanssenPrefix) + rs::kFitConverged) != 0;
  try { x.wall = f.attributeReal(rs::kFinal, rs::kWallSeconds); } catch (const std::exception&) {}
  x.settled = readSettlement(f).settled;
  try {  // absent in analyses written before rods 0.5.0
    x.load_sigma_m = a(std::string(rs::kJanssenLoadPrefix) + rs::kFitSigmaM);
    x.load_h_s = a(std::string(rs::kJanssenLoadPrefix) + rs::kFitHS);
    x.load_h_s_err = a(std::string(rs::kJanssenLoadPrefix) + rs::kFitHSError);
    x.load_converged = f.attributeInt(rs::kAnalysis, std::string(rs::kJanssenLoadPrefix) + rs::kFitConverged) != 0;
  } catch (const std::exception&) {}
  try {  // absent in analyses written before rods 0.4.0
    x.average_seconds = a(rs::kAnalysisAverageSeconds);
    if (x.average_seconds > 0) x.residual = a(rs::kAnalysisForceResidualMedian);
  } catch (const std::exception&) {}
  return x;
}

std::string num(double x, const char* fmt = "%.6g") {
  if (!std::isfinite(x)) return "";
  char b[40];
  std::snprintf(b, sizeof b, fmt, x);
  return b;
}

// "mean ± sd" over the seeds (sample sd; just the mean for one value; "n/a" for none).
std::string meanSd(const std::vector<double>& v) {
  if (v.empty()) return "n/a";
  double m = 0;
  for (double x : v) m += x;
  m /= v.size();
  if (v.size() == 1) return num(m, "%.4g");
  double ss = 0;
  for (double x : v) ss += (x - m) * (x - m);
  return num(m, "%.4g") + " ± " + num(std::sqrt(ss / (v.size() - 1)), "%.2g");
}

void writeCsv(const std::string& path, const std::vector<RunResult>& rows) {
  std::ofstream o(path);
  o << "run,aspect_ratio,bond_number,seed,rods,bulk_fraction,janssen_sigma_m,janssen_sigma_m_error,"
       "janssen_h_s,janssen_h_s_error,janssen_converged,load_sigma_m,load_h_s,load_h_s_error,load_converged,"
       "wall_seconds,average_seconds,force_residual_median,settled\n";
  for (const RunResult& r : rows)
    o << r.name << ',' << num(r.d, "%.10g") << ',' << num(r.bo, "%.10g") << ',' << r.seed << ',' << r.rods << ','
      << num(r.bulk, "%.8g") << ',' << num(r.sigma_m, "%.8g") << ',' << num(r.sigma_m_err, "%.8g") << ','
      << num(r.h_s, "%.8g") << ',' << num(r.h_s_err, "%.8g") << ',' << (r.converged ? 1 : 0) << ','
      << num(r.load_sigma_m, "%.8g") << ',' << num(r.load_h_s, "%.8g") << ',' << num(r.load_h_s_err, "%.8g") << ','
      << (r.load_converged ? 1 : 0) << ',' << num(r.wall, "%.1f") << ',' << num(r.average_seconds, "%.6g") << ',' << num(r.residual, "%.4g") << ','
      << (r.settled ? 1 : 0) << '\n';
  if (!o) throw std::runtime_error("cannot write " + path);
}

void writeMarkdown(const std::string& path, const Campaign& c, const std::vector<RunResult>& rows,
                   std::size_t planned, double campaign_wall) {
  std::ofstream o(path);
  double run_wall = 0;
  for (const RunResult& r : rows)
    if (std::isfinite(r.wall)) run_wall += r.wall;
  o << "# Campaign " << c.name << "\n\n"
    << rows.size() << " of " << planned << " runs analysed (" << c.source << "). ";
  if (std::isfinite(campaign_wall))
    o << "Wall time of this campaign command: " << clockTime(campaign_wall) << "; the runs' own wall times add up to "
      << clockTime(run_wall) << " (" << c.parallel_runs << " at once, " << c.threads_per_run << " thread(s) each).\n\n";
  else  // a Slurm job array: the tasks ran when the scheduler chose
    o << "Run as a Slurm job array; the runs' own wall times add up to " << clockTime(run_wall) << " ("
      << c.threads_per_run << " thread(s) each).\n\n";
  o
    << "Mean ± sample standard deviation over the seeds. sigma_m and h_s come from the Janssen fit of "
       "each run's `/analysis` (h_s in units of the box width W) and are averaged over the fits that "
       "converged; sigma_m is the RVE pressure's (trace / 2). The load columns fit the vertical load "
       "carried across horizontal lines (sigma_yy, docs/analysis.md), which self-stresses cannot "
       "distort. Force balance: the median over rods of |sum of contact forces + m g| / m g in the "
       "network the stresses were measured on (the final state time-averaged, campaign.average_seconds = "
    << c.average << "; 0 for a network at rest).\n\n"
    << "| d | Bo | N | seeds | bulk volume fraction | sigma_m | h_s / W | Janssen fits converged | load sigma_m | "
       "load h_s / W | load fits converged | force balance (m g) | settled |\n"
    << "|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n";
  for (double d : c.aspect_ratios)
    for (double bo : c.bond_numbers) {
      std::vector<double> bulk, sigma, hs, residual, load_sigma, load_hs;
      std::set<std::int64_t> ns;
      int n = 0, conv = 0, load_conv = 0, settled = 0;
      for (const RunResult& r : rows) {
        if (r.grid_d != d || r.grid_bo != bo) continue;
        ++n;
        settled += r.settled;
        ns.insert(r.rods);
        bulk.push_back(r.bulk);
        if (std::isfinite(r.residual)) residual.push_back(r.residual);
        if (r.converged) {
          ++conv;
          sigma.push_back(r.sigma_m);
          hs.push_back(r.h_s);
        }
        if (r.load_converged) {
          ++load_conv;
          load_sigma.push_back(r.load_sigma_m);
          load_hs.push_back(r.load_h_s);
        }
      }
      if (n == 0) continue;
      std::string nstr;
      for (std::int64_t x : ns) nstr += (nstr.empty() ? "" : ", ") + std::to_string(x);
      o << "| " << compactNumber(d) << " | " << compactNumber(bo) << " | " << nstr << " | " << n << " | " << meanSd(bulk)
        << " | " << meanSd(sigma) << " | " << meanSd(hs) << " | " << conv << "/" << n << " | " << meanSd(load_sigma)
        << " | " << meanSd(load_hs) << " | " << load_conv << "/" << n << " | " << meanSd(residual)
        << " | " << settled << "/" << n << (settled < n ? " **not settled**" : "") << " |\n";
    }
  if (!o) throw std::runtime_error("cannot write " + path);
}

// Runs make_all.py over the analysed runs; returns its exit code (0 also when skipped).
int makeFigures(const Campaign& c, const std::vector<std::string>& run_files, const SignalScope& signals,
                int& interrupted_by) {
#ifdef RODS_SOURCE_DIR
  const std::string script = std::string(RODS_SOURCE_DIR) + "/apps/figures/make_all.py";
  if (!fs::exists(script)) {
    std::printf("figures: skipped (%s not found)\n", script.c_str());
    return 0;
  }
  const std::string dir = (fs::path(c.out) / "figures").string();
  fs::create_directories(dir);
  std::vector<std::string> argv = {"/usr/bin/python3", script, dir};
  argv.insert(argv.end(), run_files.begin(), run_files.end());
  std::string error;
  const std::string log = dir + "/log.txt";
  const pid_t pid = spawn(argv, log, signals.oldMask(), error);
  if (pid < 0) {
    std::printf("figures: cannot start python3: %s\n", error.c_str());
    return 1;
  }
  int status = 0;
  while (waitpid(pid, &status, WNOHANG) == 0)
    if (const int sig = signals.wait(1.0)) {
      interrupted_by = sig;
      kill(pid, sig);
    }
  const Exit e = exitOf(status);
  if (e.code == 0) std::printf("figures: written to %s\n", dir.c_str());
  else std::printf("figures: make_all.py failed (exit %d), see %s\n", e.code, log.c_str());
  return e.code;
#else
  (void)c, (void)run_files, (void)signals, (void)interrupted_by;
  std::printf("figures: skipped (this build does not know the source folder holding apps/figures/make_all.py)\n");
  return 0;
#endif
}

}  // namespace

// summary.csv, summary.md and the figures of every analysed run (this time's and earlier ones');
// `campaign_wall` is NAN where the runs were not this process's children (a Slurm array). Returns
// the runs summarised; an unreadable analysis is added to `failed`, make_all.py's exit code put
// in `figures`.
std::size_t writeSummary(const Campaign& c, const std::vector<PlannedRun>& plan, double campaign_wall,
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
  writeMarkdown(md, c, rows, plan.size(), campaign_wall);
  std::printf("campaign %s: %zu of %zu runs finished and analysed%s; wrote %s, %s\n", c.name.c_str(), rows.size(),
              plan.size(), std::isfinite(campaign_wall) ? (" in " + clockTime(campaign_wall)).c_str() : "",
              csv.c_str(), md.c_str());
  std::fflush(stdout);
  figures = 0;
  if (!run_files.empty()) figures = makeFigures(c, run_files, signals, stop_signal);
  return rows.size();
}

}  // namespace rods
