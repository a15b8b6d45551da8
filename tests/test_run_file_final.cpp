// RunFile::writeFinal read back: /final's attributes, every column of /final/contacts and its
// network, and /final/walls equal the state written, and run.xmf's index names them. The
// contacts are made by hand with a distinct value in every field, so that a column written from
// the wrong field, in the wrong order or with the wrong width shows.
#include "test_dir.hpp"
#include <catch2/catch.hpp>

#include <filesystem>

#include "contact_network.hpp"
#include "core_geometry.hpp"
#include "feature_key.hpp"
#include "hash64.hpp"
#include "run_file.hpp"
#include "state_hash.hpp"

using namespace rods;
namespace fs = std::filesystem;

namespace {

// Box 30 x 20 (3 walls), two rods of d = 3: one on the floor, one leaning on it.
World twoRods() {
  World w;
  addBox(w, 30, 20);
  const auto rod = w.addShape(makeRod(3));
  w.addParticle(rod, Vec2(10, 0.5), 0.0);
  w.addParticle(rod, Vec2(12, 1.6), 0.4);
  return w;
}

Contact contact(const World& w, int a, int b, double base) {
  Contact c;
  c.a = a;
  c.b = b;
  c.key = FeatureKey::pack(w.particles.id[a], w.particles.id[b], 1, 1, 0);
  c.nx = 0.6, c.ny = 0.8;
  c.px = base + 1, c.py = base + 2;
  c.delta = 1e-3 * base;
  c.fx = base + 3, c.fy = -(base + 4);
  return c;
}

}  // namespace

TEST_CASE("the final state's attributes, contacts, network and walls read back as written", "[io][run_file]") {
  const fs::path dir = test::scratchDir("rods_test_run_file_final");
  fs::remove_all(dir);
  fs::create_directories(dir);
  const std::string path = (dir / "run.h5").string();
  const World w = twoRods();
  const int m0 = w.particles.first_mobile;
  const ContactList contacts{contact(w, 0, m0, 10), contact(w, m0, m0 + 1, 20)};
  Settlement st;
  st.settled = false;
  st.rods_in_flight = 1;
  st.ke_decades = 2.5;
  st.ke_orders = 4;
  XdmfIndex index;
  {
    RunFile run(path, SceneConfig(), "run-1");
    run.writeFinal(w, contacts, "max_steps", 12.5, st);
    index = run.xdmfIndex();
    run.close();
  }
  const h5::File f(path, h5::File::ReadOnly);
  CHECK(f.attributeText("/final", "stop_reason") == "max_steps");
  CHECK(f.attributeInt("/final", "settled") == 0);
  CHECK(f.attributeInt("/final", "rods_in_flight") == 1);
  CHECK(f.attributeReal("/final", "ke_decades") == 2.5);
  CHECK(f.attributeReal("/final", "ke_orders") == 4);
  CHECK(f.attributeReal("/final", "wall_seconds") == 12.5);
  CHECK(f.attributeText("/final", "state_hash") == hex64(stateHash(w, contacts)));
  CHECK(readSettlement(f).rods_in_flight == 1);

  // The contacts, a row each.
  CHECK(f.read<std::uint64_t>("/final/contacts/key") == std::vector<std::uint64_t>{contacts[0].key, contacts[1].key});
  CHECK(f.read<std::uint32_t>("/final/contacts/a") == std::vector<std::uint32_t>{0, std::uint32_t(m0)});
  CHECK(f.read<std::uint32_t>("/final/contacts/b") == std::vector<std::uint32_t>{std::uint32_t(m0), std::uint32_t(m0 + 1)});
  CHECK(f.readReal("/final/contacts/normal") == std::vector<double>{0.6, 0.8, 0.6, 0.8});
  CHECK(f.readReal("/final/contacts/point") == std::vector<double>{11, 12, 21, 22});
  CHECK(f.readReal("/final/contacts/overlap") == std::vector<double>{1e-2, 2e-2});
  CHECK(f.readReal("/final/contacts/force") == std::vector<double>{13, -14, 23, -24});

  // The network beside them: three points per contact, a line of three nodes each.
  const ContactNetwork net = contactNetwork(w, contacts);
  CHECK(f.readReal("/final/contacts/network_points") == net.points);
  CHECK(f.read<std::uint32_t>("/final/contacts/network_cells") == std::vector<std::uint32_t>{0, 1, 2, 3, 4, 5});
  CHECK(f.readReal("/final/contacts/normal_force") == net.normal_force);
  CHECK(f.readReal("/final/contacts/tangential_force") == net.tangential_force);
  CHECK(f.read<std::uint8_t>("/final/contacts/cohesive") == net.cohesive);

  // The walls: endpoints and radius from the world, their cores as for viewers (float32).
  std::vector<double> ends;
  for (int i = 0; i < m0; ++i) {
    Vec2 q0, q1;
    coreSegment(w, i, q0, q1);
    ends.insert(ends.end(), {q0.x(), q0.y(), q1.x(), q1.y()});
  }
  CHECK(f.readReal("/final/walls/endpoints") == ends);
  CHECK(f.readReal("/final/walls/radius") == std::vector<double>(m0, 0.5));
  const CoreGeometry walls = coreGeometry(w, 0, m0);
  CHECK(f.read<float>("/final/walls/core/points") == std::vector<float>(walls.points.begin(), walls.points.end()));
  CHECK(f.read<float>("/final/walls/core/radius") == std::vector<float>(walls.radius.begin(), walls.radius.end()));
  CHECK(f.read<std::uint32_t>("/final/walls/core/cells") == walls.cells);

  // What run.xmf shows of them.
  CHECK(index.walls.group == "/final/walls");
  CHECK(index.walls.count == std::size_t(m0));
  CHECK(index.walls.core_points == walls.radius.size());
  CHECK(index.walls.core_cells == walls.cells.size());
  CHECK(index.contacts.group == "/final/contacts");
  CHECK(index.contacts.count == 2);
  REQUIRE(index.snapshots.size() == 1);
  CHECK(index.snapshots.back().group == "/final");
  fs::remove_all(dir);
}
