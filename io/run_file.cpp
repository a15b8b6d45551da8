#include "run_file.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <memory>
#include <numbers>
#include <iterator>
#include <stdexcept>
#include <utility>

#include "contact_network.hpp"
#include "core_geometry.hpp"
#include "durable_file.hpp"
#include "feature_key.hpp"
#include "hash64.hpp"
#include "run_schema.hpp"
#include "state_hash.hpp"

namespace rods {

namespace rs = run_schema;

namespace {
// Drawing data (core/ and the network) needs no double precision: float32 halves its size.
std::vector<float> asFloats(const std::vector<double>& v) { return std::vector<float>(v.begin(), v.end()); }

// Orientations in [0, pi) stay below pi as float32: a value just under pi rounds to float(pi),
// which is above pi; the largest float below pi takes its place.
std::vector<float> orientationFloats(const std::vector<double>& v) {
  const float below_pi = std::nextafter(static_cast<float>(std::numbers::pi), 0.0f);
  std::vector<float> out(v.size());
  for (std::size_t k = 0; k < v.size(); ++k) out[k] = std::min(static_cast<float>(v[k]), below_pi);
  return out;
}

const char* const kSeriesColumns[] = {rs::kSeriesTime,        rs::kSeriesInserted,          rs::kSeriesKineticEnergy,
                                      rs::kSeriesContacts,    rs::kSeriesMaxOverlap,        rs::kSeriesStepsPerSecond,
                                      rs::kSeriesCoordination, rs::kSeriesKineticRotational};
constexpr std::size_t kBaseSeries = 6;  // the rest only with output.in_situ
double SeriesRow::*const kSeriesMembers[] = {&SeriesRow::time, &SeriesRow::inserted, &SeriesRow::kinetic_energy,
                                             &SeriesRow::contacts, &SeriesRow::max_overlap,
                                             &SeriesRow::steps_per_second, &SeriesRow::coordination,
                                             &SeriesRow::kinetic_rotational};
static_assert(std::size(kSeriesMembers) == std::size(kSeriesColumns));
}

RunFile::RunFile(const std::string& path, const SceneConfig& scene, const std::string& run_id)
    : file_(path, h5::File::Create) {
  file_.setAttribute(rs::kRoot, rs::kProgram, std::string("rods"));
  file_.setAttribute(rs::kRoot, rs::kVersion, std::string(kRodsVersion));
  const std::time_t now = std::time(nullptr);
  char stamp[32];
  std::strftime(stamp, sizeof stamp, "%Y-%m-%dT%H:%M:%SZ", std::gmtime(&now));
  file_.setAttribute(rs::kRoot, rs::kCreated, std::string(stamp));
  file_.setAttribute(rs::kRoot, rs::kRunId, run_id);
  in_situ_ = scene.flag("output.in_situ");
  writeScene(scene);
  file_.createGroup(rs::kSnapshots);
  file_.createGroup(rs::kSeries);
  file_.flush();
}

RunFile::RunFile(const std::string& path, const SceneConfig& scene) : file_(path, h5::File::ReadWrite) {
  in_situ_ = scene.flag("output.in_situ");
  writeScene(scene);
  for (const std::string& name : file_.children(rs::kSnapshots)) {
    const std::string g = schemaPath(rs::kSnapshots, name), core = schemaPath(g, rs::kCore);
    XdmfSnapshot snap{g, file_.attributeReal(g, rs::kTime), static_cast<std::size_t>(file_.attributeInt(g, rs::kCount))};
    if (file_.exists(schemaPath(core, rs::kCorePoints))) {  // older run files have none
      snap.core_points = file_.length(schemaPath(core, rs::kCorePoints)) / 2;
      snap.core_cells = file_.length(schemaPath(core, rs::kCoreCells));
    }
    snapshots_.push_back(snap);
  }
  const std::string time = schemaPath(rs::kSeries, rs::kSeriesTime);
  series_rows_ = file_.exists(time) ? file_.length(time) : 0;
  file_.flush();
}

bool runFileHasGroup(const std::string& path, const std::string& group) {
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) return false;
  try {
    return h5::File(path, h5::File::ReadOnly).exists(group);
  } catch (const std::exception&) {
    return false;
  }
}

std::string unusedName(const std::string& base) {
  std::error_code ec;
  if (!std::filesystem::exists(base, ec)) return base;
  for (int k = 2;; ++k) {
    const std::string name = base + "." + std::to_string(k);
    if (!std::filesystem::exists(name, ec)) return name;
  }
}

namespace {

// What a rebuild copied, and what it could not (empty: all of it).
struct ResumeCopy {
  std::size_t snapshots = 0;
  bool series = false;
  std::string lost;
};

// Snapshots in order up to the first damaged one (it and those after are lost); an error of the
// disk, not the old file, is thrown: then nothing is replaced.
void copySnapshots(const h5::File& old, h5::File& fresh, std::size_t snapshots, ResumeCopy& copy) {
  for (std::size_t k = 0; k < snapshots && copy.lost.empty(); ++k) {
    char number[32];
    std::snprintf(number, sizeof number, "%06zu", k);
    const std::string name = schemaPath(rs::kSnapshots, number);
    try {
      fresh.copyFrom(old, name);
      ++copy.snapshots;
    } catch (const h5::WriteError&) {
      throw;
    } catch (const std::exception& e) {
      copy.lost = "snapshots from " + name + " on (" + e.what() + ")";
      if (fresh.exists(name)) fresh.remove(name);  // the part copied before the damage
    }
  }
}

// The first `rows` rows of each series column the old file has; throws if one is short or damaged.
std::vector<std::pair<const char*, std::vector<double>>> seriesRows(const h5::File& old, std::size_t rows) {
  std::vector<const char*> names;
  for (std::size_t k = 0; k < std::size(kSeriesColumns); ++k)
    if (k < kBaseSeries || old.exists(schemaPath(rs::kSeries, kSeriesColumns[k]))) names.push_back(kSeriesColumns[k]);
  std::vector<std::pair<const char*, std::vector<double>>> columns;
  for (const char* s : names) {
    std::vector<double> v = old.readReal(schemaPath(rs::kSeries, s));
    if (v.size() < rows) throw std::runtime_error("only " + std::to_string(v.size()) + " rows of " + s);
    v.resize(rows);
    columns.emplace_back(s, std::move(v));
  }
  return columns;
}

// Writes the cut-back copy at `tmp`: the root attributes, the scene, the snapshots and series rows.
ResumeCopy writeResumeCopy(const std::string& path, const std::string& tmp, std::size_t series_rows,
                           std::size_t snapshots) {
  std::unique_ptr<const h5::File> old;
  try {
    old = std::make_unique<const h5::File>(path, h5::File::ReadOnly);
  } catch (const std::exception& e) {
    throw RunFileUnreadable(e.what());
  }
  h5::File fresh(tmp, h5::File::Create);
  for (const char* a : {rs::kProgram, rs::kVersion, rs::kCreated, rs::kRunId})
    fresh.setAttribute(rs::kRoot, a, old->attributeText(rs::kRoot, a));
  fresh.createGroup(rs::kSeries);
  fresh.createGroup(rs::kSnapshots);
  fresh.copyFrom(*old, rs::kScene);
  ResumeCopy copy;
  copySnapshots(*old, fresh, snapshots, copy);
  std::vector<std::pair<const char*, std::vector<double>>> columns;
  try {
    columns = seriesRows(*old, series_rows);
    copy.series = true;
  } catch (const std::exception& e) {
    copy.lost += (copy.lost.empty() ? "" : "; ") + std::string("the time series (") + e.what() + ")";
  }
  // Writing the copy is not allowed to fail: a failure here is the disk, not the old file.
  for (const auto& [name, column] : columns) fresh.appendReal(schemaPath(rs::kSeries, name), column);
  fresh.close();
  return copy;
}

// The copy, reopened, holds what was written.
void checkResumeCopy(const std::string& tmp, const ResumeCopy& copy, std::size_t series_rows) {
  const h5::File check(tmp, h5::File::ReadOnly);
  const std::string time = schemaPath(rs::kSeries, rs::kSeriesTime);
  const std::size_t rows = check.exists(time) ? check.length(time) : 0;
  const std::size_t snaps = check.children(rs::kSnapshots).size();
  if (snaps != copy.snapshots || (copy.series && rows != series_rows))
    throw std::runtime_error("the rebuilt copy " + tmp + " holds " + std::to_string(rows) + " series rows and " +
                             std::to_string(snaps) + " snapshots where " + std::to_string(series_rows) + " and " +
                             std::to_string(copy.snapshots) + " were written");
}

// Keeps what a damaged file holds under a name of its own (a second name for the old file, which
// takes no room); without it the old file is not replaced. Returns that name.
std::string keepDamaged(const std::string& path) {
  const std::string kept = unusedName(path + ".damaged");
  std::error_code ec;
  std::filesystem::create_hard_link(path, kept, ec);
  if (ec)
    throw std::runtime_error("cannot keep the damaged run file " + path + " as " + kept + " (" + ec.message() +
                             "), so it is not replaced; copy it aside and resume again");
  return kept;
}

}  // namespace

std::string RunFile::rebuildForResume(const std::string& path, std::size_t series_rows, std::size_t snapshots) {
  namespace fs = std::filesystem;
  const std::string tmp = path + ".rebuild";
  std::error_code ec;
  fs::remove(tmp, ec);  // left by a killed rebuild (the caller holds the run folder's lock)
  std::string lost;
  try {
    const ResumeCopy copy = writeResumeCopy(path, tmp, series_rows, snapshots);
    checkResumeCopy(tmp, copy, series_rows);
    lost = copy.lost;
    if (!lost.empty()) lost += "; the old file is kept as " + keepDamaged(path);
    replaceWith(tmp, path);
  } catch (...) {
    fs::remove(tmp, ec);
    throw;
  }
  return lost;
}

void requireRoomToRewrite(const std::string& path, std::uint64_t extra_bytes) {
  std::error_code ec;
  const std::uint64_t size = std::filesystem::file_size(path, ec);
  requireRoom(parentFolder(path), (ec ? 0 : size) + extra_bytes, "rewriting " + path);
}

void RunFile::rewriteGroups(const std::string& path, const std::vector<std::string>& replaced,
                            const std::function<void(h5::File&)>& write,
                            const std::function<void(const h5::File&)>& verify) {
  namespace fs = std::filesystem;
  const std::string tmp = path + ".rewrite";
  std::error_code ec;
  fs::remove(tmp, ec);  // left by a killed rewrite (callers hold the run folder's lock)
  try {
    {
      const h5::File old(path, h5::File::ReadOnly);
      h5::File fresh(tmp, h5::File::Create);
      fresh.copyAttributesFrom(old, "/");
      for (const std::string& name : old.children("/"))
        if (std::find(replaced.begin(), replaced.end(), "/" + name) == replaced.end()) fresh.copyFrom(old, "/" + name);
      write(fresh);
      fresh.close();
    }
    {
      const h5::File check(tmp, h5::File::ReadOnly);
      verify(check);
    }
    replaceWith(tmp, path);
  } catch (...) {
    fs::remove(tmp, ec);
    throw;
  }
}

void RunFile::writeScene(const SceneConfig& scene) {
  file_.setAttribute(rs::kRoot, rs::kSceneToml, scene.toToml());
  if (!file_.exists(rs::kScene)) file_.createGroup(rs::kScene);
  for (const auto& [key, value] : scene.values()) {
    if (const auto* i = std::get_if<std::int64_t>(&value)) file_.setAttribute(rs::kScene, key, *i);
    else if (const auto* d = std::get_if<double>(&value)) file_.setAttribute(rs::kScene, key, *d);
    else if (const auto* b = std::get_if<bool>(&value)) file_.setAttribute(rs::kScene, key, std::int64_t(*b));
    else file_.setAttribute(rs::kScene, key, std::get<std::string>(value));
  }
}

XdmfSnapshot RunFile::writeParticles(const World& w, const std::string& g) {
  const ParticleStore& p = w.particles;
  const double dt = w.params.dt;
  const int m0 = p.first_mobile, n = p.mobileCount();
  std::vector<double> pos(2 * n), vel(2 * n), theta(n), omega(n), aspect(n);
  std::vector<std::uint32_t> ids(n);
  for (int k = 0; k < n; ++k) {
    const int i = m0 + k;
    pos[2 * k] = p.x[0][i];
    pos[2 * k + 1] = p.y[0][i];
    vel[2 * k] = p.x[1][i] / dt;
    vel[2 * k + 1] = p.y[1][i] / dt;
    theta[k] = p.th[0][i];
    omega[k] = p.th[1][i] / dt;
    aspect[k] = w.shapes[p.shape[i]].aspectRatio();
    ids[k] = p.id[i];
  }
  file_.createGroup(g);
  file_.writeReal(schemaPath(g, rs::kPosition), pos, 2);
  file_.writeReal(schemaPath(g, rs::kVelocity), vel, 2);
  file_.writeReal(schemaPath(g, rs::kTheta), theta);
  file_.writeReal(schemaPath(g, rs::kOmega), omega);
  file_.writeReal(schemaPath(g, rs::kAspectRatio), aspect);
  file_.writeUInt32(schemaPath(g, rs::kId), ids);
  file_.setAttribute(g, rs::kTime, w.time);
  file_.setAttribute(g, rs::kStep, static_cast<std::int64_t>(w.step));
  file_.setAttribute(g, rs::kCount, static_cast<std::int64_t>(n));
  const CoreGeometry core = coreGeometry(w, m0, p.size());
  writeCores(core, schemaPath(g, rs::kCore));
  file_.write(schemaPath(schemaPath(g, rs::kCore), rs::kCoreOrientation), orientationFloats(core.orientation));
  return {g, w.time, static_cast<std::size_t>(n), core.radius.size(), core.cells.size()};
}

void RunFile::writeCores(const CoreGeometry& core, const std::string& g) {
  file_.createGroup(g);
  file_.write(schemaPath(g, rs::kCorePoints), asFloats(core.points), 2);
  file_.write(schemaPath(g, rs::kCoreRadius), asFloats(core.radius));
  file_.write(schemaPath(g, rs::kCoreCells), core.cells);
}

XdmfIndex RunFile::xdmfIndex() const {
  XdmfIndex index{snapshots_, walls_, network_};
  if (final_) index.snapshots.push_back(*final_);
  return index;
}

void RunFile::writeSnapshot(const World& w) {
  char number[32];
  std::snprintf(number, sizeof number, "%06zu", snapshots_.size());
  snapshots_.push_back(writeParticles(w, schemaPath(rs::kSnapshots, number)));
  flush();
}

void RunFile::appendSeries(const SeriesRow& r) { pending_.push_back(r); }

void RunFile::writePendingSeries() {
  if (pending_.empty()) return;
  std::vector<double> column(pending_.size());
  const std::size_t columns = in_situ_ ? std::size(kSeriesColumns) : kBaseSeries;
  for (std::size_t k = 0; k < columns; ++k) {
    for (std::size_t r = 0; r < pending_.size(); ++r) column[r] = pending_[r].*kSeriesMembers[k];
    file_.appendReal(schemaPath(rs::kSeries, kSeriesColumns[k]), column);
  }
  series_rows_ += pending_.size();
  pending_.clear();
}

void RunFile::markUnstable(const std::string& diagnostic) {
  file_.setAttribute(rs::kRoot, rs::kUnstable, diagnostic);
  flush();
}

void RunFile::flush() {
  writePendingSeries();
  if (flush_hook_) flush_hook_();
  file_.flush();
}

void RunFile::setFeedRate(double requested, double achieved) {
  file_.setAttribute(rs::kFinal, rs::kFeedRateRequested, requested);
  file_.setAttribute(rs::kFinal, rs::kFeedRateAchieved, achieved);
}

void RunFile::close() {
  writePendingSeries();
  file_.close();
}

Settlement readSettlement(const h5::File& f) {
  Settlement st;
  try {
    st.settled = f.attributeInt(rs::kFinal, rs::kSettled) != 0;
    st.rods_in_flight = static_cast<int>(f.attributeInt(rs::kFinal, rs::kRodsInFlight));
    st.ke_decades = f.attributeReal(rs::kFinal, rs::kKeDecades);
    st.ke_orders = f.attributeReal(rs::kFinal, rs::kKeOrders);
  } catch (const std::exception&) {
    return Settlement{};
  }
  return st;
}

void RunFile::writeFinal(const World& w, const ContactList& contact_list, const std::string& stop_reason,
                         double wall_seconds, const Settlement& settlement) {
  final_ = writeParticles(w, rs::kFinal);
  writeFinalAttributes(w, contact_list, stop_reason, wall_seconds, settlement);
  writeFinalContacts(contact_list);
  writeFinalNetwork(w, contact_list);
  writeFinalWalls(w);
  flush();
}

void RunFile::writeFinalAttributes(const World& w, const ContactList& contact_list, const std::string& stop_reason,
                                   double wall_seconds, const Settlement& settlement) {
  file_.setAttribute(rs::kFinal, rs::kStopReason, stop_reason);
  file_.setAttribute(rs::kFinal, rs::kSettled, std::int64_t{settlement.settled});
  file_.setAttribute(rs::kFinal, rs::kRodsInFlight, std::int64_t{settlement.rods_in_flight});
  file_.setAttribute(rs::kFinal, rs::kKeDecades, settlement.ke_decades);
  file_.setAttribute(rs::kFinal, rs::kKeOrders, settlement.ke_orders);
  file_.setAttribute(rs::kFinal, rs::kWallSeconds, wall_seconds);
  file_.setAttribute(rs::kFinal, rs::kStateHash, hex64(stateHash(w, contact_list)));
}

namespace {
// The contacts as columns, one row per contact (vectors two columns wide).
struct ContactColumns {
  std::vector<std::uint64_t> key;
  std::vector<std::uint32_t> a, b;
  std::vector<double> normal, point, overlap, force;
};

ContactColumns contactColumns(const ContactList& contact_list) {
  ContactColumns col;
  for (const Contact& c : contact_list) {
    col.key.push_back(c.key);
    col.a.push_back(FeatureKey::idA(c.key));
    col.b.push_back(FeatureKey::idB(c.key));
    col.normal.insert(col.normal.end(), {c.nx, c.ny});
    col.point.insert(col.point.end(), {c.px, c.py});
    col.overlap.push_back(c.delta);
    col.force.insert(col.force.end(), {c.fx, c.fy});
  }
  return col;
}

std::string finalContactsPath(const char* name) { return schemaPath(rs::kFinalContacts, name); }
}  // namespace

void RunFile::writeFinalContacts(const ContactList& contact_list) {
  const ContactColumns col = contactColumns(contact_list);
  file_.createGroup(rs::kFinalContacts);
  file_.writeUInt64(finalContactsPath(rs::kContactKey), col.key);
  file_.writeUInt32(finalContactsPath(rs::kContactA), col.a);
  file_.writeUInt32(finalContactsPath(rs::kContactB), col.b);
  file_.writeReal(finalContactsPath(rs::kContactNormal), col.normal, 2);
  file_.writeReal(finalContactsPath(rs::kContactPoint), col.point, 2);
  file_.writeReal(finalContactsPath(rs::kContactOverlap), col.overlap);
  file_.writeReal(finalContactsPath(rs::kContactForce), col.force, 2);
}

// The network as lines for viewers (run.xmf's "contacts" grid), beside the contacts.
void RunFile::writeFinalNetwork(const World& w, const ContactList& contact_list) {
  const std::size_t n = contact_list.size();
  const ContactNetwork net = contactNetwork(w, contact_list);
  std::vector<std::uint32_t> line_nodes(3 * n);
  for (std::size_t k = 0; k < line_nodes.size(); ++k) line_nodes[k] = static_cast<std::uint32_t>(k);
  file_.writeReal(finalContactsPath(rs::kNetworkPoints), net.points, 2);
  file_.write(finalContactsPath(rs::kNetworkCells), line_nodes, 3);
  file_.writeReal(finalContactsPath(rs::kNetworkNormalForce), net.normal_force);
  file_.writeReal(finalContactsPath(rs::kNetworkTangentialForce), net.tangential_force);
  file_.write(finalContactsPath(rs::kNetworkCohesive), net.cohesive);
  network_ = {rs::kFinalContacts, n};
}

// Walls, so that readers can draw the box: endpoints (m x 4) and radius (m).
void RunFile::writeFinalWalls(const World& w) {
  const ParticleStore& p = w.particles;
  std::vector<double> ends, radius;
  for (int i = 0; i < p.first_mobile; ++i) {
    Vec2 q0, q1;
    coreSegment(w, i, q0, q1);
    ends.insert(ends.end(), {q0.x(), q0.y(), q1.x(), q1.y()});
    radius.push_back(w.shapes[p.shape[i]].radius);
  }
  file_.writeReal(schemaPath(rs::kFinalWalls, rs::kWallEndpoints), ends, 4);
  file_.writeReal(schemaPath(rs::kFinalWalls, rs::kWallRadius), radius);
  const CoreGeometry walls = coreGeometry(w, 0, p.first_mobile);
  writeCores(walls, schemaPath(rs::kFinalWalls, rs::kCore));
  walls_ = {rs::kFinalWalls, static_cast<std::size_t>(p.first_mobile), walls.radius.size(), walls.cells.size()};
}

}  // namespace rods
