// A tiny deposition end to end: the run file's contents, the XDMF index and the picture.
#include "test_dir.hpp"
#include <catch2/catch.hpp>

#include <algorithm>
#include <filesystem>
#include <fstream>

#include "analyze_run.hpp"
#include "density_profile.hpp"
#include "deposition_run.hpp"
#include "hdf5_file.hpp"
#include "xdmf_writer.hpp"

using namespace rods;
using Catch::Contains;

namespace {
// 12 rods of d = 3 fed in 0.02 s at a fixed line 1.6 to 4.6 w above the floor: they land within
// 0.8 s (the relaxation cap), cohesive and frictional.
SceneConfig tinyScene(double relax = 0.8) {
  SceneConfig c = SceneConfig::fromString(
      "[particles]\ncount = 12\naspect_ratio = 3\n"
      "[model]\nbond_number = 100\n"
      "[feed]\nrate = 600\nmode = \"fixed\"\ninsert_height = 1.6\n"
      "[stop]\nke_orders = 12\n"
      "[output]\nsnapshot_interval = 0.2\nseries_interval = 0.01\n",
      "tiny.toml");
  c.set("stop.max_relax_time=" + std::to_string(relax));
  return c;
}
}  // namespace

TEST_CASE("a tiny deposition writes a complete run file, XDMF and picture", "[deposition]") {
  const std::string dir = rods::test::scratchDir("rods-test-deposition").string();
  std::filesystem::remove_all(dir);
  DepositionOptions o;
  o.out_dir = dir;
  o.quiet = true;
  o.threads = 2;
  const DepositionResult r = runDeposition(tinyScene(), o);
  CHECK(r.inserted == 12);
  CHECK(r.stop_reason.find("relaxation time cap") != std::string::npos);
  CHECK(r.sim_time >= 0.8 - 1e-9);  // 12 rods at 600/s, then the relaxation cap
  // The summary's bulk fraction is the analysis's measure of the final state.
  {
    const analysis::Packing final_state = packingFromRunFile(r.run_file);
    CHECK(r.area_fraction > 0);
    CHECK(r.area_fraction == Approx(analysis::areaFraction(final_state, analysis::bulkRegion(final_state))).epsilon(1e-12));
  }

  h5::File f(r.run_file, h5::File::ReadOnly);
  CHECK(f.attributeText("/", "program") == "rods");
  CHECK(f.attributeText("/", "scene_toml").find("count = 12") != std::string::npos);
  CHECK(f.attributeInt("/scene", "particles.count") == 12);
  CHECK(f.attributeReal("/scene", "model.bond_number") == 100.0);
  const auto snaps = f.children("/snapshots");
  REQUIRE(snaps.size() >= 3);  // t = 0, 0.02, 0.04, ...
  const std::string last = "/snapshots/" + snaps.back();
  const auto count = static_cast<std::size_t>(f.attributeInt(last, "count"));
  CHECK(f.readReal(last + "/position").size() == 2 * count);
  CHECK(f.length(last + "/id") == count);
  CHECK(f.length("/final/theta") == 12);
  CHECK(f.length("/final/aspect_ratio") == 12);
  for (double d : f.readReal("/final/aspect_ratio")) CHECK(d == Approx(3.0).epsilon(1e-12));
  const std::size_t rows = f.length("/series/time");
  CHECK(rows >= 10);
  for (const char* s : {"inserted", "kinetic_energy", "contacts", "max_overlap", "steps_per_second"})
    CHECK(f.length(std::string("/series/") + s) == rows);
  const auto contacts = f.readReal("/series/contacts");
  CHECK(*std::max_element(contacts.begin(), contacts.end()) > 0);  // the rods did land
  CHECK(f.length("/final/contacts/force") == 2 * f.length("/final/contacts/key"));
  CHECK(f.attributeText("/final", "stop_reason") == r.stop_reason);

  // Every dataset the XDMF index refers to exists in the run file.
  const auto refs = xdmfReferencedDatasets(r.xdmf_file);
  CHECK(refs.size() >= 6 * (snaps.size() + 1));
  for (const std::string& path : refs) {
    INFO(path);
    CHECK(f.exists(path));
  }
  std::ifstream svg(r.picture_file);
  std::string head(5, '\0');
  svg.read(head.data(), 5);
  CHECK((head == "<?xml" || head.rfind("<svg", 0) == 0));
}

TEST_CASE("the same scene and seed give the same deposit; threads do not matter", "[deposition]") {
  auto finalPositions = [](int threads, const std::string& name) {
    const std::string dir = rods::test::scratchDir(name).string();
    std::filesystem::remove_all(dir);
    DepositionOptions o;
    o.out_dir = dir;
    o.quiet = true;
    o.threads = threads;
    SceneConfig c = tinyScene(0.3);
    c.set("output.picture=false");
    const DepositionResult r = runDeposition(c, o);
    return h5::File(r.run_file, h5::File::ReadOnly).readReal("/final/position");
  };
  const auto a = finalPositions(1, "rods-test-det-1");
  CHECK(a == finalPositions(2, "rods-test-det-2"));
  CHECK(a == finalPositions(3, "rods-test-det-3"));
}

TEST_CASE("output.in_situ adds coordination and rotational energy to the series, through a resume",
          "[deposition][in-situ]") {
  auto run = [](const std::string& name, bool in_situ, std::uint64_t first_leg) {
    const std::string dir = rods::test::scratchDir(name).string();
    std::filesystem::remove_all(dir);
    DepositionOptions o;
    o.out_dir = dir;
    o.quiet = true;
    o.threads = 2;
    SceneConfig c = tinyScene(0.8);
    c.set("output.picture=false");
    c.set(std::string("output.in_situ=") + (in_situ ? "true" : "false"));
    if (first_leg > 0) {
      c.set("stop.max_steps=" + std::to_string(first_leg));
      runDeposition(c, o);
      return resumeDeposition(dir, {"stop.max_steps=0"}, o).run_file;
    }
    return runDeposition(c, o).run_file;
  };
  const std::string plain = run("rods-test-insitu-off", false, 0);
  const std::string whole = run("rods-test-insitu-on", true, 0);
  const std::string resumed = run("rods-test-insitu-resumed", true, 60000);
  {
    const h5::File f(plain, h5::File::ReadOnly);
    CHECK_FALSE(f.exists("/series/coordination"));
    CHECK_FALSE(f.exists("/series/kinetic_rotational"));
  }
  const h5::File f(whole, h5::File::ReadOnly);
  const std::size_t rows = f.length("/series/time");
  REQUIRE(f.length("/series/coordination") == rows);
  REQUIRE(f.length("/series/kinetic_rotational") == rows);
  const auto z = f.readReal("/series/coordination");
  const auto ke = f.readReal("/series/kinetic_energy"), ke_rot = f.readReal("/series/kinetic_rotational");
  for (std::size_t r = 0; r < rows; ++r) CHECK(ke_rot[r] <= ke[r] * (1 + 1e-12));
  // A neighbour pair holds 1 to 4 feature contacts (2 with a wall) and counts twice in z N (once
  // for a wall): contacts / 2 <= z N <= 2 contacts.
  const auto contacts = f.readReal("/series/contacts");
  const double n = 12;
  for (std::size_t r = 0; r < rows; ++r) {
    CHECK(z[r] * n <= 2 * contacts[r] + 1e-9);
    CHECK(z[r] * n >= 0.5 * contacts[r] - 1e-9);
  }
  CHECK(*std::max_element(z.begin(), z.end()) > 0.0);  // the rods landed
  // The analysis node does not change the physics, and a resume keeps the columns.
  const h5::File p(plain, h5::File::ReadOnly), q(resumed, h5::File::ReadOnly);
  CHECK(f.readReal("/final/position") == p.readReal("/final/position"));
  CHECK(q.readReal("/series/coordination") == z);
  CHECK(q.readReal("/series/kinetic_rotational") == ke_rot);
}

TEST_CASE("output.in_situ cannot change on resume", "[deposition][in-situ]") {
  CHECK_FALSE(changeableOnResume("output.in_situ"));
  CHECK(changeableOnResume("output.picture"));
}

TEST_CASE("a feed that the deposit blocks ends the run, not settled, and a longer stall time resumes it",
          "[deposition][stall]") {
  // Rods inserted 1 w above the floor: once the first layer covers the insertion band, no rod
  // fits and none falls out of the way. The guard ends the run 0.3 s after the last insertion.
  const std::string dir = rods::test::scratchDir("rods-test-stall").string();
  std::filesystem::remove_all(dir);
  SceneConfig c = SceneConfig::fromString(
      "[particles]\ncount = 150\naspect_ratio = 2\n"
      "[feed]\nrate = 300\nmode = \"fixed\"\ninsert_height = 1.0\n"
      "[stop]\nfeed_stall_time = 0.3\n"
      "[output]\npicture = false\nsnapshot_interval = 1.0\n",
      "stall.toml");
  DepositionOptions o;
  o.out_dir = dir;
  o.quiet = true;
  o.threads = 1;
  const DepositionResult r = runDeposition(c, o);
  INFO(r.stop_reason);
  CHECK(r.stop_reason.find("feed blocked") != std::string::npos);
  CHECK(r.inserted > 10);
  CHECK(r.inserted < 150);
  CHECK_FALSE(r.settlement.settled);
  h5::File f(r.run_file, h5::File::ReadOnly);
  CHECK(f.attributeInt("/final", "settled") == 0);
  CHECK(f.attributeText("/final", "stop_reason").find("feed blocked") != std::string::npos);
  // The last rod went in at least 0.3 s before the end (series rows every 0.01 s).
  const std::vector<double> t = f.readReal("/series/time"), n = f.readReal("/series/inserted");
  REQUIRE(t.size() > 40);
  std::size_t last_change = 0;
  for (std::size_t k = 1; k < n.size(); ++k)
    if (n[k] != n[k - 1]) last_change = k;
  CHECK(t.back() - t[last_change] >= 0.3 - 0.011);
  CHECK(t.back() - t[last_change] <= 0.3 + 0.011);

  // Resumed with the same settings, it is finished; with a longer stall time, it goes on.
  const DepositionResult same = resumeDeposition(dir, {}, o);
  CHECK(same.already_finished);
  const DepositionResult longer = resumeDeposition(dir, {"stop.feed_stall_time=0.5", "stop.max_steps=" +
                                                          std::to_string(r.steps + 20000)}, o);
  CHECK_FALSE(longer.already_finished);
  CHECK(longer.steps > r.steps);
}

// (moved from test_scene_config, which links io only)
TEST_CASE("an unwritable output folder is an error before any work", "[config]") {
  SceneConfig c;
  c.set("particles.count=3");
  DepositionOptions o;
  o.out_dir = "/etc/passwd/run";  // below a regular file: cannot be created, even as root
  o.quiet = true;
  CHECK_THROWS_AS(runDeposition(c, o), ConfigError);
  CHECK_THROWS_WITH(runDeposition(c, o), Contains("/etc/passwd/run") && Contains("not writable"));
}
