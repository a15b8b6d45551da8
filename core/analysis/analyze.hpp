#pragma once
// All of the paper's measurements of one packing at once (plus the coarse-grained field), for
// `rods analyze`. Lengths scale with the mean aspect ratio d where an option says "_in_d".
#include "coarse_grained_stress.hpp"
#include "density_profile.hpp"
#include "janssen_fit.hpp"
#include "load_profile.hpp"
#include "orientation.hpp"
#include "orientation_correlation.hpp"
#include "particle_stress.hpp"
#include "rve_stress.hpp"

namespace rods::analysis {

struct AnalysisOptions {
  int density_slabs = 50;
  double bulk_y_lo = 0.2, bulk_y_hi = 0.8;  // bulk heights, fractions of y_max
  double bulk_wall_margin = -1;             // < 0: one rod length (largest d)
  int orientation_bins = 36;                // 5 degree bins
  double q_r_max_in_d = 3.0;                // Q(r) for r < 3 d
  double q_bin_width = 0.1;                 // in rod widths
  int polar_bins = 36;
  double rve_size_in_d = 5.0;               // the paper's 5d x 5d
  bool coarse_grained = true;
  double kernel_width_in_d = 1.0;           // Gaussian s
  double field_spacing_in_kernel = 1.0;     // node spacing / s, rounded to divide the RVE size
  double kernel_cutoff = 5.0;               // in s
  double load_line_spacing_in_d = 1.0;      // the load profile's lines
};

struct AnalysisResult {
  double mean_aspect_ratio = 0;
  double y_max = 0;
  DensityProfile density;
  Rect bulk{0, 0, 0, 0};
  double bulk_fraction = 0;
  AngleHistogram orientation;       // f(theta)
  OrientationCorrelation q;         // Q(r)
  ParticleStress particle_stress;
  AngleHistogram principal_direction;  // P(phi)
  RveGrid rve;
  PressureProfile pressure;
  JanssenFit janssen;
  LoadProfile load;                 // vertical load across lines, and the walls' stresses
  JanssenFit janssen_load;          // of load.vertical_stress against load.depth
  StressField field;                // empty when coarse_grained is false
  RveComparison field_vs_rve;
};

AnalysisResult analyzePacking(const Packing& p, const AnalysisOptions& options = {});

}  // namespace rods::analysis
