#include "checkpoint.hpp"
#include "checkpoint_schema.hpp"


#include <algorithm>
#include <cereal/archives/portable_binary.hpp>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <sstream>

#include "durable_file.hpp"
#include "hash64.hpp"
#include "hdf5_file.hpp"
#include "run_file.hpp"
#include "state_hash.hpp"
#include "world_archive.hpp"

namespace rods {

template <class Archive>
void serialize(Archive& ar, RunProgress& p) {
  ar(p.run_id, p.feeder_inserted, p.feeder_random, p.feed_end_time, p.ke_ref, p.ke, p.wall_seconds,
     p.energy_in, p.series_rows, p.snapshots);
}

// What format 2 added, after everything format 1 holds.
template <class Archive>
void serializeFormat2(Archive& ar, RunProgress& p) {
  ar(p.landed_time);
}

// What format 3 added, after format 2.
template <class Archive>
void serializeFormat3(Archive& ar, RunProgress& p) {
  ar(p.last_insertion_time);
}

namespace {

namespace cs = checkpoint_schema;
constexpr int kValuesPerContact = 11;  // nx ny px py delta xi_x xi_y fx fy tau_a tau_b

// Writes (or reads) the datasets in one fixed order and hashes exactly the bytes they hold.
struct Writer {
  h5::File& f;
  Hash64& hash;
  template <class T>
  void put(const std::string& path, const std::vector<T>& v, std::size_t cols = 1) {
    hash.bytes(v.data(), v.size() * sizeof(T));
    f.write(path, v, cols, h5::Layout::Contiguous);
  }
};

struct Reader {
  const h5::File& f;
  Hash64& hash;
  template <class T>
  std::vector<T> get(const std::string& path, std::size_t count) {
    std::vector<T> v = f.read<T>(path, count);
    hash.bytes(v.data(), v.size() * sizeof(T));
    return v;
  }
};

std::vector<double> joinColumns(const GearColumns& c) {
  std::vector<double> out;
  out.reserve(kGearOrder * c[0].size());
  for (const auto& col : c) out.insert(out.end(), col.begin(), col.end());
  return out;
}

void splitColumns(const std::vector<double>& v, std::size_t n, GearColumns& c) {
  for (int k = 0; k < kGearOrder; ++k) c[k].assign(v.begin() + k * n, v.begin() + (k + 1) * n);
}

std::uint64_t stepOfName(const std::filesystem::path& p) {
  const std::string s = p.filename().string();  // step_<digits>.h5
  return std::strtoull(s.c_str() + 5, nullptr, 10);
}

}  // namespace

namespace {
void writeCheckpointFile(const std::string& tmp, const World& w, const ContactList& contacts,
                         const RunProgress& progress, const std::string& scene_toml, const CheckpointHooks& hooks);
}  // namespace

// The structure a complete checkpoint of w has: its attributes and every dataset's length.
void verifyWritten(const std::string& path, const World& w, const ContactList& contacts) {
  const h5::File f(path, h5::File::ReadOnly);
  const auto n = static_cast<std::size_t>(w.particles.size()), m = contacts.size();
  const auto expect = [&](const char* name, std::size_t length) {
    if (f.length(name) != length)
      throw CheckpointError("checkpoint '" + path + "': " + name + " holds " + std::to_string(f.length(name)) +
                            " values where " + std::to_string(length) + " were written");
  };
  if (f.attributeText(cs::kRoot, cs::kFormat) != cs::kFormatName || f.attributeInt(cs::kRoot, cs::kStep) != static_cast<std::int64_t>(w.step) ||
      f.attributeInt(cs::kRoot, cs::kParticles) != static_cast<std::int64_t>(n) || f.attributeText(cs::kRoot, cs::kChecksum).size() != 16)
    throw CheckpointError("checkpoint '" + path + "': its attributes did not read back");
  for (const char* name : {cs::kParticleId, cs::kParticleShape, cs::kParticleInvMass, cs::kParticleInvInertia,
                           cs::kParticleMass, cs::kParticleContactCount})
    expect(name, n);
  for (const char* name : {cs::kParticleX, cs::kParticleY, cs::kParticleTheta}) expect(name, kGearOrder * n);
  for (const char* name : {cs::kContactKey, cs::kContactA, cs::kContactB}) expect(name, m);
  expect(cs::kContactValues, kValuesPerContact * m);
}

std::uint64_t checkpointBytes(const World& w, const ContactList& contacts) {
  const std::uint64_t per_particle = 4 + 4 + 3 * 8 + 3 * kGearOrder * 8 + 2 + 4;
  const std::uint64_t per_contact = 8 + 4 + 4 + kValuesPerContact * 8;
  return 65536 + per_particle * std::uint64_t(w.particles.size()) + per_contact * contacts.size();
}

void writeCheckpoint(const std::string& path, const World& w, const ContactList& contacts, const RunProgress& progress,
                     const std::string& scene_toml, const CheckpointHooks& hooks) {
  const std::string tmp = path + ".tmp";
  try {
    writeCheckpointFile(tmp, w, contacts, progress, scene_toml, hooks);
    // Reopen it: only a complete file (every dataset whole, the checksum stored) replaces anything.
    // (Decoding it all again would read the page cache, not the disk, at 2.5 times the write's cost.)
    verifyWritten(tmp, w, contacts);
    replaceWith(tmp, path);
  } catch (const std::exception& e) {
    std::error_code ec;
    std::filesystem::remove(tmp, ec);
    throw CheckpointError("checkpoint '" + path + "' could not be written (" + e.what() +
                          "); the earlier checkpoints are kept");
  }
}

namespace {

// The cereal part: parameters, shapes, clocks and the run's progress, format 1 first and what
// later formats added after it.
std::string objectGraph(const World& w, const RunProgress& progress) {
  std::ostringstream graph(std::ios::binary);
  {
    cereal::PortableBinaryOutputArchive ar(graph);
    ar(w.params, w.integrator, w.gear_c0, w.shapes, w.particles.first_mobile, w.step, w.time, progress);
    RunProgress copy = progress;
    serializeFormat2(ar, copy);
    serializeFormat3(ar, copy);
  }
  return graph.str();
}

void writeParticles(Writer& out, const ParticleStore& p) {
  out.put(cs::kParticleId, p.id);
  out.put(cs::kParticleShape, p.shape);
  out.put(cs::kParticleInvMass, p.inv_mass);
  out.put(cs::kParticleInvInertia, p.inv_inertia);
  out.put(cs::kParticleMass, p.mass);
  out.put(cs::kParticleX, joinColumns(p.x), p.x[0].size());
  out.put(cs::kParticleY, joinColumns(p.y), p.y[0].size());
  out.put(cs::kParticleTheta, joinColumns(p.th), p.th[0].size());
  out.put(cs::kParticleContactCount, p.contact_count);
  out.put(cs::kParticleIndexOfId, identityIndexOfId(p));
}

// Keys and particle pairs as their own datasets, the rest as rows of kValuesPerContact reals.
void writeContacts(Writer& out, const ContactList& contacts) {
  const std::size_t m = contacts.size();
  std::vector<std::uint64_t> key(m);
  std::vector<std::int32_t> a(m), b(m);
  std::vector<double> values(kValuesPerContact * m);
  for (std::size_t k = 0; k < m; ++k) {
    const Contact& ct = contacts[k];
    key[k] = ct.key;
    a[k] = ct.a;
    b[k] = ct.b;
    const double v[kValuesPerContact] = {ct.nx, ct.ny, ct.px, ct.py, ct.delta, ct.xi_x,
                                      ct.xi_y, ct.fx, ct.fy, ct.tau_a, ct.tau_b};
    std::copy(v, v + kValuesPerContact, values.begin() + kValuesPerContact * k);
  }
  out.put(cs::kContactKey, key);
  out.put(cs::kContactA, a);
  out.put(cs::kContactB, b);
  out.put(cs::kContactValues, values, kValuesPerContact);
}

// The root attributes; the checksum covers the datasets (hashed as written) and the scene.
void writeAttributes(h5::File& f, const World& w, const ContactList& contacts, const RunProgress& progress,
                     const std::string& scene_toml, Hash64& hash) {
  f.setAttribute(cs::kRoot, cs::kFormat, std::string(cs::kFormatName));
  f.setAttribute(cs::kRoot, cs::kFormatVersion, kCheckpointFormat);
  f.setAttribute(cs::kRoot, cs::kRodsVersion, std::string(kRodsVersion));
  f.setAttribute(cs::kRoot, cs::kRunId, progress.run_id);
  f.setAttribute(cs::kRoot, cs::kStep, static_cast<std::int64_t>(w.step));
  f.setAttribute(cs::kRoot, cs::kTime, w.time);
  f.setAttribute(cs::kRoot, cs::kParticles, static_cast<std::int64_t>(w.particles.size()));
  f.setAttribute(cs::kRoot, cs::kContacts, static_cast<std::int64_t>(contacts.size()));
  f.setAttribute(cs::kRoot, cs::kSceneToml, scene_toml);
  f.setAttribute(cs::kRoot, cs::kStateHash, hex64(stateHash(w, contacts)));
  hash.bytes(scene_toml.data(), scene_toml.size());
  f.setAttribute(cs::kRoot, cs::kChecksum, hex64(hash.finish()));
}

void writeCheckpointFile(const std::string& tmp, const World& w, const ContactList& contacts,
                         const RunProgress& progress, const std::string& scene_toml, const CheckpointHooks& hooks) {
  Hash64 hash;
  h5::File f(tmp, h5::File::Create);
  Writer out{f, hash};
  const std::string g = objectGraph(w, progress);
  out.put(cs::kObjectGraph, std::vector<std::uint8_t>(g.begin(), g.end()));
  writeParticles(out, w.particles);
  writeContacts(out, contacts);
  writeAttributes(f, w, contacts, progress, scene_toml, hash);
  if (hooks.before_close) hooks.before_close();
  f.close();
}

CheckpointError problemWith(const std::string& path, const std::string& problem) {
  return CheckpointError("checkpoint '" + path + "': " + problem);
}

// The file opened, checked to be a rods checkpoint of a format this rods reads; returns the format.
std::int64_t openCheckpoint(const std::string& path, std::unique_ptr<h5::File>& file) {
  if (!std::filesystem::is_regular_file(path)) throw problemWith(path, "no such file");
  try {
    file = std::make_unique<h5::File>(path, h5::File::ReadOnly);
  } catch (const std::exception&) {
    throw problemWith(path, "not a readable HDF5 file (truncated or damaged)");
  }
  const h5::File& f = *file;
  bool ours = false;
  try {
    ours = f.exists(cs::kObjectGraph) && f.attributeText(cs::kRoot, cs::kFormat) == cs::kFormatName;
  } catch (const std::exception&) {
    // an HDF5 file without our attributes: not ours either
  }
  if (!ours) throw problemWith(path, "not a rods checkpoint");
  const std::int64_t version = f.attributeInt(cs::kRoot, cs::kFormatVersion);
  if (version < 1 || version > kCheckpointFormat)
    throw problemWith(path, "format version " + std::to_string(version) + ", this rods (" + kRodsVersion +
                                ") reads versions 1 to " + std::to_string(kCheckpointFormat));
  return version;
}

// What formats before 3 lack is set as they behaved.
void readObjectGraph(Reader& in, std::int64_t version, Checkpoint& c) {
  const std::vector<std::uint8_t> g = in.get<std::uint8_t>(cs::kObjectGraph, in.f.length(cs::kObjectGraph));
  World& w = c.world;
  std::istringstream graph(std::string(g.begin(), g.end()), std::ios::binary);
  cereal::PortableBinaryInputArchive ar(graph);
  ar(w.params, w.integrator, w.gear_c0, w.shapes, w.particles.first_mobile, w.step, w.time, c.progress);
  if (version >= 2) serializeFormat2(ar, c.progress);
  else c.progress.landed_time = c.progress.feed_end_time;  // format 1: the clock started at the last insertion
  if (version >= 3) serializeFormat3(ar, c.progress);
  else c.progress.last_insertion_time = w.time;  // formats 1-2: the stall guard's clock starts here
}

void readParticles(Reader& in, std::size_t n, ParticleStore& p) {
  p.id = in.get<std::uint32_t>(cs::kParticleId, n);
  p.shape = in.get<std::uint32_t>(cs::kParticleShape, n);
  p.inv_mass = in.get<double>(cs::kParticleInvMass, n);
  p.inv_inertia = in.get<double>(cs::kParticleInvInertia, n);
  p.mass = in.get<double>(cs::kParticleMass, n);
  splitColumns(in.get<double>(cs::kParticleX, kGearOrder * n), n, p.x);
  splitColumns(in.get<double>(cs::kParticleY, kGearOrder * n), n, p.y);
  splitColumns(in.get<double>(cs::kParticleTheta, kGearOrder * n), n, p.th);
  p.contact_count = in.get<std::uint16_t>(cs::kParticleContactCount, n);
  requireIdsAreIndices(p, in.get<std::int32_t>(cs::kParticleIndexOfId, in.f.length(cs::kParticleIndexOfId)));
  const std::vector<double> forces(n, 0.0);  // recomputed by the first step
  p.fx = p.fy = p.tau = forces;
}

ContactList readContacts(Reader& in, std::size_t m) {
  const auto key = in.get<std::uint64_t>(cs::kContactKey, m);
  const auto a = in.get<std::int32_t>(cs::kContactA, m);
  const auto b = in.get<std::int32_t>(cs::kContactB, m);
  const auto values = in.get<double>(cs::kContactValues, kValuesPerContact * m);
  ContactList contacts(m);
  for (std::size_t k = 0; k < m; ++k) {
    const double* v = values.data() + kValuesPerContact * k;
    contacts[k] = Contact(ContactState{key[k], a[k], b[k], v[0], v[1], v[2], v[3], v[4], v[5], v[6]},
                          ContactForce{v[7], v[8], v[9], v[10]});
  }
  return contacts;
}

}  // namespace

Checkpoint readCheckpoint(const std::string& path) {
  std::unique_ptr<h5::File> file;
  const std::int64_t version = openCheckpoint(path, file);
  const h5::File& f = *file;
  Checkpoint c;
  Hash64 hash;
  try {
    Reader in{f, hash};
    readObjectGraph(in, version, c);
    const auto n = static_cast<std::size_t>(f.attributeInt(cs::kRoot, cs::kParticles));
    const auto m = static_cast<std::size_t>(f.attributeInt(cs::kRoot, cs::kContacts));
    readParticles(in, n, c.world.particles);
    c.contacts = readContacts(in, m);
    c.scene_toml = f.attributeText(cs::kRoot, cs::kSceneToml);
    hash.bytes(c.scene_toml.data(), c.scene_toml.size());
  } catch (const std::exception& e) {
    throw problemWith(path, std::string("damaged: ") + e.what());
  }
  const std::string stored = f.attributeText(cs::kRoot, cs::kChecksum);
  if (stored != hex64(hash.finish()))
    throw problemWith(path, "checksum mismatch (stored " + stored + ", content hashes to " + hex64(hash.finish()) +
                                "): the file is damaged");
  return c;
}

CheckpointFolder::CheckpointFolder(const std::string& run_dir, CheckpointHooks hooks)
    : dir_(run_dir + "/checkpoints"), hooks_(std::move(hooks)) {}

std::string CheckpointFolder::write(const World& w, const ContactList& contacts, const RunProgress& progress,
                                    const std::string& scene_toml, int keep) {
  std::filesystem::create_directories(dir_);
  char name[48];
  std::snprintf(name, sizeof name, "/step_%012llu.h5", static_cast<unsigned long long>(w.step));
  const std::string path = dir_ + name;
  try {
    requireRoom(dir_, checkpointBytes(w, contacts), "checkpoint '" + path + "'");
  } catch (const NoSpace& e) {
    throw CheckpointError(std::string(e.what()) + "; the earlier checkpoints are kept");
  }
  writeCheckpoint(path, w, contacts, progress, scene_toml, hooks_);
  std::error_code ec;
  const std::vector<std::string> all = newestFirst();
  // Never the one just written: a guard's last-good-state checkpoint may be older than others.
  for (std::size_t k = static_cast<std::size_t>(std::max(keep, 1)); k < all.size(); ++k)
    if (all[k] != path) std::filesystem::remove(all[k], ec);
  for (const auto& e : std::filesystem::directory_iterator(dir_, ec))
    if (e.path().extension() == ".tmp") std::filesystem::remove(e.path(), ec);  // killed writes
  return path;
}

std::vector<std::string> CheckpointFolder::newestFirst() const {
  std::vector<std::filesystem::path> found;
  std::error_code ec;
  for (const auto& e : std::filesystem::directory_iterator(dir_, ec)) {
    const std::string s = e.path().filename().string();
    if (s.rfind("step_", 0) == 0 && e.path().extension() == ".h5") found.push_back(e.path());
  }
  std::sort(found.begin(), found.end(), [](const auto& x, const auto& y) { return stepOfName(x) > stepOfName(y); });
  return {found.begin(), found.end()};
}

}  // namespace rods
