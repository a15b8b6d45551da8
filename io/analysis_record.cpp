#include "analysis_record.hpp"

#include <cstdio>

#include "run_schema.hpp"

namespace rods {

namespace {

namespace rs = run_schema;
using R = AnalysisRecord;

// The attributes and datasets, each named once for the writer and the reader.
struct RealAttribute {
  const char* name;
  double R::*field;
};
const RealAttribute kMeasures[] = {
    {rs::kAnalysisAspectRatio, &R::aspect_ratio}, {rs::kAnalysisBondNumber, &R::bond_number},
    {rs::kAnalysisFriction, &R::friction},        {rs::kAnalysisYMax, &R::y_max},
    {rs::kAnalysisBoxWidth, &R::box_width},       {rs::kAnalysisBulkFraction, &R::bulk_fraction},
    {rs::kAnalysisBulkX0, &R::bulk_x0},           {rs::kAnalysisBulkY0, &R::bulk_y0},
    {rs::kAnalysisBulkX1, &R::bulk_x1},           {rs::kAnalysisBulkY1, &R::bulk_y1},
    {rs::kAnalysisStressUnit, &R::stress_unit}};

struct CountAttribute {
  const char* name;
  std::int64_t R::*field;
};
const CountAttribute kCounts[] = {{rs::kAnalysisRods, &R::rods}, {rs::kAnalysisSeed, &R::seed}};

// Written when averaged, beside average_seconds (always written: 0 when not averaged) and the
// step and window counts.
struct AveragingAttribute {
  const char* name;
  double AveragingReport::*field;
};
const AveragingAttribute kAveraging[] = {
    {rs::kAnalysisAverageTotalSeconds, &AveragingReport::total_seconds},
    {rs::kAnalysisAverageDisplacementMedian, &AveragingReport::displacement_median},
    {rs::kAnalysisAverageKeStart, &AveragingReport::ke_start},
    {rs::kAnalysisAverageKeEnd, &AveragingReport::ke_end},
    {rs::kAnalysisForceResidualMedian, &AveragingReport::residual_median},
    {rs::kAnalysisForceResidualInstantaneousMedian, &AveragingReport::residual_start_median},
    {rs::kAnalysisForceResidualP90, &AveragingReport::residual_p90}};

struct Column {
  const char* name;
  std::vector<double> R::*field;
  std::size_t width;  // values per row
};
const Column kColumns[] = {
    {rs::kDensityHeight, &R::density_height, 1},
    {rs::kDensityFraction, &R::density_fraction, 1},
    {rs::kOrientationTheta, &R::orientation_theta, 1},
    {rs::kOrientationDensity, &R::orientation_density, 1},
    {rs::kCorrelationR, &R::correlation_r, 1},
    {rs::kCorrelationQ, &R::correlation_q, 1},
    {rs::kCorrelationPairs, &R::correlation_pairs, 1},
    {rs::kPrincipalPhi, &R::principal_phi, 1},
    {rs::kPrincipalDensity, &R::principal_density, 1},
    {rs::kPressureDepth, &R::pressure_depth, 1},
    {rs::kPressurePressure, &R::pressure_pressure, 1},
    {rs::kPressureRods, &R::pressure_rods, 1},
    {rs::kPressureField, &R::pressure_field, 1},
    {rs::kLoadDepth, &R::load_depth, 1},
    {rs::kLoadVerticalStress, &R::load_vertical_stress, 1},
    {rs::kLoadWeight, &R::load_weight, 1},
    {rs::kLoadWallSupport, &R::load_wall_support, 1},
    {rs::kLoadRodsAbove, &R::load_rods_above, 1},
    {rs::kWallDepth, &R::wall_depth, 1},
    {rs::kWallNormalStress, &R::wall_normal_stress, 1},
    {rs::kWallShearStress, &R::wall_shear_stress, 1},
    {rs::kParticleStressSigma, &R::particle_stress_sigma, 4},
    {rs::kParticleStressMajor, &R::particle_stress_major, 1},
    {rs::kParticleStressMinor, &R::particle_stress_minor, 1},
    {rs::kParticleStressPhi, &R::particle_stress_phi, 1}};

void writeFit(h5::File& f, const std::string& prefix, const JanssenFitRecord& fit) {
  f.setAttribute(rs::kAnalysis, prefix + rs::kFitSigmaM, fit.sigma_m);
  f.setAttribute(rs::kAnalysis, prefix + rs::kFitSigmaMError, fit.sigma_m_error);
  f.setAttribute(rs::kAnalysis, prefix + rs::kFitHS, fit.h_s);
  f.setAttribute(rs::kAnalysis, prefix + rs::kFitHSError, fit.h_s_error);
  f.setAttribute(rs::kAnalysis, prefix + rs::kFitConverged, static_cast<std::int64_t>(fit.converged));
  f.setAttribute(rs::kAnalysis, prefix + rs::kFitPoints, fit.points);
}

JanssenFitRecord readFit(const h5::File& f, const std::string& prefix) {
  JanssenFitRecord fit;
  fit.sigma_m = f.attributeReal(rs::kAnalysis, prefix + rs::kFitSigmaM);
  fit.sigma_m_error = f.attributeReal(rs::kAnalysis, prefix + rs::kFitSigmaMError);
  fit.h_s = f.attributeReal(rs::kAnalysis, prefix + rs::kFitHS);
  fit.h_s_error = f.attributeReal(rs::kAnalysis, prefix + rs::kFitHSError);
  fit.converged = f.attributeInt(rs::kAnalysis, prefix + rs::kFitConverged) != 0;
  fit.points = f.attributeInt(rs::kAnalysis, prefix + rs::kFitPoints);
  return fit;
}

// An attribute that older analyses lack: `fallback` when absent.
double realOr(const h5::File& f, const char* name, double fallback) {
  try {
    return f.attributeReal(rs::kAnalysis, name);
  } catch (const std::exception&) {
    return fallback;
  }
}

}  // namespace

void writeAnalysisRecord(h5::File& f, const AnalysisRecord& r) {
  f.createGroup(rs::kAnalysis);
  for (const RealAttribute& a : kMeasures) f.setAttribute(rs::kAnalysis, a.name, r.*a.field);
  for (const CountAttribute& a : kCounts) f.setAttribute(rs::kAnalysis, a.name, r.*a.field);
  f.setAttribute(rs::kAnalysis, rs::kAnalysisAverageSeconds, r.averaged() ? r.averaging.seconds : 0.0);
  if (r.averaged()) {
    f.setAttribute(rs::kAnalysis, rs::kAnalysisAverageSteps, static_cast<std::int64_t>(r.averaging.steps));
    f.setAttribute(rs::kAnalysis, rs::kAnalysisAverageWindows, static_cast<std::int64_t>(r.averaging.windows));
    for (const AveragingAttribute& a : kAveraging) f.setAttribute(rs::kAnalysis, a.name, r.averaging.*a.field);
  }
  writeFit(f, rs::kJanssenPrefix, r.janssen);
  writeFit(f, rs::kJanssenLoadPrefix, r.janssen_load);
  for (const Column& c : kColumns) f.write(schemaPath(rs::kAnalysis, c.name), r.*c.field, c.width);
}

AnalysisRecord readAnalysisRecord(const h5::File& f) {
  if (!f.exists(rs::kAnalysis))
    throw std::runtime_error(f.path() + " has no " + rs::kAnalysis + " group (run `rods analyze` on it)");
  AnalysisRecord r;
  for (const RealAttribute& a : kMeasures) r.*a.field = f.attributeReal(rs::kAnalysis, a.name);
  for (const CountAttribute& a : kCounts) r.*a.field = f.attributeInt(rs::kAnalysis, a.name);
  r.janssen = readFit(f, rs::kJanssenPrefix);
  try {
    r.janssen_load = readFit(f, rs::kJanssenLoadPrefix);
  } catch (const std::exception&) {
    r.janssen_load = {};  // analysed before rods 0.5.0
  }
  r.averaging.seconds = realOr(f, rs::kAnalysisAverageSeconds, 0.0);
  if (r.averaged()) {
    r.averaging.steps = static_cast<std::uint64_t>(f.attributeInt(rs::kAnalysis, rs::kAnalysisAverageSteps));
    r.averaging.windows = static_cast<int>(f.attributeInt(rs::kAnalysis, rs::kAnalysisAverageWindows));
    for (const AveragingAttribute& a : kAveraging) r.averaging.*a.field = realOr(f, a.name, NAN);
  }
  for (const Column& c : kColumns) {
    const std::string path = schemaPath(rs::kAnalysis, c.name);
    if (f.exists(path)) r.*c.field = f.readReal(path);
  }
  return r;
}

std::string describeAnalysis(const AnalysisRecord& r) {
  const auto fit = [](const JanssenFitRecord& f) -> std::string {
    if (!f.converged) return "did not converge";
    char b[160];
    std::snprintf(b, sizeof b, "sigma_m = %.4g +- %.2g rho g W, h_s/W = %.3g +- %.2g", f.sigma_m, f.sigma_m_error,
                  f.h_s, f.h_s_error);
    return b;
  };
  char state[64];
  if (r.averaged()) std::snprintf(state, sizeof state, "of the time-averaged state, %g s", r.averaging.seconds);
  else std::snprintf(state, sizeof state, "of the final state");
  char b[160];
  std::snprintf(b, sizeof b, "%lld rods, d = %g, Bo = %g: bulk area fraction %.4f (%s)", static_cast<long long>(r.rods),
                r.aspect_ratio, r.bond_number, r.bulk_fraction, state);
  return std::string(b) + "; Janssen fit of the RVE pressure: " + fit(r.janssen) + "; of the vertical load: " +
         fit(r.janssen_load);
}

}  // namespace rods
