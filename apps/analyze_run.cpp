#include "analyze_run.hpp"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <sstream>
#include <map>
#include <stdexcept>

#include "checkpoint.hpp"
#include "durable_file.hpp"
#include "hash64.hpp"
#include "hdf5_file.hpp"
#include "run_file.hpp"
#include "run_schema.hpp"
#include "run_lock.hpp"
#include "scene_config.hpp"
#include "state_hash.hpp"
#include "stop_signals.hpp"

namespace rods {

namespace rs = run_schema;

using analysis::Packing;

namespace {

// A stop signal between the steps of an analysis ends it there, with nothing (more) written.
void throwIfStopRequested(const char* where) {
  if (const int sig = stopRequested())
    throw Interrupted(sig, std::string("analysis stopped ") + where + "; the run file is as it was");
}

// A foreign HDF5 file (or a checkpoint) is told apart from a run that did not finish.
void requireRunFile(const h5::File& f, const std::string& path) {
  std::string program;
  try {
    program = f.attributeText(rs::kRoot, rs::kProgram);
  } catch (const std::exception&) {
  }
  if (program == "rods") return;
  bool checkpoint = false;
  try {
    checkpoint = f.attributeText("/", "format") == "rods-checkpoint";
  } catch (const std::exception&) {
  }
  if (checkpoint)
    throw ConfigError("'" + path + "' is a rods checkpoint, not a run file; analyse the run's run.h5 (its folder)");
  throw ConfigError("'" + path + "' is not a rods run file (its root has no attribute program = \"rods\")");
}

const h5::File& requireFinal(const h5::File& f, const std::string& path) {
  requireRunFile(f, path);
  if (!f.exists(rs::kFinal))
    throw std::runtime_error("run file '" + path + "' has no /final state (the run did not finish; rods resume it)");
  return f;
}

// Box width, rho and g from the run's scene.
void setSceneUnits(const h5::File& f, Packing& p) {
  const double d = f.attributeReal(rs::kScene, "particles.aspect_ratio");
  const double width = f.attributeReal(rs::kScene, "box.width");
  p.box_width = width > 0 ? width : 20.0 * d;
  p.density = f.attributeReal(rs::kScene, "model.density");
  p.gravity = f.attributeReal(rs::kScene, "model.gravity");
}

}  // namespace

AveragingRequest parseAveraging(const std::string& text, int threads) {
  AveragingRequest r;
  r.threads = threads;
  if (text == "auto") {
    r.seconds = kDefaultAveragingSeconds;
    r.automatic = true;
    return r;
  }
  if (text == "stored") {
    r.stored = true;
    return r;
  }
  std::size_t used = 0;
  double seconds = NAN;
  try {
    seconds = std::stod(text, &used);
  } catch (const std::exception&) {
  }
  if (used != text.size() || !(seconds >= 0) || !(seconds <= kMaxRequestedAveragingSeconds)) {
    char bound[32];
    std::snprintf(bound, sizeof bound, "%g", kMaxRequestedAveragingSeconds);
    throw ConfigError("averaging '" + text + "': allowed are \"auto\" (windows of 0.2 s, doubling until "
                      "the averaged network balances), \"stored\" (the averaged packing of an earlier "
                      "analysis) or seconds from 0 (no averaging) to " + bound + " (the longest window)");
  }
  r.seconds = seconds;
  return r;
}

std::string finalCheckpointOf(const std::string& path) {
  const h5::File f(path, h5::File::ReadOnly);
  requireFinal(f, path);
  const std::string hash = f.attributeText(rs::kFinal, rs::kStateHash);
  const std::string run_dir = std::filesystem::path(path).parent_path().string();
  const CheckpointFolder folder(run_dir.empty() ? "." : run_dir);
  for (const std::string& file : folder.newestFirst()) {
    try {
      const Checkpoint c = readCheckpoint(file);
      if (hex64(stateHash(c.world)) == hash) return file;
    } catch (const CheckpointError&) {
      continue;  // a damaged older file: keep looking
    }
  }
  throw std::runtime_error("no checkpoint in " + folder.dir() + " holds the final state of " + path +
                           " (state_hash " + hash + "), which time averaging continues; analyse "
                           "without it with --average 0");
}

Packing packingFromRunFile(const std::string& path) {
  const h5::File f(path, h5::File::ReadOnly);
  requireFinal(f, path);
  Packing p;
  setSceneUnits(f, p);
  const std::vector<double> pos = f.readReal(schemaPath(rs::kFinal, rs::kPosition));
  p.theta = f.readReal(schemaPath(rs::kFinal, rs::kTheta));
  p.aspect_ratio = f.readReal(schemaPath(rs::kFinal, rs::kAspectRatio));
  const std::vector<std::uint64_t> ids = f.read<std::uint64_t>(schemaPath(rs::kFinal, rs::kId));
  const std::size_t n = p.theta.size();
  p.x.resize(n);
  p.y.resize(n);
  p.area.resize(n);
  std::map<std::uint64_t, int> index;
  for (std::size_t i = 0; i < n; ++i) {
    p.x[i] = pos[2 * i];
    p.y[i] = pos[2 * i + 1];
    p.area[i] = analysis::rodArea(p.aspect_ratio[i]);
    index[ids[i]] = static_cast<int>(i);
  }
  const auto contacts = [](const char* name) { return schemaPath(rs::kFinalContacts, name); };
  const auto a = f.read<std::uint64_t>(contacts(rs::kContactA)), b = f.read<std::uint64_t>(contacts(rs::kContactB));
  const std::vector<double> point = f.readReal(contacts(rs::kContactPoint)), force = f.readReal(contacts(rs::kContactForce));
  const std::vector<double> overlap = f.readReal(contacts(rs::kContactOverlap));
  // Cohesive scenes also list pairs detected just beyond d_c (docs/model.md); without force they
  // are not contacts.
  const double range = f.attributeReal(rs::kScene, "model.bond_number") > 0
                           ? f.attributeReal(rs::kScene, "model.cohesion_range")
                           : 0.0;
  const auto rod = [&](std::uint64_t id) {  // ids not among the rods are walls
    const auto it = index.find(id);
    return it == index.end() ? -1 : it->second;
  };
  for (std::size_t c = 0; c < a.size(); ++c) {
    const int ia = rod(a[c]), ib = rod(b[c]);
    if (ia < 0 && ib < 0) continue;
    if (overlap[c] < -range && force[2 * c] == 0.0 && force[2 * c + 1] == 0.0) continue;
    // Contacts store the force on a; keep a a rod (walls carry no stress of their own).
    const double sign = ia < 0 ? -1.0 : 1.0;
    p.a.push_back(ia < 0 ? ib : ia);
    p.b.push_back(ia < 0 ? -1 : ib);
    p.px.push_back(point[2 * c]);
    p.py.push_back(point[2 * c + 1]);
    p.fx.push_back(sign * force[2 * c]);
    p.fy.push_back(sign * force[2 * c + 1]);
  }
  analysis::validate(p);
  return p;
}

namespace {

// One CSV file: a header and columns of equal length, replaced atomically.
void writeCsv(const std::string& path, const std::vector<std::string>& names,
              const std::vector<std::vector<double>>& columns) {
  std::ostringstream out;
  for (std::size_t k = 0; k < names.size(); ++k) out << (k ? "," : "") << names[k];
  out << "\n";
  out.precision(10);
  for (std::size_t r = 0; r < columns.front().size(); ++r) {
    for (std::size_t k = 0; k < columns.size(); ++k) out << (k ? "," : "") << columns[k][r];
    out << "\n";
  }
  writeFileAtomically(path, out.str());
}

template <class T>
std::vector<double> reals(const std::vector<T>& v) {
  return std::vector<double>(v.begin(), v.end());
}

// The averaged packing is kept in its own top-level group, tied to /final by its state hash, so
// that a later `--average stored` measures it again without simulating. It is written as soon as
// it is computed (minutes of simulation), and re-analysing (any --average) leaves it alone; only a
// new average replaces it.
const std::string kStoredPacking = rs::kAveragedPacking;

void writeStoredPacking(h5::File& f, const Packing& p, const AveragingReport& r, const std::string& final_hash) {
  const std::string& g = kStoredPacking;
  f.createGroup(g);
  f.setAttribute(g, rs::kStateHash, final_hash);
  const auto attr = [&](const char* name, double v) { f.setAttribute(g, name, v); };
  attr(rs::kAverageSeconds, r.seconds);
  attr(rs::kAverageTotalSeconds, r.total_seconds);
  attr(rs::kAverageKeStart, r.ke_start);
  attr(rs::kAverageKeEnd, r.ke_end);
  attr(rs::kAverageResidualMedian, r.residual_median);
  attr(rs::kAverageResidualP90, r.residual_p90);
  attr(rs::kAverageResidualStartMedian, r.residual_start_median);
  attr(rs::kAverageDisplacementMedian, r.displacement_median);
  f.setAttribute(g, rs::kAverageSteps, static_cast<std::int64_t>(r.steps));
  f.setAttribute(g, rs::kAverageWindows, static_cast<std::int64_t>(r.windows));
  f.write(schemaPath(g, rs::kAveragedX), p.x);
  f.write(schemaPath(g, rs::kAveragedY), p.y);
  f.write(schemaPath(g, rs::kTheta), p.theta);
  f.write(schemaPath(g, rs::kAspectRatio), p.aspect_ratio);
  f.write(schemaPath(g, rs::kAveragedContactA), std::vector<std::int32_t>(p.a.begin(), p.a.end()));
  f.write(schemaPath(g, rs::kAveragedContactB), std::vector<std::int32_t>(p.b.begin(), p.b.end()));
  std::vector<double> point, force;
  for (int c = 0; c < p.contactCount(); ++c) {
    point.insert(point.end(), {p.px[c], p.py[c]});
    force.insert(force.end(), {p.fx[c], p.fy[c]});
  }
  f.write(schemaPath(g, rs::kAveragedContactPoint), point, 2);
  f.write(schemaPath(g, rs::kAveragedContactForce), force, 2);
}

Packing readStoredPacking(const h5::File& f, const std::string& path, AveragingReport& r) {
  const std::string& g = kStoredPacking;
  if (!f.exists(g))
    throw std::runtime_error("run file '" + path + "' has no stored averaged packing (" + g + "); "
                             "analyse it with --average auto first");
  if (f.attributeText(g, rs::kStateHash) != f.attributeText(rs::kFinal, rs::kStateHash))
    throw std::runtime_error("the averaged packing stored in '" + path + "' belongs to another final state "
                             "(the run was continued); analyse it with --average auto");
  r.seconds = f.attributeReal(g, rs::kAverageSeconds);
  r.total_seconds = f.attributeReal(g, rs::kAverageTotalSeconds);
  r.ke_start = f.attributeReal(g, rs::kAverageKeStart);
  r.ke_end = f.attributeReal(g, rs::kAverageKeEnd);
  r.residual_median = f.attributeReal(g, rs::kAverageResidualMedian);
  r.residual_p90 = f.attributeReal(g, "residual_p90");
  r.residual_start_median = f.attributeReal(g, rs::kAverageResidualStartMedian);
  r.displacement_median = f.attributeReal(g, rs::kAverageDisplacementMedian);
  r.steps = static_cast<std::uint64_t>(f.attributeInt(g, rs::kAverageSteps));
  r.windows = static_cast<int>(f.attributeInt(g, rs::kAverageWindows));
  Packing p;
  setSceneUnits(f, p);
  p.x = f.readReal(schemaPath(g, rs::kAveragedX));
  p.y = f.readReal(schemaPath(g, rs::kAveragedY));
  p.theta = f.readReal(schemaPath(g, rs::kTheta));
  p.aspect_ratio = f.readReal(schemaPath(g, rs::kAspectRatio));
  for (double d : p.aspect_ratio) p.area.push_back(analysis::rodArea(d));
  const auto a = f.read<std::int32_t>(schemaPath(g, rs::kAveragedContactA));
  const auto b = f.read<std::int32_t>(schemaPath(g, rs::kAveragedContactB));
  p.a.assign(a.begin(), a.end());
  p.b.assign(b.begin(), b.end());
  const std::vector<double> point = f.readReal(schemaPath(g, rs::kAveragedContactPoint));
  const std::vector<double> force = f.readReal(schemaPath(g, rs::kAveragedContactForce));
  if (b.size() != a.size() || point.size() != 2 * a.size() || force.size() != 2 * a.size())
    throw std::runtime_error("the averaged packing stored in '" + path + "' is damaged (its contact datasets "
                             "differ in length); analyse the run with --average auto");
  for (std::size_t c = 0; c < a.size(); ++c) {
    p.px.push_back(point[2 * c]);
    p.py.push_back(point[2 * c + 1]);
    p.fx.push_back(force[2 * c]);
    p.fy.push_back(force[2 * c + 1]);
  }
  r.contacts = p.contactCount();
  analysis::validate(p);
  return p;
}

// The packing to measure: the stored average, a new average of the final state (stored at once),
// or the final state as it is.
Packing packingToAnalyse(const std::string& path, const AveragingRequest& averaging, AveragingReport& report) {
  Packing p;
  if (averaging.stored) {
    const h5::File f(path, h5::File::ReadOnly);
    requireFinal(f, path);
    p = readStoredPacking(f, path, report);
  } else if (averaging.seconds > 0) {
    Checkpoint c = readCheckpoint(finalCheckpointOf(path));
    p = averaging.automatic ? balancedAveragedPacking(c.world, averaging.seconds, kMaxAveragingWindow,
                                                      kAveragingTolerance, averaging.threads, report,
                                                      averaging.on_window)
                            : averagedPacking(c.world, averaging.seconds, averaging.threads, report);
    std::string final_hash;
    {
      const h5::File f(path, h5::File::ReadOnly);
      setSceneUnits(f, p);
      final_hash = f.attributeText(rs::kFinal, rs::kStateHash);
    }
    analysis::validate(p);
    // Stored at once (minutes of simulation), before the analysis that may still fail.
    const std::uint64_t bytes = 8 * (4 * std::uint64_t(p.rodCount()) + 5 * std::uint64_t(p.contactCount())) + 65536;
    requireRoomToRewrite(path, bytes);
    throwIfStopRequested("before storing the averaged packing");
    RunFile::rewriteGroups(path, {kStoredPacking},
                           [&](h5::File& f) { writeStoredPacking(f, p, report, final_hash); },
                           [&](const h5::File& f) {
                             if (f.length(schemaPath(kStoredPacking, rs::kAveragedX)) != p.x.size() ||
                                 f.length(schemaPath(kStoredPacking, rs::kAveragedContactA)) != p.a.size())
                               throw std::runtime_error("the stored averaged packing did not read back whole");
                           });
  } else {
    p = packingFromRunFile(path);
  }
  return p;
}

// The coarse-grained field's pressure at the pressure profile's depths (NaN when not computed).
std::vector<double> fieldAtProfile(const analysis::AnalysisResult& r, const Packing& p) {
  // Averaged per RVE row, beside the RVE pressure.
  std::vector<double> field_row(r.rve.ny, r.field.sigma.empty() ? NAN : 0.0);
  if (!r.field.sigma.empty()) {
    for (int iy = 0; iy < r.rve.ny; ++iy)
      for (int ix = 0; ix < r.rve.nx; ++ix) {
        const int k = iy * r.rve.nx + ix;
        field_row[iy] += 0.5 * r.field_vs_rve.field_mean[k].trace();
      }
    for (double& v : field_row) v /= std::max(1, r.rve.nx);
  }
  // pressureProfile keeps the rows that hold rods; match the field rows by depth.
  std::vector<double> field_at_profile;
  for (double x : r.pressure.depth) {
    int best = 0;
    for (int iy = 0; iy < r.rve.ny; ++iy)
      if (std::abs(r.rve.depth(iy) / p.box_width - x) < std::abs(r.rve.depth(best) / p.box_width - x)) best = iy;
    field_at_profile.push_back(field_row.empty() ? NAN : field_row[best]);  // no RVE rows: NaN
  }
  return field_at_profile;
}

// The scene keys /analysis repeats.
struct AnalysedScene {
  double bond_number = 0, friction = 0;
  std::int64_t seed = 0;
};

AnalysedScene analysedScene(const std::string& path) {
  const h5::File f(path, h5::File::ReadOnly);
  return {f.attributeReal(rs::kScene, "model.bond_number"), f.attributeReal(rs::kScene, "model.friction"),
          f.attributeInt(rs::kScene, "run.seed")};
}

// The /analysis group (docs/output.md) of one analysis.
void writeAnalysisGroup(h5::File& f, const analysis::AnalysisResult& r, const Packing& p, const AnalysedScene& scene,
                        bool averaged, const AveragingReport& report, const std::vector<double>& field_at_profile) {
  f.createGroup(rs::kAnalysis);
  const auto attr = [&](const char* name, double v) { f.setAttribute(rs::kAnalysis, name, v); };
  attr(rs::kAnalysisAspectRatio, r.mean_aspect_ratio);
  attr(rs::kAnalysisBondNumber, scene.bond_number);
  attr(rs::kAnalysisFriction, scene.friction);
  f.setAttribute(rs::kAnalysis, rs::kAnalysisRods, static_cast<std::int64_t>(p.rodCount()));
  f.setAttribute(rs::kAnalysis, rs::kAnalysisSeed, scene.seed);
  attr(rs::kAnalysisYMax, r.y_max);
  attr(rs::kAnalysisBoxWidth, p.box_width);
  attr(rs::kAnalysisBulkFraction, r.bulk_fraction);
  attr(rs::kAnalysisBulkX0, r.bulk.x0);
  attr(rs::kAnalysisBulkY0, r.bulk.y0);
  attr(rs::kAnalysisBulkX1, r.bulk.x1);
  attr(rs::kAnalysisBulkY1, r.bulk.y1);
  attr(rs::kAnalysisStressUnit, analysis::stressUnit(p));
  // 0: the instantaneous /final state; otherwise the Hann-weighted window that was averaged.
  attr(rs::kAnalysisAverageSeconds, averaged ? report.seconds : 0.0);
  if (averaged) {
    f.setAttribute(rs::kAnalysis, rs::kAnalysisAverageSteps, static_cast<std::int64_t>(report.steps));
    f.setAttribute(rs::kAnalysis, rs::kAnalysisAverageWindows, static_cast<std::int64_t>(report.windows));
    attr(rs::kAnalysisAverageTotalSeconds, report.total_seconds);
    attr(rs::kAnalysisAverageDisplacementMedian, report.displacement_median);
    attr(rs::kAnalysisAverageKeStart, report.ke_start);
    attr(rs::kAnalysisAverageKeEnd, report.ke_end);
    attr(rs::kAnalysisForceResidualMedian, report.residual_median);
    attr(rs::kAnalysisForceResidualInstantaneousMedian, report.residual_start_median);
    attr(rs::kAnalysisForceResidualP90, report.residual_p90);
  }
  const auto fitAttributes = [&](const std::string& prefix, const analysis::JanssenFit& fit) {
    attr((prefix + rs::kFitSigmaM).c_str(), fit.sigma_m);
    attr((prefix + rs::kFitSigmaMError).c_str(), fit.sigma_m_error);
    attr((prefix + rs::kFitHS).c_str(), fit.h_s);
    attr((prefix + rs::kFitHSError).c_str(), fit.h_s_error);
    f.setAttribute(rs::kAnalysis, prefix + rs::kFitConverged, static_cast<std::int64_t>(fit.converged));
    f.setAttribute(rs::kAnalysis, prefix + rs::kFitPoints, static_cast<std::int64_t>(fit.points));
  };
  fitAttributes(rs::kJanssenPrefix, r.janssen);
  fitAttributes(rs::kJanssenLoadPrefix, r.janssen_load);
  f.write(schemaPath(rs::kAnalysis, rs::kDensityHeight), r.density.y_centre);
  f.write(schemaPath(rs::kAnalysis, rs::kDensityFraction), r.density.fraction);
  f.write(schemaPath(rs::kAnalysis, rs::kOrientationTheta), r.orientation.centre);
  f.write(schemaPath(rs::kAnalysis, rs::kOrientationDensity), r.orientation.density);
  f.write(schemaPath(rs::kAnalysis, rs::kCorrelationR), r.q.r);
  f.write(schemaPath(rs::kAnalysis, rs::kCorrelationQ), r.q.q);
  f.write(schemaPath(rs::kAnalysis, rs::kCorrelationPairs), reals(r.q.pairs));
  f.write(schemaPath(rs::kAnalysis, rs::kPrincipalPhi), r.principal_direction.centre);
  f.write(schemaPath(rs::kAnalysis, rs::kPrincipalDensity), r.principal_direction.density);
  f.write(schemaPath(rs::kAnalysis, rs::kPressureDepth), r.pressure.depth);
  f.write(schemaPath(rs::kAnalysis, rs::kPressurePressure), r.pressure.pressure);
  f.write(schemaPath(rs::kAnalysis, rs::kPressureRods), reals(r.pressure.rods));
  f.write(schemaPath(rs::kAnalysis, rs::kPressureField), field_at_profile);
  f.write(schemaPath(rs::kAnalysis, rs::kLoadDepth), r.load.depth);
  f.write(schemaPath(rs::kAnalysis, rs::kLoadVerticalStress), r.load.vertical_stress);
  f.write(schemaPath(rs::kAnalysis, rs::kLoadWeight), r.load.weight);
  f.write(schemaPath(rs::kAnalysis, rs::kLoadWallSupport), r.load.wall_support);
  f.write(schemaPath(rs::kAnalysis, rs::kLoadRodsAbove), reals(r.load.rods_above));
  f.write(schemaPath(rs::kAnalysis, rs::kWallDepth), r.load.band_depth);
  f.write(schemaPath(rs::kAnalysis, rs::kWallNormalStress), r.load.wall_normal_stress);
  f.write(schemaPath(rs::kAnalysis, rs::kWallShearStress), r.load.wall_shear_stress);
  std::vector<double> sigma, major, minor, phi;
  for (std::size_t i = 0; i < r.particle_stress.sigma.size(); ++i) {
    const analysis::Tensor2& t = r.particle_stress.sigma[i];
    sigma.insert(sigma.end(), {t(0, 0), t(0, 1), t(1, 0), t(1, 1)});
    major.push_back(r.particle_stress.principal[i].major);
    minor.push_back(r.particle_stress.principal[i].minor);
    phi.push_back(r.particle_stress.principal[i].phi);
  }
  f.write(schemaPath(rs::kAnalysis, rs::kParticleStressSigma), sigma, 4);
  f.write(schemaPath(rs::kAnalysis, rs::kParticleStressMajor), major);
  f.write(schemaPath(rs::kAnalysis, rs::kParticleStressMinor), minor);
  f.write(schemaPath(rs::kAnalysis, rs::kParticleStressPhi), phi);
}

// The analysis as CSV files in `dir` (docs/output.md).
void writeAnalysisCsvs(const std::string& dir, const analysis::AnalysisResult& r, const AnalyzeSummary& s,
                       const AveragingReport& report, const std::vector<double>& field_at_profile) {
  writeCsv(dir + "/density.csv", {"height_over_ymax", "area_fraction"}, {r.density.y_centre, r.density.fraction});
  writeCsv(dir + "/orientation.csv", {"theta", "f"}, {r.orientation.centre, r.orientation.density});
  writeCsv(dir + "/correlation.csv", {"r", "Q", "pairs"}, {r.q.r, r.q.q, reals(r.q.pairs)});
  writeCsv(dir + "/principal.csv", {"phi", "P"}, {r.principal_direction.centre, r.principal_direction.density});
  writeCsv(dir + "/pressure.csv", {"depth_over_W", "pressure_rve", "rods", "pressure_field"},
           {r.pressure.depth, r.pressure.pressure, reals(r.pressure.rods), field_at_profile});
  writeCsv(dir + "/load.csv", {"depth_over_W", "vertical_stress", "weight", "wall_support", "rods_above"},
           {r.load.depth, r.load.vertical_stress, r.load.weight, r.load.wall_support, reals(r.load.rods_above)});
  writeCsv(dir + "/wall.csv", {"depth_over_W", "wall_normal_stress", "wall_shear_stress"},
           {r.load.band_depth, r.load.wall_normal_stress, r.load.wall_shear_stress});
  writeCsv(dir + "/summary.csv",
           {"aspect_ratio", "bond_number", "rods", "bulk_fraction", "sigma_m", "sigma_m_error", "h_s_over_W",
            "h_s_error", "janssen_converged", "load_sigma_m", "load_sigma_m_error", "load_h_s_over_W",
            "load_h_s_error", "load_janssen_converged", "average_seconds", "force_residual_median"},
           {{s.aspect_ratio}, {s.bond_number}, {double(s.rods)}, {s.bulk_fraction}, {r.janssen.sigma_m},
            {r.janssen.sigma_m_error}, {r.janssen.h_s}, {r.janssen.h_s_error}, {double(r.janssen.converged)},
            {r.janssen_load.sigma_m}, {r.janssen_load.sigma_m_error}, {r.janssen_load.h_s},
            {r.janssen_load.h_s_error}, {double(r.janssen_load.converged)},
            {s.averaged ? report.seconds : 0.0}, {s.averaged ? report.residual_median : NAN}});
}

}  // namespace

AnalyzeSummary analyzeRunFile(const std::string& path, const analysis::AnalysisOptions& options,
                              const AveragingRequest& averaging) {
  const std::string folder = parentFolder(path);
  const RunLock lock(folder, "analyze");
  std::string not_settled;
  {
    std::unique_ptr<h5::File> f;
    try {
      f = std::make_unique<h5::File>(path, h5::File::ReadOnly);
    } catch (const std::exception& e) {
      throw ConfigError(std::string(e.what()) + "; rods analyze takes a run file (RUN/run.h5) or a run folder");
    }
    requireFinal(*f, path);
    if (const Settlement st = readSettlement(*f); !st.settled) not_settled = st.describe();
  }
  AveragingReport report;
  const bool averaged = averaging.stored || averaging.seconds > 0;
  const Packing p = packingToAnalyse(path, averaging, report);

  const analysis::AnalysisResult r = analysis::analyzePacking(p, options);
  const std::vector<double> field_at_profile = fieldAtProfile(r, p);
  const AnalysedScene scene = analysedScene(path);
  const std::uint64_t bytes = 8 * (12 * std::uint64_t(p.rodCount()) + 64 * std::uint64_t(r.q.r.size())) + 262144;
  const auto write = [&](h5::File& f) { writeAnalysisGroup(f, r, p, scene, averaged, report, field_at_profile); };
  // The previous analysis (or none) stays until this one is complete and checked.
  requireRoomToRewrite(path, bytes);
  throwIfStopRequested("before writing /analysis");
  RunFile::rewriteGroups(path, {rs::kAnalysis}, write, [&](const h5::File& f) {
    if (f.attributeInt(rs::kAnalysis, rs::kAnalysisRods) != p.rodCount() ||
        f.length(schemaPath(rs::kAnalysis, rs::kParticleStressPhi)) != r.particle_stress.sigma.size())
      throw std::runtime_error("the new /analysis did not read back whole");
  });

  AnalyzeSummary s;
  s.aspect_ratio = r.mean_aspect_ratio;
  s.bond_number = scene.bond_number;
  s.rods = p.rodCount();
  s.bulk_fraction = r.bulk_fraction;
  s.janssen = r.janssen;
  s.janssen_load = r.janssen_load;
  s.averaged = averaged;
  s.averaging = report;
  s.not_settled = not_settled;
  s.csv_dir = (std::filesystem::path(path).parent_path() / "analysis").string();
  std::filesystem::create_directories(s.csv_dir);
  writeAnalysisCsvs(s.csv_dir, r, s, report, field_at_profile);
  return s;
}

}  // namespace rods
