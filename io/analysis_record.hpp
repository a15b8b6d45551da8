#pragma once
// The run file's /analysis group (docs/output.md) as one record: `rods analyze` fills and writes
// it, the campaign's report and `rods info` read it back. Every name comes from run_schema.hpp;
// the attribute and dataset lists are kept once, in analysis_record.cpp, for both directions.
#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include "averaging.hpp"
#include "hdf5_file.hpp"

namespace rods {

// A Janssen fit as stored (NaN and not converged where a file predates it).
struct JanssenFitRecord {
  double sigma_m = NAN, sigma_m_error = NAN, h_s = NAN, h_s_error = NAN;  // rho g W; h_s in W
  bool converged = false;
  std::int64_t points = 0;
};

struct AnalysisRecord {
  double aspect_ratio = NAN;  // the rods' mean
  double bond_number = NAN, friction = NAN;
  std::int64_t rods = 0, seed = 0;
  double y_max = NAN, box_width = NAN;
  // The area fraction of the bulk rectangle (clipped rod areas, docs/analysis.md) of the packing
  // analysed: the time-averaged state when averaged, else /final.
  double bulk_fraction = NAN;
  double bulk_x0 = NAN, bulk_y0 = NAN, bulk_x1 = NAN, bulk_y1 = NAN;
  double stress_unit = NAN;  // rho g W
  // The time averaging the packing came from; seconds = 0: /final as it is. Its `contacts` is not
  // stored. Files before rods 0.4.0 hold no averaging (read as seconds = 0).
  AveragingReport averaging;
  bool averaged() const { return averaging.seconds > 0; }
  JanssenFitRecord janssen;       // of the RVE pressure profile
  JanssenFitRecord janssen_load;  // of the vertical load profile (absent before rods 0.5.0)

  // The profiles (datasets below /analysis; empty where a file predates them).
  std::vector<double> density_height, density_fraction;
  std::vector<double> orientation_theta, orientation_density;
  std::vector<double> correlation_r, correlation_q, correlation_pairs;
  std::vector<double> principal_phi, principal_density;
  std::vector<double> pressure_depth, pressure_pressure, pressure_rods, pressure_field;
  std::vector<double> load_depth, load_vertical_stress, load_weight, load_wall_support, load_rods_above;
  std::vector<double> wall_depth, wall_normal_stress, wall_shear_stress;
  std::vector<double> particle_stress_sigma;  // 4 per rod: xx, xy, yx, yy
  std::vector<double> particle_stress_major, particle_stress_minor, particle_stress_phi;
};

// Creates /analysis in f (which must not hold one) and writes the record.
void writeAnalysisRecord(h5::File& f, const AnalysisRecord& r);
// Reads /analysis; throws std::runtime_error naming what is missing (fields newer than the file's
// analysis keep their defaults).
AnalysisRecord readAnalysisRecord(const h5::File& f);

// One line for users: "300 rods, d = 5, Bo = 0: bulk area fraction 0.7615 (of the time-averaged
// state, 0.2 s); Janssen fit of the RVE pressure: sigma_m = .. +- .. rho g W, h_s/W = .. +- ..;
// of the vertical load: did not converge".
std::string describeAnalysis(const AnalysisRecord& r);

}  // namespace rods
