// The cell broadphase finds exactly the overlapping bounding-box pairs, each once.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <vector>

#include "broadphase.hpp"
#include "random.hpp"
#include "random_pile.hpp"
#include "step_kernels.hpp"

using namespace rods;

namespace {
std::vector<std::uint64_t> bruteForce(const std::vector<Aabb>& b, const std::vector<std::uint32_t>& id,
                                      int first_mobile) {
  std::vector<std::uint64_t> out;
  for (size_t i = 0; i < b.size(); ++i)
    for (size_t j = i + 1; j < b.size(); ++j) {
      if (static_cast<int>(j) < first_mobile || !b[i].overlaps(b[j])) continue;
      const auto lo = std::min(id[i], id[j]), hi = std::max(id[i], id[j]);
      out.push_back(std::uint64_t(lo) << 32 | hi);
    }
  std::sort(out.begin(), out.end());
  return out;
}
}  // namespace

TEST_CASE("cell broadphase equals brute force on random elongated boxes", "[broadphase]") {
  Random rng(3);
  for (double cell : {0.3, 1.0, 4.0, 50.0}) {
    std::vector<Aabb> boxes;
    std::vector<std::uint32_t> ids;
    // Two fixed "walls" first, one long box crossing everything and one far outside.
    boxes.push_back({-1, -1, 41, 0});
    boxes.push_back({-1000, -1000, -999, -999});
    for (int i = 0; i < 400; ++i) {
      const double x = rng.uniform(0, 40), y = rng.uniform(0, 30);
      const double wx = rng.uniform(0.2, 10), wy = rng.uniform(0.2, 10);
      boxes.push_back({x, y, x + wx, y + wy});
    }
    // A box exactly on a cell border and one far away (grid coarsening).
    boxes.push_back({4.0, 4.0, 5.0, 5.0});
    boxes.push_back({5000, 5000, 5001, 5001});
    for (size_t i = 0; i < boxes.size(); ++i) ids.push_back(static_cast<std::uint32_t>(boxes.size() - 1 - i));
    CellBroadphase bp;
    std::vector<std::uint64_t> pairs;
    bp.findPairs(boxes, ids.data(), 2, cell, pairs);
    INFO("cell size " << cell);
    CHECK(pairs == bruteForce(boxes, ids, 2));
    CHECK(bp.cellCount() <= 8 * static_cast<int>(boxes.size()) + 64);
  }
}

TEST_CASE("no mobile particles: no pairs", "[broadphase]") {
  std::vector<Aabb> boxes{{0, 0, 1, 1}, {0, 0, 1, 1}};
  std::vector<std::uint32_t> ids{0, 1};
  CellBroadphase bp;
  std::vector<std::uint64_t> pairs{99};
  bp.findPairs(boxes, ids.data(), 2, 1.0, pairs);
  CHECK(pairs.empty());
}

TEST_CASE("springs are carried by feature key and dropped when the key vanishes", "[cache]") {
  std::vector<Contact> prev(3), next(3);
  prev[0].key = 10; prev[0].xi_x = 1;
  prev[1].key = 20; prev[1].xi_x = 2;
  prev[2].key = 30; prev[2].xi_x = 3;
  next[0].key = 5;
  next[1].key = 20;
  next[2].key = 31;
  carrySprings(prev, next.data(), next.size());
  CHECK(next[0].xi_x == 0);
  CHECK(next[1].xi_x == 2);
  CHECK(next[2].xi_x == 0);
}

TEST_CASE("rod pairs dropped across a core line cannot touch before the skin finds pairs again",
          "[broadphase][skin]") {
  // A loose random pile of d = 6 rods in a box: many tilted neighbours with overlapping boxes.
  RandomPileSpec spec;
  spec.count = 250;
  spec.aspect_ratio = 6.0;
  spec.tries = 4;
  World w = makeRandomPile(spec);
  const ParticleStore& p = w.particles;
  const double skin = 0.3;  // w: a large skin makes the moves below large
  WorldGeometry g;
  g.layout(w);
  computeGeometry(w, g, 0, p.size());
  std::vector<Aabb> grown;
  for (int i = 0; i < p.size(); ++i) {
    const Aabb b = g.boxOf(w, i, 0.0);
    grown.push_back(Aabb{b.x0 - skin / 2, b.y0 - skin / 2, b.x1 + skin / 2, b.y1 + skin / 2});
  }
  std::vector<std::uint64_t> pairs = bruteForce(grown, p.id, p.first_mobile);
  const std::vector<std::uint64_t> all = pairs;
  dropSeparatedRodPairs(w, g, pairs, std::sqrt(2.0) * skin);
  // Some pairs go, and those kept stay in order.
  CHECK(pairs.size() < all.size() * 9 / 10);
  CHECK(std::is_sorted(pairs.begin(), pairs.end()));
  CHECK(std::includes(all.begin(), all.end(), pairs.begin(), pairs.end()));

  // Move every rod as far as the skin allows before pairs are found again: each vertex less than
  // skin / 2 along x and along y (centre shift plus vertex reach times the turn, as the stepper
  // measures it). Every pair in contact afterwards must still be among the kept pairs.
  Random rng(11);
  const double reach = 0.5 * (spec.aspect_ratio - 1.0);
  int touching = 0;
  for (int trial = 0; trial < 20; ++trial) {
    World moved = w;
    for (int i = p.first_mobile; i < p.size(); ++i) {
      const double turn = rng.uniform(-1.0, 1.0) * 0.2 * skin / reach;
      const double budget = 0.499 * skin - reach * std::abs(turn);
      moved.particles.x[0][i] += rng.uniform(-budget, budget);
      moved.particles.y[0][i] += rng.uniform(-budget, budget);
      moved.particles.th[0][i] += turn;
    }
    WorldGeometry gm;
    gm.layout(moved);
    computeGeometry(moved, gm, 0, p.size());
    for (const std::uint64_t pair : all) {
      const int a = static_cast<int>(pair >> 32), b = static_cast<int>(static_cast<std::uint32_t>(pair));
      int hits = 0;
      forEachFeatureContact(gm.shapeOf(moved, a), gm.shapeOf(moved, b), 0.0,
                            [&](int, int, int, const VertexEdgeHit&) { ++hits; });
      if (hits == 0) continue;
      ++touching;
      INFO("trial " << trial << ": pair " << (pair >> 32) << "-" << (pair & 0xffffffffu) << " touches");
      CHECK(std::binary_search(pairs.begin(), pairs.end(), pair));
    }
  }
  CHECK(touching > 20 * 100);  // the moves make many contacts, so the check above has teeth
}

TEST_CASE("a box computed from the stored vertices is bit for bit the one the geometry pass gave",
          "[broadphase][geometry]") {
  // Rods of two lengths and a triangle (the general path), at random poses.
  World w;
  w.addShape(makeRod(3));
  w.addShape(makeRod(10, 0.5));
  w.addShape(makeSpheropolygon({Vec2(0, 0), Vec2(2, 0.3), Vec2(0.4, 1.7)}, 0.25));
  Random rng(5);
  for (int i = 0; i < 300; ++i) {
    w.addParticle(static_cast<std::uint32_t>(i % 3), Vec2(rng.uniform(-50, 50), rng.uniform(0, 80)), rng.uniform(-7, 7));
  }
  WorldGeometry g;
  g.layout(w);
  const double margin = 0.137;
  int differ = 0;
  for (int i = 0; i < w.particles.size(); ++i) {
    const Aabb a = computeGeometryOf(w, g, margin, i);
    const Aabb b = g.boxOf(w, i, margin);
    differ += (a.x0 == b.x0 && a.y0 == b.y0 && a.x1 == b.x1 && a.y1 == b.y1) ? 0 : 1;
    // and it holds the particle: every vertex inside, radius + margin / 2 away from each side
    const WorldShape s = g.shapeOf(w, i);
    for (int k = 0; k < s.vertex_count; ++k) {
      CHECK(s.vx[k] - b.x0 >= s.radius + 0.5 * margin - 1e-12);
      CHECK(b.y1 - s.vy[k] >= s.radius + 0.5 * margin - 1e-12);
    }
  }
  CHECK(differ == 0);
}

TEST_CASE("the rod-only narrowphase gives the general path's contacts and statistics",
          "[broadphase][narrowphase]") {
  // A cohesive random pile squeezed towards its floor so that rods overlap, some deeply enough
  // for crossing cores, and some pairs lie in the band just beyond d_c that is detected but not
  // counted.
  RandomPileSpec spec;
  spec.count = 300;
  spec.aspect_ratio = 4.0;
  spec.bond_number = 1e3;
  spec.tries = 4;
  World w = makeRandomPile(spec);
  ParticleStore& p = w.particles;
  for (int i = p.first_mobile; i < p.size(); ++i) {
    p.y[0][i] *= 0.8;
    if (i % 7 == 0) p.th[0][i] += 0.8;  // turned across its neighbours: crossing cores
  }
  WorldGeometry g;
  g.layout(w);
  REQUIRE(g.rods_only);
  computeGeometry(w, g, 0, p.size());
  REQUIRE(w.params.hasCohesion());
  const double range = 0.05;  // w: wider than d_c, for many pairs detected beyond it
  std::vector<Aabb> boxes;
  for (int i = 0; i < p.size(); ++i) boxes.push_back(g.boxOf(w, i, range));
  const std::vector<std::uint64_t> pairs = bruteForce(boxes, p.id, p.first_mobile);

  std::vector<Contact> fast, general;
  NarrowphaseStats fast_stats, general_stats;
  narrowphase(w, g, pairs.data(), 0, pairs.size(), range, fast, fast_stats);
  g.rods_only = false;  // the path for any shapes: the same vertex-edge tests, one at a time
  narrowphase(w, g, pairs.data(), 0, pairs.size(), range, general, general_stats);

  // The statistics, counted from the contacts and the cores themselves.
  std::uint64_t in_range = 0, crossings = 0;
  double deepest = 0.0;
  for (const Contact& c : general) {
    if (c.delta >= -w.params.contactRange()) ++in_range;
    deepest = std::max(deepest, c.delta);
  }
  for (const std::uint64_t pair : pairs) {
    const WorldShape a = g.shapeOf(w, static_cast<int>(pair >> 32));
    const WorldShape b = g.shapeOf(w, static_cast<int>(static_cast<std::uint32_t>(pair)));
    crossings += segmentsCross(Vec2(a.vx[0], a.vy[0]), Vec2(a.vx[1], a.vy[1]), Vec2(b.vx[0], b.vy[0]),
                               Vec2(b.vx[1], b.vy[1]));
  }
  INFO(general.size() << " contacts, " << in_range << " in range, " << crossings << " crossings, deepest " << deepest);
  CHECK(general.size() > in_range);  // the sample has pairs just beyond d_c
  CHECK(crossings > 0);
  CHECK(deepest > 0.05);
  CHECK(general_stats.contacts == in_range);
  CHECK(general_stats.core_crossings == crossings);
  CHECK(general_stats.max_overlap == deepest);
  CHECK(fast_stats.contacts == general_stats.contacts);
  CHECK(fast_stats.core_crossings == general_stats.core_crossings);
  CHECK(fast_stats.max_overlap == general_stats.max_overlap);
  REQUIRE(fast.size() == general.size());
  for (std::size_t k = 0; k < fast.size(); ++k) {
    INFO("contact " << k);
    REQUIRE(fast[k].key == general[k].key);
    CHECK(fast[k].a == general[k].a);
    CHECK(fast[k].b == general[k].b);
    CHECK(fast[k].nx == general[k].nx);
    CHECK(fast[k].ny == general[k].ny);
    CHECK(fast[k].px == general[k].px);
    CHECK(fast[k].py == general[k].py);
    CHECK(fast[k].delta == general[k].delta);
  }
}
