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
#include "run_lock.hpp"
#include "scene_config.hpp"
#include "state_hash.hpp"
#include "stop_signals.hpp"

namespace rods {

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
    program = f.attributeText("/", "program");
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
  if (!f.exists("/final"))
    throw std::runtime_error("run file '" + path + "' has no /final state (the run did not finish; rods resume it)");
  return f;
}

// Box width, rho and g from the run's scene.
void setSceneUnits(const h5::File& f, Packing& p) {
  const double d = f.attributeReal("/scene", "particles.aspect_ratio");
  const double width = f.attributeReal("/scene", "box.width");
  p.box_width = width > 0 ? width : 20.0 * d;
  p.density = f.attributeReal("/scene", "model.density");
  p.gravity = f.attributeReal("/scene", "model.gravity");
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
  const std::string hash = f.attributeText("/final", "state_hash");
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
  const std::vector<double> pos = f.readReal("/final/position");
  p.theta = f.readReal("/final/theta");
  p.aspect_ratio = f.readReal("/final/aspect_ratio");
  const std::vector<std::uint64_t> ids = f.read<std::uint64_t>("/final/id");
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
  const auto a = f.read<std::uint64_t>("/final/contacts/a"), b = f.read<std::uint64_t>("/final/contacts/b");
  const std::vector<double> point = f.readReal("/final/contacts/point"), force = f.readReal("/final/contacts/force");
  const std::vector<double> overlap = f.readReal("/final/contacts/overlap");
  // Cohesive scenes also list pairs detected just beyond d_c (docs/model.md); without force they
  // are not contacts.
  const double range = f.attributeReal("/scene", "model.bond_number") > 0
                           ? f.attributeReal("/scene", "model.cohesion_range")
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
const std::string kStoredPacking = "/averaged_packing";

void writeStoredPacking(h5::File& f, const Packing& p, const AveragingReport& r, const std::string& final_hash) {
  const std::string& g = kStoredPacking;
  f.createGroup(g);
  f.setAttribute(g, "state_hash", final_hash);
  const auto attr = [&](const char* name, double v) { f.setAttribute(g, name, v); };
  attr("seconds", r.seconds);
  attr("total_seconds", r.total_seconds);
  attr("ke_start", r.ke_start);
  attr("ke_end", r.ke_end);
  attr("residual_median", r.residual_median);
  attr("residual_p90", r.residual_p90);
  attr("residual_start_median", r.residual_start_median);
  attr("displacement_median", r.displacement_median);
  f.setAttribute(g, "steps", static_cast<std::int64_t>(r.steps));
  f.setAttribute(g, "windows", static_cast<std::int64_t>(r.windows));
  f.write(g + "/x", p.x);
  f.write(g + "/y", p.y);
  f.write(g + "/theta", p.theta);
  f.write(g + "/aspect_ratio", p.aspect_ratio);
  f.write(g + "/contact_a", std::vector<std::int32_t>(p.a.begin(), p.a.end()));
  f.write(g + "/contact_b", std::vector<std::int32_t>(p.b.begin(), p.b.end()));
  std::vector<double> point, force;
  for (int c = 0; c < p.contactCount(); ++c) {
    point.insert(point.end(), {p.px[c], p.py[c]});
    force.insert(force.end(), {p.fx[c], p.fy[c]});
  }
  f.write(g + "/contact_point", point, 2);
  f.write(g + "/contact_force", force, 2);
}

Packing readStoredPacking(const h5::File& f, const std::string& path, AveragingReport& r) {
  const std::string& g = kStoredPacking;
  if (!f.exists(g))
    throw std::runtime_error("run file '" + path + "' has no stored averaged packing (" + g + "); "
                             "analyse it with --average auto first");
  if (f.attributeText(g, "state_hash") != f.attributeText("/final", "state_hash"))
    throw std::runtime_error("the averaged packing stored in '" + path + "' belongs to another final state "
                             "(the run was continued); analyse it with --average auto");
  r.seconds = f.attributeReal(g, "seconds");
  r.total_seconds = f.attributeReal(g, "total_seconds");
  r.ke_start = f.attributeReal(g, "ke_start");
  r.ke_end = f.attributeReal(g, "ke_end");
  r.residual_median = f.attributeReal(g, "residual_median");
  r.residual_p90 = f.attributeReal(g, "residual_p90");
  r.residual_start_median = f.attributeReal(g, "residual_start_median");
  r.displacement_median = f.attributeReal(g, "displacement_median");
  r.steps = static_cast<std::uint64_t>(f.attributeInt(g, "steps"));
  r.windows = static_cast<int>(f.attributeInt(g, "windows"));
  Packing p;
  setSceneUnits(f, p);
  p.x = f.readReal(g + "/x");
  p.y = f.readReal(g + "/y");
  p.theta = f.readReal(g + "/theta");
  p.aspect_ratio = f.readReal(g + "/aspect_ratio");
  for (double d : p.aspect_ratio) p.area.push_back(analysis::rodArea(d));
  const auto a = f.read<std::int32_t>(g + "/contact_a"), b = f.read<std::int32_t>(g + "/contact_b");
  p.a.assign(a.begin(), a.end());
  p.b.assign(b.begin(), b.end());
  const std::vector<double> point = f.readReal(g + "/contact_point"), force = f.readReal(g + "/contact_force");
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
  Packing p;
  const bool averaged = averaging.stored || averaging.seconds > 0;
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
      final_hash = f.attributeText("/final", "state_hash");
    }
    analysis::validate(p);
    // Stored at once (minutes of simulation), before the analysis that may still fail.
    const std::uint64_t bytes = 8 * (4 * std::uint64_t(p.rodCount()) + 5 * std::uint64_t(p.contactCount())) + 65536;
    requireRoomToRewrite(path, bytes);
    throwIfStopRequested("before storing the averaged packing");
    RunFile::rewriteGroups(path, {kStoredPacking},
                           [&](h5::File& f) { writeStoredPacking(f, p, report, final_hash); },
                           [&](const h5::File& f) {
                             if (f.length(kStoredPacking + "/x") != p.x.size() ||
                                 f.length(kStoredPacking + "/contact_a") != p.a.size())
                               throw std::runtime_error("the stored averaged packing did not read back whole");
                           });
  } else {
    p = packingFromRunFile(path);
  }
  const analysis::AnalysisResult r = analysis::analyzePacking(p, options);

  // The coarse-grained field's pressure averaged per RVE row, beside the RVE pressure.
  // (NaN when the field was not computed.)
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

  double bond_number = 0, friction = 0;
  std::int64_t seed = 0;
  {
    const h5::File f(path, h5::File::ReadOnly);
    bond_number = f.attributeReal("/scene", "model.bond_number");
    friction = f.attributeReal("/scene", "model.friction");
    seed = f.attributeInt("/scene", "run.seed");
  }
  const std::uint64_t bytes = 8 * (12 * std::uint64_t(p.rodCount()) + 64 * std::uint64_t(r.q.r.size())) + 262144;
  const auto write = [&](h5::File& f) {
  f.createGroup("/analysis");
  const auto attr = [&](const char* name, double v) { f.setAttribute("/analysis", name, v); };
  attr("aspect_ratio", r.mean_aspect_ratio);
  attr("bond_number", bond_number);
  attr("friction", friction);
  f.setAttribute("/analysis", "rods", static_cast<std::int64_t>(p.rodCount()));
  f.setAttribute("/analysis", "seed", seed);
  attr("y_max", r.y_max);
  attr("box_width", p.box_width);
  attr("bulk_fraction", r.bulk_fraction);
  attr("bulk_x0", r.bulk.x0);
  attr("bulk_y0", r.bulk.y0);
  attr("bulk_x1", r.bulk.x1);
  attr("bulk_y1", r.bulk.y1);
  attr("stress_unit", analysis::stressUnit(p));
  // 0: the instantaneous /final state; otherwise the Hann-weighted window that was averaged.
  attr("average_seconds", averaged ? report.seconds : 0.0);
  if (averaged) {
    f.setAttribute("/analysis", "average_steps", static_cast<std::int64_t>(report.steps));
    f.setAttribute("/analysis", "average_windows", static_cast<std::int64_t>(report.windows));
    attr("average_total_seconds", report.total_seconds);
    attr("average_displacement_median", report.displacement_median);
    attr("average_ke_start", report.ke_start);
    attr("average_ke_end", report.ke_end);
    attr("force_residual_median", report.residual_median);
    attr("force_residual_instantaneous_median", report.residual_start_median);
    attr("force_residual_p90", report.residual_p90);
  }
  const auto fitAttributes = [&](const std::string& prefix, const analysis::JanssenFit& fit) {
    attr((prefix + "sigma_m").c_str(), fit.sigma_m);
    attr((prefix + "sigma_m_error").c_str(), fit.sigma_m_error);
    attr((prefix + "h_s").c_str(), fit.h_s);
    attr((prefix + "h_s_error").c_str(), fit.h_s_error);
    f.setAttribute("/analysis", prefix + "converged", static_cast<std::int64_t>(fit.converged));
    f.setAttribute("/analysis", prefix + "points", static_cast<std::int64_t>(fit.points));
  };
  fitAttributes("janssen_", r.janssen);
  fitAttributes("janssen_load_", r.janssen_load);
  f.write("/analysis/density/height", r.density.y_centre);
  f.write("/analysis/density/fraction", r.density.fraction);
  f.write("/analysis/orientation/theta", r.orientation.centre);
  f.write("/analysis/orientation/density", r.orientation.density);
  f.write("/analysis/correlation/r", r.q.r);
  f.write("/analysis/correlation/q", r.q.q);
  f.write("/analysis/correlation/pairs", reals(r.q.pairs));
  f.write("/analysis/principal/phi", r.principal_direction.centre);
  f.write("/analysis/principal/density", r.principal_direction.density);
  f.write("/analysis/pressure/depth", r.pressure.depth);
  f.write("/analysis/pressure/pressure", r.pressure.pressure);
  f.write("/analysis/pressure/rods", reals(r.pressure.rods));
  f.write("/analysis/pressure/field", field_at_profile);
  f.write("/analysis/load/depth", r.load.depth);
  f.write("/analysis/load/vertical_stress", r.load.vertical_stress);
  f.write("/analysis/load/weight", r.load.weight);
  f.write("/analysis/load/wall_support", r.load.wall_support);
  f.write("/analysis/load/rods_above", reals(r.load.rods_above));
  f.write("/analysis/wall/depth", r.load.band_depth);
  f.write("/analysis/wall/normal_stress", r.load.wall_normal_stress);
  f.write("/analysis/wall/shear_stress", r.load.wall_shear_stress);
  std::vector<double> sigma, major, minor, phi;
  for (std::size_t i = 0; i < r.particle_stress.sigma.size(); ++i) {
    const analysis::Tensor2& t = r.particle_stress.sigma[i];
    sigma.insert(sigma.end(), {t(0, 0), t(0, 1), t(1, 0), t(1, 1)});
    major.push_back(r.particle_stress.principal[i].major);
    minor.push_back(r.particle_stress.principal[i].minor);
    phi.push_back(r.particle_stress.principal[i].phi);
  }
  f.write("/analysis/particle_stress/sigma", sigma, 4);
  f.write("/analysis/particle_stress/major", major);
  f.write("/analysis/particle_stress/minor", minor);
  f.write("/analysis/particle_stress/phi", phi);
  };
  // The previous analysis (or none) stays until this one is complete and checked.
  requireRoomToRewrite(path, bytes);
  throwIfStopRequested("before writing /analysis");
  RunFile::rewriteGroups(path, {"/analysis"}, write, [&](const h5::File& f) {
    if (f.attributeInt("/analysis", "rods") != p.rodCount() ||
        f.length("/analysis/particle_stress/phi") != r.particle_stress.sigma.size())
      throw std::runtime_error("the new /analysis did not read back whole");
  });

  AnalyzeSummary s;
  s.aspect_ratio = r.mean_aspect_ratio;
  s.bond_number = bond_number;
  s.rods = p.rodCount();
  s.bulk_fraction = r.bulk_fraction;
  s.janssen = r.janssen;
  s.janssen_load = r.janssen_load;
  s.averaged = averaged;
  s.averaging = report;
  s.not_settled = not_settled;
  s.csv_dir = (std::filesystem::path(path).parent_path() / "analysis").string();
  std::filesystem::create_directories(s.csv_dir);
  writeCsv(s.csv_dir + "/density.csv", {"height_over_ymax", "area_fraction"}, {r.density.y_centre, r.density.fraction});
  writeCsv(s.csv_dir + "/orientation.csv", {"theta", "f"}, {r.orientation.centre, r.orientation.density});
  writeCsv(s.csv_dir + "/correlation.csv", {"r", "Q", "pairs"}, {r.q.r, r.q.q, reals(r.q.pairs)});
  writeCsv(s.csv_dir + "/principal.csv", {"phi", "P"}, {r.principal_direction.centre, r.principal_direction.density});
  writeCsv(s.csv_dir + "/pressure.csv", {"depth_over_W", "pressure_rve", "rods", "pressure_field"},
           {r.pressure.depth, r.pressure.pressure, reals(r.pressure.rods), field_at_profile});
  writeCsv(s.csv_dir + "/load.csv", {"depth_over_W", "vertical_stress", "weight", "wall_support", "rods_above"},
           {r.load.depth, r.load.vertical_stress, r.load.weight, r.load.wall_support, reals(r.load.rods_above)});
  writeCsv(s.csv_dir + "/wall.csv", {"depth_over_W", "wall_normal_stress", "wall_shear_stress"},
           {r.load.band_depth, r.load.wall_normal_stress, r.load.wall_shear_stress});
  writeCsv(s.csv_dir + "/summary.csv",
           {"aspect_ratio", "bond_number", "rods", "bulk_fraction", "sigma_m", "sigma_m_error", "h_s_over_W",
            "h_s_error", "janssen_converged", "load_sigma_m", "load_sigma_m_error", "load_h_s_over_W",
            "load_h_s_error", "load_janssen_converged", "average_seconds", "force_residual_median"},
           {{s.aspect_ratio}, {s.bond_number}, {double(s.rods)}, {s.bulk_fraction}, {r.janssen.sigma_m},
            {r.janssen.sigma_m_error}, {r.janssen.h_s}, {r.janssen.h_s_error}, {double(r.janssen.converged)},
            {r.janssen_load.sigma_m}, {r.janssen_load.sigma_m_error}, {r.janssen_load.h_s},
            {r.janssen_load.h_s_error}, {double(r.janssen_load.converged)},
            {s.averaged ? report.seconds : 0.0}, {s.averaged ? report.residual_median : NAN}});
  return s;
}

}  // namespace rods
