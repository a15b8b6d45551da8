#pragma once
// `rods analyze RUN.h5`: the paper's measurements of a run's final packing (core/analysis),
// written into the run file as /analysis and as CSV files in RUN_DIR/analysis/ (layout in
// docs/analysis.md).
#include <string>

#include "analyze.hpp"

namespace rods {

// The final packing of a run file (/final with its contacts and the scene's box, rho and g).
analysis::Packing packingFromRunFile(const std::string& run_file);

struct AnalyzeSummary {
  double aspect_ratio = 0, bond_number = 0;
  int rods = 0;
  double bulk_fraction = 0;
  analysis::JanssenFit janssen;  // h_s in units of W
  std::string csv_dir;
};

AnalyzeSummary analyzeRunFile(const std::string& run_file, const analysis::AnalysisOptions& options = {});

}  // namespace rods
