#pragma once
// `rods analyze RUN.h5`: the paper's measurements of a run's final packing (core/analysis),
// written into the run file as /analysis and as CSV files in RUN_DIR/analysis/ (layout in
// docs/analysis.md).
#include <string>

#include "analysis_record.hpp"
#include "analyze.hpp"
#include "averaged_packing.hpp"

namespace rods {

// The final packing of a run file (/final with its contacts and the scene's box, rho and g).
analysis::Packing packingFromRunFile(const std::string& run_file);

// Time averaging of the final state (averaged_packing.hpp): seconds > 0 continues the run's final
// checkpoint for that long and analyses the averaged network (automatic: that long first, then
// doubling until balanced); 0 analyses /final as it is.
struct AveragingRequest {
  double seconds = 0;
  int threads = 0;  // 0: all cores
  bool automatic = false;
  // Reuse the averaged packing an earlier analysis stored in /averaged_packing (same final
  // state), so that new measurements need no new simulation.
  bool stored = false;
  WindowDone on_window;  // progress of the automatic mode (may be empty)
};

// Parses the --average / campaign value: "auto", "stored" or seconds >= 0; throws ConfigError.
AveragingRequest parseAveraging(const std::string& text, int threads);

// What one analysis measured (as written to /analysis), where its CSV files went, and whether
// the run had settled.
struct AnalyzeSummary : AnalysisRecord {
  std::string csv_dir;
  // Empty for a settled run; else /final's settlement ("not settled: 661 rods in flight, ..."):
  // the measurements describe a deposit still in motion.
  std::string not_settled;
};

// The run's final checkpoint: the newest in RUN_DIR/checkpoints whose state hash is /final's.
// Throws std::runtime_error naming what is missing.
std::string finalCheckpointOf(const std::string& run_file);

AnalyzeSummary analyzeRunFile(const std::string& run_file, const analysis::AnalysisOptions& options = {},
                              const AveragingRequest& averaging = {});

}  // namespace rods
