// rods analyze: the paper's measurements of finished runs (on their time-averaged final state).
#include <chrono>
#include <cstdio>
#include <filesystem>

#include "analyze_run.hpp"
#include "command.hpp"
#include "stop_signals.hpp"

namespace rods {

namespace {

int analyze(const std::vector<std::string>& paths, const std::string& average, int threads) {
  rods::AveragingRequest request = rods::parseAveraging(average, threads);
  std::chrono::steady_clock::time_point started;  // of the run being analysed
  request.on_window = [&](int window, const rods::AveragingReport& r) {
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
    std::printf("  window %d: %g s (%llu steps), force balance %.2g m g (target %g), %.0f s of wall time so far\n",
                window, r.seconds, static_cast<unsigned long long>(r.steps), r.residual_median,
                rods::kAveragingTolerance, wall);
    std::fflush(stdout);
  };
  const rods::StopSignals signals;  // the averaging stops at once on SIGINT/SIGTERM, nothing written
  for (const std::string& given : paths) {
    const std::string path = std::filesystem::is_directory(given) ? given + "/run.h5" : given;
    if (request.seconds > 0) {
      std::printf("%s: averaging the final state over %g s (Hann window)%s...\n", path.c_str(), request.seconds,
                  request.automatic ? ", doubling until the averaged network balances" : "");
      std::fflush(stdout);
    }
    started = std::chrono::steady_clock::now();
    if (const int sig = signals.received())
      throw rods::Interrupted(sig, "stopped before " + path + "; the runs before it are analysed");
    const rods::AnalyzeSummary s = rods::analyzeRunFile(path, {}, request);
    if (!s.not_settled.empty())
      std::fprintf(stderr, "rods: warning: %s did not settle (%s): its measurements describe a deposit still in "
                   "motion\n", path.c_str(), s.not_settled.c_str());
    if (s.averaged())
      std::printf("  last window %g s (%llu steps; %d window(s), %g s simulated); KE/rod %.2e -> %.2e; force "
                  "balance, median over rods of |sum F + m g|: %.2g m g instantaneous, %.2g m g averaged (90th "
                  "percentile %.2g m g); rods moved %.2g w (median) from the final state\n",
                  s.averaging.seconds, static_cast<unsigned long long>(s.averaging.steps), s.averaging.windows,
                  s.averaging.total_seconds, s.averaging.ke_start, s.averaging.ke_end,
                  s.averaging.residual_start_median, s.averaging.residual_median, s.averaging.residual_p90,
                  s.averaging.displacement_median);
    std::printf("%s: %s; wrote /analysis and %s/*.csv\n", path.c_str(), rods::describeAnalysis(s).c_str(),
                s.csv_dir.c_str());
  }
  return 0;
}

class AnalyzeCommand final : public Command {
 public:
  CLI::App* add(CLI::App& app) override {
    CLI::App* cmd =
        app.add_subcommand("analyze", "the paper's measurements of finished runs: /analysis in run.h5 and CSV files");
    cmd->add_option("runs", paths_, "run files or run folders")->required();
    cmd->add_option("--average", average_,
                    "continue the final state (its checkpoint) and analyse its time average: auto (windows of "
                    "0.2 s, doubling up to 1.6 s until the averaged network balances to 0.05 m g per rod), "
                    "SECONDS (one window), stored (the averaged packing an earlier analysis kept in "
                    "/averaged_packing: new measurements without simulating), or 0 (analyse /final as it is)")
        ->capture_default_str();
    cmd->add_option("--threads", threads_, "worker threads for the averaging (0: all cores)")->check(CLI::Range(0, 4096));
    return cmd;
  }
  int run() override { return analyze(paths_, average_, threads_); }

 private:
  std::vector<std::string> paths_;
  std::string average_ = "auto";
  int threads_ = 0;
};

}  // namespace

std::unique_ptr<Command> analyzeCommand() { return std::make_unique<AnalyzeCommand>(); }

}  // namespace rods
