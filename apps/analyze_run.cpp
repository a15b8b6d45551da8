#include "analyze_run.hpp"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <sstream>
#include <map>
#include <stdexcept>

#include "analysis_record.hpp"
#include "checkpoint.hpp"
#include "checkpoint_schema.hpp"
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
    checkpoint = f.attributeText(checkpoint_schema::kRoot, checkpoint_schema::kFormat) == checkpoint_schema::kFormatName;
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
      if (hex64(stateHash(c.world, c.contacts)) == hash) return file;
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
  r.residual_p90 = f.attributeReal(g, rs::kAverageResidualP90);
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
    p = averaging.automatic ? balancedAveragedPacking(c.world, c.contacts, averaging.seconds, kMaxAveragingWindow,
                                                      kAveragingTolerance, averaging.threads, report,
                                                      averaging.on_window)
                            : averagedPacking(c.world, c.contacts, averaging.seconds, averaging.threads, report);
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

JanssenFitRecord fitRecord(const analysis::JanssenFit& fit) {
  return {fit.sigma_m, fit.sigma_m_error, fit.h_s, fit.h_s_error, fit.converged, fit.points};
}

// The histograms against height and angle, and the orientation correlation.
void recordProfiles(AnalysisRecord& a, const analysis::AnalysisResult& r) {
  a.density_height = r.density.y_centre;
  a.density_fraction = r.density.fraction;
  a.orientation_theta = r.orientation.centre;
  a.orientation_density = r.orientation.density;
  a.principal_phi = r.principal_direction.centre;
  a.principal_density = r.principal_direction.density;
  a.correlation_r = r.q.r;
  a.correlation_q = r.q.q;
  a.correlation_pairs = reals(r.q.pairs);
}

// The RVE pressure against depth, with the coarse-grained field's beside it.
void recordPressure(AnalysisRecord& a, const analysis::PressureProfile& pressure,
                    const std::vector<double>& field_at_profile) {
  a.pressure_depth = pressure.depth;
  a.pressure_pressure = pressure.pressure;
  a.pressure_rods = reals(pressure.rods);
  a.pressure_field = field_at_profile;
}

// The vertical load across lines, and the walls' stresses in bands of depth.
void recordLoad(AnalysisRecord& a, const analysis::LoadProfile& load) {
  a.load_depth = load.depth;
  a.load_vertical_stress = load.vertical_stress;
  a.load_weight = load.weight;
  a.load_wall_support = load.wall_support;
  a.load_rods_above = reals(load.rods_above);
  a.wall_depth = load.band_depth;
  a.wall_normal_stress = load.wall_normal_stress;
  a.wall_shear_stress = load.wall_shear_stress;
}

// The /analysis record (docs/output.md) of one analysis; `report` is empty when not averaged.
AnalysisRecord recordOf(const analysis::AnalysisResult& r, const Packing& p, const AnalysedScene& scene,
                        const AveragingReport& report, const std::vector<double>& field_at_profile) {
  AnalysisRecord a;
  a.aspect_ratio = r.mean_aspect_ratio;
  a.bond_number = scene.bond_number;
  a.friction = scene.friction;
  a.rods = p.rodCount();
  a.seed = scene.seed;
  a.y_max = r.y_max;
  a.box_width = p.box_width;
  a.bulk_fraction = r.bulk_fraction;
  a.bulk_x0 = r.bulk.x0;
  a.bulk_y0 = r.bulk.y0;
  a.bulk_x1 = r.bulk.x1;
  a.bulk_y1 = r.bulk.y1;
  a.stress_unit = analysis::stressUnit(p);
  a.averaging = report;
  a.janssen = fitRecord(r.janssen);
  a.janssen_load = fitRecord(r.janssen_load);
  recordProfiles(a, r);
  recordPressure(a, r.pressure, field_at_profile);
  recordLoad(a, r.load);
  for (std::size_t i = 0; i < r.particle_stress.sigma.size(); ++i) {
    const analysis::Tensor2& t = r.particle_stress.sigma[i];
    a.particle_stress_sigma.insert(a.particle_stress_sigma.end(), {t(0, 0), t(0, 1), t(1, 0), t(1, 1)});
    a.particle_stress_major.push_back(r.particle_stress.principal[i].major);
    a.particle_stress_minor.push_back(r.particle_stress.principal[i].minor);
    a.particle_stress_phi.push_back(r.particle_stress.principal[i].phi);
  }
  return a;
}

// The analysis as CSV files in `dir` (docs/output.md).
void writeAnalysisCsvs(const std::string& dir, const AnalysisRecord& a) {
  writeCsv(dir + "/density.csv", {"height_over_ymax", "area_fraction"}, {a.density_height, a.density_fraction});
  writeCsv(dir + "/orientation.csv", {"theta", "f"}, {a.orientation_theta, a.orientation_density});
  writeCsv(dir + "/correlation.csv", {"r", "Q", "pairs"}, {a.correlation_r, a.correlation_q, a.correlation_pairs});
  writeCsv(dir + "/principal.csv", {"phi", "P"}, {a.principal_phi, a.principal_density});
  writeCsv(dir + "/pressure.csv", {"depth_over_W", "pressure_rve", "rods", "pressure_field"},
           {a.pressure_depth, a.pressure_pressure, a.pressure_rods, a.pressure_field});
  writeCsv(dir + "/load.csv", {"depth_over_W", "vertical_stress", "weight", "wall_support", "rods_above"},
           {a.load_depth, a.load_vertical_stress, a.load_weight, a.load_wall_support, a.load_rods_above});
  writeCsv(dir + "/wall.csv", {"depth_over_W", "wall_normal_stress", "wall_shear_stress"},
           {a.wall_depth, a.wall_normal_stress, a.wall_shear_stress});
  writeCsv(dir + "/summary.csv",
           {"aspect_ratio", "bond_number", "rods", "bulk_fraction", "sigma_m", "sigma_m_error", "h_s_over_W",
            "h_s_error", "janssen_converged", "load_sigma_m", "load_sigma_m_error", "load_h_s_over_W",
            "load_h_s_error", "load_janssen_converged", "average_seconds", "force_residual_median"},
           {{a.aspect_ratio}, {a.bond_number}, {double(a.rods)}, {a.bulk_fraction}, {a.janssen.sigma_m},
            {a.janssen.sigma_m_error}, {a.janssen.h_s}, {a.janssen.h_s_error}, {double(a.janssen.converged)},
            {a.janssen_load.sigma_m}, {a.janssen_load.sigma_m_error}, {a.janssen_load.h_s},
            {a.janssen_load.h_s_error}, {double(a.janssen_load.converged)},
            {a.averaging.seconds}, {a.averaged() ? a.averaging.residual_median : NAN}});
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
  const Packing p = packingToAnalyse(path, averaging, report);

  const analysis::AnalysisResult r = analysis::analyzePacking(p, options);
  AnalyzeSummary s;
  static_cast<AnalysisRecord&>(s) = recordOf(r, p, analysedScene(path), report, fieldAtProfile(r, p));
  const std::uint64_t bytes = 8 * (12 * std::uint64_t(p.rodCount()) + 64 * std::uint64_t(r.q.r.size())) + 262144;
  // The previous analysis (or none) stays until this one is complete and checked.
  requireRoomToRewrite(path, bytes);
  throwIfStopRequested("before writing /analysis");
  RunFile::rewriteGroups(path, {rs::kAnalysis}, [&](h5::File& f) { writeAnalysisRecord(f, s); },
                         [&](const h5::File& f) {
                           if (f.attributeInt(rs::kAnalysis, rs::kAnalysisRods) != p.rodCount() ||
                               f.length(schemaPath(rs::kAnalysis, rs::kParticleStressPhi)) !=
                                   r.particle_stress.sigma.size())
                             throw std::runtime_error("the new /analysis did not read back whole");
                         });

  s.not_settled = not_settled;
  s.csv_dir = (std::filesystem::path(path).parent_path() / "analysis").string();
  std::filesystem::create_directories(s.csv_dir);
  writeAnalysisCsvs(s.csv_dir, s);
  return s;
}

}  // namespace rods
