#include "analyze.hpp"

#include <algorithm>
#include <cmath>

namespace rods::analysis {

AnalysisResult analyzePacking(const Packing& p, const AnalysisOptions& o) {
  validate(p);
  AnalysisResult r;
  const double d = meanAspectRatio(p);
  r.mean_aspect_ratio = d;
  r.y_max = depositTop(p);
  r.density = densityProfile(p, o.density_slabs);
  r.bulk = bulkRegion(p, o.bulk_y_lo, o.bulk_y_hi, o.bulk_wall_margin);
  r.bulk_fraction = areaFraction(p, r.bulk);
  r.orientation = orientationDistribution(p, o.orientation_bins);
  const double q_r_max = o.q_r_max_in_d * d;
  r.q = orientationCorrelation(p, q_r_max, std::max(1, static_cast<int>(std::lround(q_r_max / o.q_bin_width))));
  r.particle_stress = particleStresses(p);
  r.principal_direction = principalDirectionDistribution(r.particle_stress, o.polar_bins);
  r.rve = rveStress(p, r.particle_stress, o.rve_size_in_d * d);
  r.pressure = pressureProfile(r.rve, p.box_width);
  r.janssen = fitJanssen(r.pressure.depth, r.pressure.pressure);
  r.load = loadProfile(p, o.load_line_spacing_in_d * d);
  r.janssen_load = fitJanssen(r.load.depth, r.load.vertical_stress);
  if (o.coarse_grained) {
    const double s = o.kernel_width_in_d * d, rve = o.rve_size_in_d * d;
    // A spacing that divides the RVE size, so each RVE averages a whole block of nodes.
    const double spacing = rve / std::max(1.0, std::round(rve / (o.field_spacing_in_kernel * s)));
    r.field = coarseGrainedStress(p, boxFieldGrid(p, spacing), s, o.kernel_cutoff);
    r.field_vs_rve = compareWithRve(r.field, r.rve);
  }
  return r;
}

}  // namespace rods::analysis
