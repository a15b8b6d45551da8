// A tiny deposition end to end: the run file's contents, the XDMF index and the picture.
#include <catch2/catch.hpp>

#include <algorithm>
#include <filesystem>
#include <fstream>

#include "deposition_run.hpp"
#include "hdf5_file.hpp"
#include "xdmf_writer.hpp"

using namespace rods;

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
  const std::string dir = (std::filesystem::temp_directory_path() / "rods-test-deposition").string();
  std::filesystem::remove_all(dir);
  DepositionOptions o;
  o.out_dir = dir;
  o.quiet = true;
  o.threads = 2;
  const DepositionResult r = runDeposition(tinyScene(), o);
  CHECK(r.inserted == 12);
  CHECK(r.stop_reason.find("relaxation time cap") != std::string::npos);
  CHECK(r.sim_time >= 0.8 - 1e-9);  // 12 rods at 600/s, then the relaxation cap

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
    const std::string dir = (std::filesystem::temp_directory_path() / name).string();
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
