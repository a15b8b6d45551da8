// Checkpoints: bit-exact round trips, resume equal to an uninterrupted run (any thread counts),
// and clear rejection of damaged, foreign or incompatible checkpoints with fallback to a good one.
#include "test_dir.hpp"
#include <catch2/catch.hpp>

#include <hdf5.h>

#include <filesystem>
#include <fstream>

#include "checkpoint.hpp"
#include "deposition_run.hpp"
#include "feeder.hpp"
#include "graph_stepper.hpp"
#include "hash64.hpp"
#include "hdf5_file.hpp"
#include "state_hash.hpp"
#include "world_archive.hpp"

using namespace rods;
namespace fs = std::filesystem;

namespace {

// 40 cohesive frictional rods of d = 3 fed at a fixed line 1-4 w above the floor, under a strong
// gravity (g = 400: they land within 0.13 s) so that contacts, springs and cohesion are all
// active by step 20000 (t = 0.1 s) while the feed (1000 rods/s) is still running at step 6000.
SceneConfig pileScene(std::uint64_t max_steps) {
  SceneConfig c = SceneConfig::fromString(
      "[particles]\ncount = 40\naspect_ratio = 3\n"
      "[model]\nbond_number = 100\ngravity = 400\n"
      "[feed]\nrate = 1000\nmode = \"fixed\"\ninsert_height = 1.6\n"
      "[stop]\nke_orders = 12\nmax_relax_time = 10\n"
      "[output]\nsnapshot_interval = 0.02\nseries_interval = 0.005\npicture = false\n"
      "[checkpoint]\nevery_minutes = 0\n",
      "pile.toml");
  c.set("stop.max_steps=" + std::to_string(max_steps));
  return c;
}

std::string freshDir(const std::string& name) {
  const fs::path p = rods::test::scratchDir("rods-test-ckpt-" + name);
  fs::remove_all(p);
  return p.string();
}

DepositionResult deposit(const SceneConfig& scene, const std::string& dir, int threads) {
  DepositionOptions o;
  o.out_dir = dir;
  o.quiet = true;
  o.threads = threads;
  return runDeposition(scene, o);
}

DepositionResult resume(const std::string& path, const std::vector<std::string>& sets, int threads) {
  DepositionOptions o;
  o.quiet = true;
  o.threads = threads;
  return resumeDeposition(path, sets, o);
}

std::string finalHash(const std::string& run_dir) {
  return h5::File(run_dir + "/run.h5", h5::File::ReadOnly).attributeText("/final", "state_hash");
}

// Everything a run file holds that does not depend on the wall clock.
void requireSameOutput(const std::string& dir_a, const std::string& dir_b) {
  const h5::File a(dir_a + "/run.h5", h5::File::ReadOnly), b(dir_b + "/run.h5", h5::File::ReadOnly);
  for (const char* s : {"time", "inserted", "kinetic_energy", "contacts", "max_overlap"}) {
    INFO(s);
    CHECK(a.readReal(std::string("/series/") + s) == b.readReal(std::string("/series/") + s));
  }
  const auto snaps = a.children("/snapshots");
  REQUIRE(snaps == b.children("/snapshots"));
  for (const std::string& s : snaps) {
    INFO(s);
    for (const char* d : {"position", "velocity", "theta", "omega"})
      CHECK(a.readReal("/snapshots/" + s + "/" + d) == b.readReal("/snapshots/" + s + "/" + d));
  }
  CHECK(a.readReal("/final/position") == b.readReal("/final/position"));
  CHECK(a.readReal("/final/contacts/force") == b.readReal("/final/contacts/force"));
}

void flipByteOfDataset(const std::string& file, const std::string& dataset, std::size_t byte) {
  haddr_t offset = HADDR_UNDEF;
  {
    const h5::File f(file, h5::File::ReadOnly);
    const hid_t ds = H5Dopen2(f.id(), dataset.c_str(), H5P_DEFAULT);
    REQUIRE(ds >= 0);
    offset = H5Dget_offset(ds);  // contiguous layout: the raw bytes start here
    H5Dclose(ds);
  }
  REQUIRE(offset != HADDR_UNDEF);
  std::fstream io(file, std::ios::in | std::ios::out | std::ios::binary);
  io.seekg(static_cast<std::streamoff>(offset + byte));
  char c = 0;
  io.read(&c, 1);
  c ^= 0x10;
  io.seekp(static_cast<std::streamoff>(offset + byte));
  io.write(&c, 1);
}

std::string rejection(const std::string& path) {
  try {
    readCheckpoint(path);
  } catch (const CheckpointError& e) {
    return e.what();
  }
  return "accepted";
}

}  // namespace

TEST_CASE("a checkpoint restores the world bit-exactly and continues identically", "[checkpoint]") {
  const SceneConfig scene = pileScene(0);
  World w = DepositionSpec::from(scene).world();
  Feeder feeder = [&] {
    FeedSpec f;
    f.count = 40;
    f.aspect_ratio = 3;
    f.box_width = 60;
    f.box_height = 200;
    f.mode = FeedMode::FixedHeight;
    f.insert_height = 1.6;
    f.rate = 1000;
    return Feeder(f, static_cast<std::uint32_t>(w.shapes.size() - 1));
  }();
  GraphStepper stepper(w, GraphOptions{2});
  for (int s = 0; s < 20000; ++s) {
    if (!feeder.done() && feeder.feed(w, w.time) > 0) stepper.particlesChanged();
    stepper.step();
  }
  const ContactList contacts = stepper.contacts();
  REQUIRE(contacts.size() > 10);
  bool has_spring = false;
  for (const Contact& c : contacts) has_spring |= c.xi_x != 0 || c.xi_y != 0;
  REQUIRE(has_spring);

  RunProgress pr;
  pr.run_id = "0123456789abcdef";
  pr.feeder_inserted = feeder.inserted();
  pr.feeder_random = feeder.randomState();
  pr.feed_end_time = 0.04;
  pr.ke_ref = 1.5e-3;
  pr.ke = 2.5e-4;
  pr.landed_time = 0.07;
  pr.last_insertion_time = 0.035;
  pr.wall_seconds = 12.5;
  pr.series_rows = 7;
  pr.snapshots = 3;
  const std::string dir = freshDir("roundtrip");
  fs::create_directories(dir);
  const std::string path = dir + "/step.h5";
  writeCheckpoint(path, w, contacts, pr, scene.toToml());
  CHECK_FALSE(fs::exists(path + ".tmp"));

  Checkpoint c = readCheckpoint(path);
  World& r = c.world;
  CHECK(stateHash(r, c.contacts) == stateHash(w, contacts));
  CHECK(h5::File(path, h5::File::ReadOnly).attributeText("/", "state_hash") == hex64(stateHash(w, contacts)));
  CHECK(r.step == w.step);
  CHECK(r.time == w.time);
  CHECK(r.integrator == w.integrator);
  CHECK(r.gear_c0 == w.gear_c0);
  CHECK(r.params.k_n == w.params.k_n);
  CHECK(r.params.cohesion_force == w.params.cohesion_force);
  CHECK(r.params.gravity == w.params.gravity);
  REQUIRE(r.shapes.size() == w.shapes.size());
  for (std::size_t k = 0; k < w.shapes.size(); ++k) {
    CHECK(r.shapes[k].vertices == w.shapes[k].vertices);
    CHECK(r.shapes[k].radius == w.shapes[k].radius);
  }
  CHECK(r.particles.id == w.particles.id);
  CHECK(r.particles.mass == w.particles.mass);
  CHECK(r.particles.inv_inertia == w.particles.inv_inertia);
  CHECK(r.particles.x == w.particles.x);
  CHECK(r.particles.th == w.particles.th);
  CHECK(r.particles.contact_count == w.particles.contact_count);
  CHECK(r.particles.first_mobile == w.particles.first_mobile);
  REQUIRE(c.contacts.size() == contacts.size());
  for (std::size_t k = 0; k < contacts.size(); ++k) {
    const Contact &x = c.contacts[k], &y = contacts[k];
    CHECK((x.key == y.key && x.a == y.a && x.b == y.b && x.xi_x == y.xi_x && x.xi_y == y.xi_y &&
           x.fx == y.fx && x.tau_b == y.tau_b && x.delta == y.delta));
  }
  CHECK(c.progress.run_id == pr.run_id);
  CHECK(c.progress.feeder_inserted == pr.feeder_inserted);
  CHECK(c.progress.feeder_random == pr.feeder_random);
  CHECK(c.progress.ke_ref == pr.ke_ref);
  CHECK(c.progress.landed_time == pr.landed_time);
  CHECK(c.progress.last_insertion_time == pr.last_insertion_time);  // format 3
  CHECK(c.progress.series_rows == 7);
  CHECK(c.scene_toml == scene.toToml());

  // Continue both: the original with its stepper, the restored world with a new one (1 thread).
  Feeder restored(feeder.spec(), static_cast<std::uint32_t>(r.shapes.size() - 1));
  restored.restore(c.progress.feeder_inserted, c.progress.feeder_random);
  GraphStepper again(r, GraphOptions{1}, c.contacts);
  for (int s = 0; s < 10000; ++s) {
    if (!feeder.done() && feeder.feed(w, w.time) > 0) stepper.particlesChanged();
    stepper.step();
    if (!restored.done() && restored.feed(r, r.time) > 0) again.particlesChanged();
    again.step();
  }
  CHECK(stateHash(r, again.contacts()) == stateHash(w, stepper.contacts()));
}

TEST_CASE("resume in a new session equals the uninterrupted run, for 1 and 2 threads", "[checkpoint]") {
  constexpr std::uint64_t S = 40000;
  const std::string whole = freshDir("whole");
  deposit(pileScene(S), whole, 1);
  for (const auto& [first, second] : {std::pair{1, 1}, std::pair{2, 2}, std::pair{1, 2}}) {
    INFO("threads " << first << " then " << second);
    const std::string split = freshDir("split-" + std::to_string(first) + std::to_string(second));
    const DepositionResult half = deposit(pileScene(S / 2), split, first);
    REQUIRE(half.steps == S / 2);
    // The checkpoint holds springs and cohesive contacts, so the resume has history to restore.
    REQUIRE(h5::File(half.checkpoint_file, h5::File::ReadOnly).attributeInt("/", "contacts") > 10);
    const DepositionResult rest = resume(split, {"stop.max_steps=" + std::to_string(S)}, second);
    CHECK(rest.steps == S);
    CHECK(finalHash(split) == finalHash(whole));
    requireSameOutput(whole, split);
  }
}

TEST_CASE("a world file keeps ids equal to indices and refuses one that does not", "[checkpoint]") {
  World w;
  addBox(w, 20.0, 10.0);
  const std::uint32_t rod = w.addShape(makeRod(3.0));
  for (int k = 0; k < 4; ++k) REQUIRE(w.addParticle(rod, Vec2(3.0 + 4 * k, 2.0), 0.0) == static_cast<std::uint32_t>(3 + k));
  const std::string dir = freshDir("ids");
  fs::create_directories(dir);
  Contact c;
  c.key = 42;
  c.xi_x = 0.25;
  WorldState s{w, {c}};
  saveWorldBinary(s, dir + "/good.bin");
  const WorldState back = loadWorldBinary(dir + "/good.bin");
  CHECK(back.world.particles.id == w.particles.id);
  REQUIRE(back.contacts.size() == 1);
  CHECK((back.contacts[0].key == 42 && back.contacts[0].xi_x == 0.25));
  s.world.particles.id[4] = 9;
  saveWorldBinary(s, dir + "/bad.bin");
  CHECK_THROWS_WITH(loadWorldBinary(dir + "/bad.bin"), Catch::Contains("particle 4 has id 9"));
}

TEST_CASE("bad checkpoints are rejected with the file and the problem", "[checkpoint]") {
  const std::string dir = freshDir("bad");
  const DepositionResult r = deposit(pileScene(24000), dir, 2);
  const std::string good = r.checkpoint_file;
  REQUIRE(rejection(good) == "accepted");
  const auto copy = [&](const std::string& name) {
    const std::string p = dir + "/" + name;
    fs::copy_file(good, p, fs::copy_options::overwrite_existing);
    return p;
  };

  const std::string truncated = copy("truncated.h5");
  fs::resize_file(truncated, fs::file_size(truncated) / 2);
  CHECK_THAT(rejection(truncated), Catch::Contains(truncated) && Catch::Contains("not a readable HDF5 file"));

  const std::string flipped = copy("flipped.h5");
  flipByteOfDataset(flipped, "/particles/x", 1000);
  CHECK_THAT(rejection(flipped), Catch::Contains(flipped) && Catch::Contains("checksum mismatch"));
  const std::string flipped_contacts = copy("flipped-contacts.h5");
  flipByteOfDataset(flipped_contacts, "/contacts/values", 8 * 5 + 3);  // a spring elongation
  CHECK_THAT(rejection(flipped_contacts), Catch::Contains("checksum mismatch"));

  const std::string future = copy("future.h5");
  h5::File(future, h5::File::ReadWrite).setAttribute("/", "format_version", std::int64_t{99});
  CHECK_THAT(rejection(future), Catch::Contains("format version 99") && Catch::Contains("reads versions 1 to 3"));

  CHECK_THAT(rejection(dir + "/run.h5"), Catch::Contains("not a rods checkpoint"));
  CHECK_THAT(rejection(dir + "/missing.h5"), Catch::Contains("no such file"));
  std::ofstream(dir + "/text.h5") << "not hdf5 at all";
  CHECK_THAT(rejection(dir + "/text.h5"), Catch::Contains("not a readable HDF5 file"));
}

TEST_CASE("resume skips bad and foreign checkpoints and falls back to the newest good one", "[checkpoint]") {
  constexpr std::uint64_t S = 24000;
  const std::string whole = freshDir("fallback-whole");
  deposit(pileScene(S), whole, 2);

  // Checkpoints at 4000, 8000, 12000 (the end); then damage the newest and plant another run's
  // checkpoint with a higher step.
  const std::string dir = freshDir("fallback");
  SceneConfig scene = pileScene(12000);
  scene.set("checkpoint.every_steps=4000");
  scene.set("checkpoint.keep=3");
  deposit(scene, dir, 2);
  const std::vector<std::string> ckpts = CheckpointFolder(dir).newestFirst();
  REQUIRE(ckpts.size() == 3);
  CHECK(ckpts[0].find("step_000000012000.h5") != std::string::npos);
  CHECK(ckpts[2].find("step_000000004000.h5") != std::string::npos);
  fs::resize_file(ckpts[0], fs::file_size(ckpts[0]) / 3);

  const std::string other = freshDir("fallback-other");
  SceneConfig other_scene = pileScene(16000);
  other_scene.set("run.seed=7");
  const DepositionResult o = deposit(other_scene, other, 2);
  const std::string planted = dir + "/checkpoints/step_000000016000.h5";
  fs::copy_file(o.checkpoint_file, planted);

  // A folder with only bad ones: the error lists every problem.
  const std::string all_bad = freshDir("fallback-none");
  fs::create_directories(all_bad + "/checkpoints");
  fs::copy_file(ckpts[0], all_bad + "/checkpoints/step_000000000001.h5");

  const DepositionResult r = resume(dir, {"stop.max_steps=" + std::to_string(S)}, 1);
  CHECK(r.steps == S);
  CHECK(finalHash(dir) == finalHash(whole));  // continued from step 8000
  requireSameOutput(whole, dir);
  CHECK_THROWS_WITH(resume(all_bad, {}, 1), Catch::Contains("no usable checkpoint") &&
                                                Catch::Contains("not a readable HDF5 file"));
  CHECK_THROWS_WITH(resume(freshDir("fallback-empty"), {}, 1), Catch::Contains("neither a run folder"));
}

TEST_CASE("resume accepts new output and stop settings and refuses physics changes", "[checkpoint]") {
  const std::string dir = freshDir("settings");
  deposit(pileScene(6000), dir, 2);
  CHECK_THROWS_AS(resume(dir, {"model.k_n=2000"}, 1), ConfigError);
  CHECK_THROWS_WITH(resume(dir, {"model.k_n=2000", "run.seed=5", "stop.max_steps=9000"}, 1),
                    Catch::Contains("physics settings cannot change") && Catch::Contains("model.k_n: 1000.0 -> 2000.0") &&
                        Catch::Contains("run.seed: 1 -> 5"));
  const DepositionResult r = resume(dir, {"stop.max_steps=9000", "output.series_interval=0.001"}, 1);
  CHECK(r.steps == 9000);
  const h5::File f(dir + "/run.h5", h5::File::ReadOnly);
  CHECK(f.attributeReal("/scene", "output.series_interval") == 0.001);
  // Rows every 0.005 s up to step 6000 (t = 0.03), then every 0.001 s up to t = 0.045.
  CHECK(f.length("/series/time") == 6 + 15);
}

TEST_CASE("a checkpoint folder keeps the newest files and clears killed writes", "[checkpoint]") {
  const std::string dir = freshDir("folder");
  World w = DepositionSpec::from(pileScene(0)).world();
  CheckpointFolder folder(dir);
  RunProgress pr;
  fs::create_directories(folder.dir());
  std::ofstream(folder.dir() + "/step_000000000099.h5.tmp") << "half-written";
  for (std::uint64_t s : {10, 20, 30, 40, 50}) {
    w.step = s;
    folder.write(w, {}, pr, "", 2);
  }
  const auto kept = folder.newestFirst();
  REQUIRE(kept.size() == 2);
  CHECK(kept[0] == folder.dir() + "/step_000000000050.h5");
  CHECK(kept[1] == folder.dir() + "/step_000000000040.h5");
  CHECK_FALSE(fs::exists(folder.dir() + "/step_000000000099.h5.tmp"));
  // An older state written last (a guard's last good state) is kept even beyond `keep`.
  w.step = 5;
  const std::string older = folder.write(w, {}, pr, "", 2);
  CHECK(fs::exists(older));
  CHECK(folder.newestFirst().size() == 3);
}
