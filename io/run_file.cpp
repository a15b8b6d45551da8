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

#include "contact_network.hpp"
#include "core_geometry.hpp"
#include "durable_file.hpp"
#include "feature_key.hpp"
#include "hash64.hpp"
#include "state_hash.hpp"

namespace rods {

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

const char* kSeries[] = {"time", "inserted", "kinetic_energy", "contacts", "max_overlap", "steps_per_second",
                         "coordination", "kinetic_rotational"};
constexpr std::size_t kBaseSeries = 6;  // the rest only with output.in_situ
double SeriesRow::*const kSeriesMembers[] = {&SeriesRow::time, &SeriesRow::inserted, &SeriesRow::kinetic_energy,
                                             &SeriesRow::contacts, &SeriesRow::max_overlap,
                                             &SeriesRow::steps_per_second, &SeriesRow::coordination,
                                             &SeriesRow::kinetic_rotational};
static_assert(std::size(kSeriesMembers) == std::size(kSeries));
}

RunFile::RunFile(const std::string& path, const SceneConfig& scene, const std::string& run_id)
    : file_(path, h5::File::Create) {
  file_.setAttribute("/", "program", std::string("rods"));
  file_.setAttribute("/", "version", std::string(kRodsVersion));
  const std::time_t now = std::time(nullptr);
  char stamp[32];
  std::strftime(stamp, sizeof stamp, "%Y-%m-%dT%H:%M:%SZ", std::gmtime(&now));
  file_.setAttribute("/", "created", std::string(stamp));
  file_.setAttribute("/", "run_id", run_id);
  in_situ_ = scene.flag("output.in_situ");
  writeScene(scene);
  file_.createGroup("/snapshots");
  file_.createGroup("/series");
  file_.flush();
}

RunFile::RunFile(const std::string& path, const SceneConfig& scene) : file_(path, h5::File::ReadWrite) {
  in_situ_ = scene.flag("output.in_situ");
  writeScene(scene);
  for (const std::string& name : file_.children("/snapshots")) {
    const std::string g = "/snapshots/" + name;
    XdmfSnapshot snap{g, file_.attributeReal(g, "time"), static_cast<std::size_t>(file_.attributeInt(g, "count"))};
    if (file_.exists(g + "/core/points")) {  // older run files have none
      snap.core_points = file_.length(g + "/core/points") / 2;
      snap.core_cells = file_.length(g + "/core/cells");
    }
    snapshots_.push_back(snap);
  }
  series_rows_ = file_.exists("/series/time") ? file_.length("/series/time") : 0;
  file_.flush();
}

std::string unusedName(const std::string& base) {
  std::error_code ec;
  if (!std::filesystem::exists(base, ec)) return base;
  for (int k = 2;; ++k) {
    const std::string name = base + "." + std::to_string(k);
    if (!std::filesystem::exists(name, ec)) return name;
  }
}

std::string RunFile::rebuildForResume(const std::string& path, std::size_t series_rows, std::size_t snapshots) {
  namespace fs = std::filesystem;
  const std::string tmp = path + ".rebuild";
  std::error_code ec;
  fs::remove(tmp, ec);  // left by a killed rebuild (the caller holds the run folder's lock)
  std::string lost;
  try {
    std::size_t copied_snapshots = 0;
    bool series_copied = false;
    {
      std::unique_ptr<const h5::File> old;
      try {
        old = std::make_unique<const h5::File>(path, h5::File::ReadOnly);
      } catch (const std::exception& e) {
        throw RunFileUnreadable(e.what());
      }
      h5::File fresh(tmp, h5::File::Create);
      for (const char* a : {"program", "version", "created", "run_id"})
        fresh.setAttribute("/", a, old->attributeText("/", a));
      fresh.createGroup("/series");
      fresh.createGroup("/snapshots");
      fresh.copyFrom(*old, "/scene");
      for (std::size_t k = 0; k < snapshots && lost.empty(); ++k) {
        char name[32];
        std::snprintf(name, sizeof name, "/snapshots/%06zu", k);
        try {
          fresh.copyFrom(*old, name);
          ++copied_snapshots;
        } catch (const h5::WriteError&) {
          throw;  // the disk, not the old file: nothing is replaced
        } catch (const std::exception& e) {
          lost = "snapshots from " + std::string(name) + " on (" + e.what() + ")";
          if (fresh.exists(name)) fresh.remove(name);  // the part copied before the damage
        }
      }
      std::vector<std::vector<double>> columns;
      std::vector<const char*> names;
      series_copied = true;
      try {
        for (std::size_t k = 0; k < std::size(kSeries); ++k)
          if (k < kBaseSeries || old->exists(std::string("/series/") + kSeries[k])) names.push_back(kSeries[k]);
        for (const char* s : names) {
          std::vector<double> v = old->readReal(std::string("/series/") + s);
          if (v.size() < series_rows) throw std::runtime_error("only " + std::to_string(v.size()) + " rows of " + s);
          v.resize(series_rows);
          columns.push_back(std::move(v));
        }
      } catch (const std::exception& e) {
        lost += (lost.empty() ? "" : "; ") + std::string("the time series (") + e.what() + ")";
        columns.clear();
        series_copied = false;
      }
      // Writing the copy is not allowed to fail: a failure here is the disk, not the old file.
      for (std::size_t k = 0; k < columns.size(); ++k) fresh.appendReal(std::string("/series/") + names[k], columns[k]);
      fresh.close();
    }
    {
      const h5::File check(tmp, h5::File::ReadOnly);
      const std::size_t rows = check.exists("/series/time") ? check.length("/series/time") : 0;
      const std::size_t snaps = check.children("/snapshots").size();
      if (snaps != copied_snapshots || (series_copied && rows != series_rows))
        throw std::runtime_error("the rebuilt copy " + tmp + " holds " + std::to_string(rows) + " series rows and " +
                                 std::to_string(snaps) + " snapshots where " + std::to_string(series_rows) + " and " +
                                 std::to_string(copied_snapshots) + " were written");
    }
    if (!lost.empty()) {
      // Keep what it holds under a name of its own (a second name for the old file, which takes
      // no room); without it the old file is not replaced.
      const std::string kept = unusedName(path + ".damaged");
      fs::create_hard_link(path, kept, ec);
      if (ec)
        throw std::runtime_error("cannot keep the damaged run file " + path + " as " + kept + " (" + ec.message() +
                                 "), so it is not replaced; copy it aside and resume again");
      lost += "; the old file is kept as " + kept;
    }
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
  file_.setAttribute("/", "scene_toml", scene.toToml());
  if (!file_.exists("/scene")) file_.createGroup("/scene");
  for (const auto& [key, value] : scene.values()) {
    if (const auto* i = std::get_if<std::int64_t>(&value)) file_.setAttribute("/scene", key, *i);
    else if (const auto* d = std::get_if<double>(&value)) file_.setAttribute("/scene", key, *d);
    else if (const auto* b = std::get_if<bool>(&value)) file_.setAttribute("/scene", key, std::int64_t(*b));
    else file_.setAttribute("/scene", key, std::get<std::string>(value));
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
  file_.writeReal(g + "/position", pos, 2);
  file_.writeReal(g + "/velocity", vel, 2);
  file_.writeReal(g + "/theta", theta);
  file_.writeReal(g + "/omega", omega);
  file_.writeReal(g + "/aspect_ratio", aspect);
  file_.writeUInt32(g + "/id", ids);
  file_.setAttribute(g, "time", w.time);
  file_.setAttribute(g, "step", static_cast<std::int64_t>(w.step));
  file_.setAttribute(g, "count", static_cast<std::int64_t>(n));
  const CoreGeometry core = coreGeometry(w, m0, p.size());
  writeCores(core, g + "/core");
  file_.write(g + "/core/orientation", orientationFloats(core.orientation));
  return {g, w.time, static_cast<std::size_t>(n), core.radius.size(), core.cells.size()};
}

void RunFile::writeCores(const CoreGeometry& core, const std::string& g) {
  file_.createGroup(g);
  file_.write(g + "/points", asFloats(core.points), 2);
  file_.write(g + "/radius", asFloats(core.radius));
  file_.write(g + "/cells", core.cells);
}

XdmfIndex RunFile::xdmfIndex() const {
  XdmfIndex index{snapshots_, walls_, network_};
  if (final_) index.snapshots.push_back(*final_);
  return index;
}

void RunFile::writeSnapshot(const World& w) {
  char name[32];
  std::snprintf(name, sizeof name, "/snapshots/%06zu", snapshots_.size());
  snapshots_.push_back(writeParticles(w, name));
  flush();
}

void RunFile::appendSeries(const SeriesRow& r) { pending_.push_back(r); }

void RunFile::writePendingSeries() {
  if (pending_.empty()) return;
  std::vector<double> column(pending_.size());
  const std::size_t columns = in_situ_ ? std::size(kSeries) : kBaseSeries;
  for (std::size_t k = 0; k < columns; ++k) {
    for (std::size_t r = 0; r < pending_.size(); ++r) column[r] = pending_[r].*kSeriesMembers[k];
    file_.appendReal(std::string("/series/") + kSeries[k], column);
  }
  series_rows_ += pending_.size();
  pending_.clear();
}

void RunFile::markUnstable(const std::string& diagnostic) {
  file_.setAttribute("/", "unstable", diagnostic);
  flush();
}

void RunFile::flush() {
  writePendingSeries();
  file_.flush();
}

void RunFile::setFeedRate(double requested, double achieved) {
  file_.setAttribute("/final", "feed_rate_requested", requested);
  file_.setAttribute("/final", "feed_rate_achieved", achieved);
}

void RunFile::close() {
  writePendingSeries();
  file_.close();
}

Settlement readSettlement(const h5::File& f) {
  Settlement st;
  try {
    st.settled = f.attributeInt("/final", "settled") != 0;
    st.rods_in_flight = static_cast<int>(f.attributeInt("/final", "rods_in_flight"));
    st.ke_decades = f.attributeReal("/final", "ke_decades");
    st.ke_orders = f.attributeReal("/final", "ke_orders");
  } catch (const std::exception&) {
    return Settlement{};
  }
  return st;
}

void RunFile::writeFinal(const World& w, const std::string& stop_reason, double wall_seconds,
                         const Settlement& settlement) {
  final_ = writeParticles(w, "/final");
  file_.setAttribute("/final", "stop_reason", stop_reason);
  file_.setAttribute("/final", "settled", std::int64_t{settlement.settled});
  file_.setAttribute("/final", "rods_in_flight", std::int64_t{settlement.rods_in_flight});
  file_.setAttribute("/final", "ke_decades", settlement.ke_decades);
  file_.setAttribute("/final", "ke_orders", settlement.ke_orders);
  file_.setAttribute("/final", "wall_seconds", wall_seconds);
  file_.setAttribute("/final", "state_hash", hex64(stateHash(w)));
  const std::size_t n = w.contacts.size();
  std::vector<std::uint64_t> key(n);
  std::vector<std::uint32_t> a(n), b(n);
  std::vector<double> normal(2 * n), point(2 * n), overlap(n), force(2 * n);
  for (std::size_t k = 0; k < n; ++k) {
    const Contact& c = w.contacts[k];
    key[k] = c.key;
    a[k] = FeatureKey::idA(c.key);
    b[k] = FeatureKey::idB(c.key);
    normal[2 * k] = c.nx; normal[2 * k + 1] = c.ny;
    point[2 * k] = c.px; point[2 * k + 1] = c.py;
    overlap[k] = c.delta;
    force[2 * k] = c.fx; force[2 * k + 1] = c.fy;
  }
  file_.createGroup("/final/contacts");
  file_.writeUInt64("/final/contacts/key", key);
  file_.writeUInt32("/final/contacts/a", a);
  file_.writeUInt32("/final/contacts/b", b);
  file_.writeReal("/final/contacts/normal", normal, 2);
  file_.writeReal("/final/contacts/point", point, 2);
  file_.writeReal("/final/contacts/overlap", overlap);
  file_.writeReal("/final/contacts/force", force, 2);
  // The network as lines for viewers (run.xmf's "contacts" grid).
  const ContactNetwork net = contactNetwork(w);
  std::vector<std::uint32_t> line_nodes(3 * n);
  for (std::size_t k = 0; k < line_nodes.size(); ++k) line_nodes[k] = static_cast<std::uint32_t>(k);
  file_.writeReal("/final/contacts/network_points", net.points, 2);
  file_.write("/final/contacts/network_cells", line_nodes, 3);
  file_.writeReal("/final/contacts/normal_force", net.normal_force);
  file_.writeReal("/final/contacts/tangential_force", net.tangential_force);
  file_.write("/final/contacts/cohesive", net.cohesive);
  network_ = {"/final/contacts", n};
  // Walls, so that readers can draw the box: endpoints (m x 4) and radius (m).
  const ParticleStore& p = w.particles;
  std::vector<double> ends, radius;
  for (int i = 0; i < p.first_mobile; ++i) {
    Vec2 q0, q1;
    coreSegment(w, i, q0, q1);
    ends.insert(ends.end(), {q0.x(), q0.y(), q1.x(), q1.y()});
    radius.push_back(w.shapes[p.shape[i]].radius);
  }
  file_.writeReal("/final/walls/endpoints", ends, 4);
  file_.writeReal("/final/walls/radius", radius);
  const CoreGeometry walls = coreGeometry(w, 0, p.first_mobile);
  writeCores(walls, "/final/walls/core");
  walls_ = {"/final/walls", static_cast<std::size_t>(p.first_mobile), walls.radius.size(), walls.cells.size()};
  flush();
}

}  // namespace rods
