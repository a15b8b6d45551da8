#include <catch2/catch.hpp>

#include <cmath>
#include <cstring>
#include <vector>

#include "contact_geometry.hpp"
#include "feature_key.hpp"
#include "random.hpp"
#include "shape.hpp"
#include "support.hpp"

using namespace rods;
using Catch::Matchers::WithinAbs;

namespace {

struct Posed {
  Shape shape;
  std::vector<double> vx, vy;
  Posed(const Shape& s, Vec2 c, double angle) : shape(s) {
    for (const Vec2& v : s.vertices) {
      vx.push_back(c.x() + std::cos(angle) * v.x() - std::sin(angle) * v.y());
      vy.push_back(c.y() + std::sin(angle) * v.x() + std::cos(angle) * v.y());
    }
  }
  WorldShape view() const {
    return WorldShape{vx.data(), vy.data(), shape.vertexCount(), shape.edgeCount(), shape.radius, 0.0};
  }
};

struct Hit {
  int owner, vertex, edge;
  VertexEdgeHit h;
};

std::vector<Hit> contactsOf(const Posed& a, const Posed& b, double range = 0.0) {
  std::vector<Hit> out;
  forEachFeatureContact(a.view(), b.view(), range,
                        [&](int o, int v, int e, const VertexEdgeHit& h) { out.push_back({o, v, e, h}); });
  return out;
}

}  // namespace

TEST_CASE("vertex-edge distance, normal and contact point", "[geometry]") {
  VertexEdgeHit h;
  // Vertex above the middle of a horizontal edge, radii 0.5 and 0.3, distance 0.7.
  REQUIRE(vertexEdge(Vec2(1, 0.7), Vec2(0, 0), Vec2(2, 0), 0.5, 0.3, 0.0, h));
  CHECK_THAT(h.delta, WithinAbs(0.1, 1e-15));
  CHECK_THAT(h.normal.y(), WithinAbs(-1.0, 1e-15));
  // Radical line: x_c = V + n (r_v^2 - r_e^2 + dist^2) / (2 dist) = 0.7 - (0.25-0.09+0.49)/1.4.
  CHECK_THAT(h.point.y(), WithinAbs(0.7 - 0.65 / 1.4, 1e-15));
  // Beyond the end the closest point is the endpoint.
  REQUIRE(vertexEdge(Vec2(2.3, 0.4), Vec2(0, 0), Vec2(2, 0), 0.5, 0.5, 0.0, h));
  CHECK_THAT(h.delta, WithinAbs(1.0 - 0.5, 1e-15));
  // A gap of 1e-5 is a contact only within the cohesion range.
  CHECK_FALSE(vertexEdge(Vec2(1, 1.00001), Vec2(0, 0), Vec2(2, 0), 0.5, 0.5, 0.0, h));
  CHECK(vertexEdge(Vec2(1, 1.00001), Vec2(0, 0), Vec2(2, 0), 0.5, 0.5, 1e-4, h));
  CHECK_THAT(h.delta, WithinAbs(-1e-5, 1e-12));
}

TEST_CASE("feature contact counts between rods (d = 5, w = 1)", "[geometry]") {
  const Shape rod = makeRod(5);  // core from -2 to 2
  const double gap_overlap = 0.01;
  const double y = 1.0 - gap_overlap;  // centre distance for a 0.01 overlap side by side

  SECTION("parallel side by side, aligned: 4 contacts, all with the same overlap") {
    auto c = contactsOf(Posed(rod, {0, 0}, 0), Posed(rod, {0, y}, 0));
    REQUIRE(c.size() == 4);
    for (const Hit& h : c) CHECK_THAT(h.h.delta, WithinAbs(gap_overlap, 1e-14));
  }
  SECTION("parallel, shifted by half a core length: 2 contacts") {
    auto c = contactsOf(Posed(rod, {0, 0}, 0), Posed(rod, {2, y}, 0));
    REQUIRE(c.size() == 2);
    CHECK(c[0].owner == 0);  // a's right vertex over b's edge
    CHECK(c[0].vertex == 1);
    CHECK(c[1].owner == 1);  // b's left vertex over a's edge
    CHECK(c[1].vertex == 0);
  }
  SECTION("collinear end to end: the endpoint pair seen from both sides") {
    auto c = contactsOf(Posed(rod, {0, 0}, 0), Posed(rod, {5 - gap_overlap, 0}, 0));
    REQUIRE(c.size() == 2);
    for (const Hit& h : c) {
      CHECK_THAT(h.h.delta, WithinAbs(gap_overlap, 1e-12));
      CHECK_THAT(std::abs(h.h.normal.x()), WithinAbs(1.0, 1e-12));
    }
  }
  SECTION("T configuration: one contact from the stem's tip") {
    // Stem vertical, its lower tip 2.5 + 0.99 - 2.5 above the bar's centre line.
    auto c = contactsOf(Posed(rod, {0, 0}, 0), Posed(rod, {0.3, 2.0 + y}, test::kPi / 2));
    REQUIRE(c.size() == 1);
    CHECK(c[0].owner == 1);
    CHECK_THAT(c[0].h.delta, WithinAbs(gap_overlap, 1e-12));
    CHECK_THAT(c[0].h.point.x(), WithinAbs(0.3, 1e-12));
    CHECK_THAT(c[0].h.point.y(), WithinAbs(0.5 - gap_overlap / 2, 1e-12));
  }
  SECTION("crossing cores: invisible to vertex-edge, flagged by segmentsCross") {
    Posed a(rod, {0, 0}, 0), b(rod, {0, 0}, test::kPi / 2);
    CHECK(contactsOf(a, b).empty());
    CHECK(segmentsCross({a.vx[0], a.vy[0]}, {a.vx[1], a.vy[1]}, {b.vx[0], b.vy[0]}, {b.vx[1], b.vy[1]}));
    Posed c(rod, {0, 3}, test::kPi / 2);
    CHECK_FALSE(segmentsCross({a.vx[0], a.vy[0]}, {a.vx[1], a.vy[1]}, {c.vx[0], c.vy[0]}, {c.vx[1], c.vy[1]}));
  }
  SECTION("tilted rod poking into a bar near its tip: both overlaps with their depth") {
    // b tilted by 45 degrees, its lower tip 0.3 above a's core line, at x = 1; a's right tip
    // (2, 0) lies 1.3 sqrt(1/2) from b's core line.
    const double s = std::sqrt(0.5);
    auto c = contactsOf(Posed(rod, {0, 0}, 0), Posed(rod, {1 + 2 * s, 0.3 + 2 * s}, test::kPi / 4));
    REQUIRE(c.size() == 2);
    CHECK(c[0].owner == 0);
    CHECK(c[0].vertex == 1);
    CHECK_THAT(c[0].h.delta, WithinAbs(1.0 - 1.3 * s, 1e-12));
    CHECK(c[1].owner == 1);
    CHECK(c[1].vertex == 0);
    CHECK_THAT(c[1].h.delta, WithinAbs(0.7, 1e-12));
  }
  SECTION("just apart: nothing, unless within the cohesion range") {
    CHECK(contactsOf(Posed(rod, {0, 0}, 0), Posed(rod, {0, 1.00005}, 0)).empty());
    CHECK(contactsOf(Posed(rod, {0, 0}, 0), Posed(rod, {0, 1.00005}, 0), 1e-4).size() == 4);
  }
}

TEST_CASE("rod lying on a wall: two contacts; disks: one", "[geometry]") {
  const WallPlacement wall = makeWall(Vec2(-50, -0.5), Vec2(50, -0.5), 0.5);
  Posed floor(wall.shape, wall.centre, wall.angle);
  auto c = contactsOf(floor, Posed(makeRod(5), {3, 0.5 - 0.002}, 0));
  REQUIRE(c.size() == 2);
  for (const Hit& h : c) {
    CHECK(h.owner == 1);
    CHECK_THAT(h.h.delta, WithinAbs(0.002, 1e-12));
    CHECK_THAT(h.h.normal.y(), WithinAbs(-1.0, 1e-12));
  }
  const Shape disk = makeRod(1);
  auto dd = contactsOf(Posed(disk, {0, 0}, 0), Posed(disk, {0.6, 0.79}, 0));
  REQUIRE(dd.size() == 1);
  CHECK_THAT(dd[0].h.delta, WithinAbs(1.0 - std::sqrt(0.36 + 0.79 * 0.79), 1e-12));
  CHECK(contactsOf(Posed(disk, {0, 0}, 0), Posed(disk, {0.6, 0.81}, 0)).empty());
  auto rd = contactsOf(Posed(makeRod(5), {0, 0}, 0), Posed(disk, {1, 0.9}, 0));
  REQUIRE(rd.size() == 1);
  CHECK(rd[0].owner == 1);
  CHECK_THAT(rd[0].h.delta, WithinAbs(0.1, 1e-12));
}

TEST_CASE("feature keys pack and unpack, and sort by pair first", "[geometry]") {
  const auto k = FeatureKey::pack(123456, 7654321, 1, 3, 200);
  CHECK(FeatureKey::idA(k) == 123456);
  CHECK(FeatureKey::idB(k) == 7654321);
  CHECK(FeatureKey::owner(k) == 1);
  CHECK(FeatureKey::vertex(k) == 3);
  CHECK(FeatureKey::edge(k) == 200);
  CHECK(FeatureKey::pack(1, 2, 1, 127, 255) < FeatureKey::pack(1, 3, 0, 0, 0));
  CHECK(FeatureKey::pack(1, 9, 0, 0, 0) < FeatureKey::pack(2, 3, 0, 0, 0));
}

namespace {

// The same bits, or both NaN (a NaN's payload may depend on operand order).
bool sameBits(double x, double y) {
  return std::memcmp(&x, &y, sizeof x) == 0 || (std::isnan(x) && std::isnan(y));
}

// forEachRodRodContact against the four vertexEdge calls it stands for, bit for bit, and its
// crossing flag against segmentsCross.
void checkRodRodPath(const std::vector<double>& ax, const std::vector<double>& ay, const std::vector<double>& bx,
                     const std::vector<double>& by, double inv_a, double inv_b, double ra, double rb, double range) {
  const WorldShape a{ax.data(), ay.data(), 2, 1, ra, inv_a}, b{bx.data(), by.data(), 2, 1, rb, inv_b};
  REQUIRE(isRodShape(a));
  std::vector<Hit> fast;
  const bool cross = forEachRodRodContact(a, b, range, [&](int o, int v, int e, const VertexEdgeHit& h) {
    fast.push_back({o, v, e, h});
  });
  std::vector<Hit> slow;
  const Vec2 a0(ax[0], ay[0]), a1(ax[1], ay[1]), b0(bx[0], by[0]), b1(bx[1], by[1]);
  VertexEdgeHit h;
  if (vertexEdge(a0, b0, b1 - b0, inv_b, ra, rb, range, h)) slow.push_back({0, 0, 0, h});
  if (vertexEdge(a1, b0, b1 - b0, inv_b, ra, rb, range, h)) slow.push_back({0, 1, 0, h});
  if (vertexEdge(b0, a0, a1 - a0, inv_a, rb, ra, range, h)) slow.push_back({1, 0, 0, h});
  if (vertexEdge(b1, a0, a1 - a0, inv_a, rb, ra, range, h)) slow.push_back({1, 1, 0, h});
  CHECK(cross == segmentsCross(a0, a1, b0, b1));
  REQUIRE(fast.size() == slow.size());
  for (std::size_t k = 0; k < fast.size(); ++k) {
    CHECK(fast[k].owner == slow[k].owner);
    CHECK(fast[k].vertex == slow[k].vertex);
    CHECK(sameBits(fast[k].h.delta, slow[k].h.delta));
    CHECK(sameBits(fast[k].h.normal.x(), slow[k].h.normal.x()));
    CHECK(sameBits(fast[k].h.normal.y(), slow[k].h.normal.y()));
    CHECK(sameBits(fast[k].h.point.x(), slow[k].h.point.x()));
    CHECK(sameBits(fast[k].h.point.y(), slow[k].h.point.y()));
  }
}

}  // namespace

TEST_CASE("rod-rod fast path: the same bits as the vertex-edge tests", "[geometry]") {
  // Rods of core length 4 (d = 5, w = 1) at random positions within reach of each other and
  // random angles: every mix of 0 to 4 hits, and crossing cores.
  Random rng(20261215);
  const double inv_e2 = 1.0 / 16.0;
  int hits = 0, crossings = 0;
  for (int trial = 0; trial < 4000; ++trial) {
    const double ta = rng.uniform(0.0, 6.3), tb = rng.uniform(0.0, 6.3);
    const double cx = rng.uniform(-5.0, 5.0), cy = rng.uniform(-1.5, 1.5);
    std::vector<double> ax{-2 * std::cos(ta), 2 * std::cos(ta)}, ay{-2 * std::sin(ta), 2 * std::sin(ta)};
    std::vector<double> bx{cx - 2 * std::cos(tb), cx + 2 * std::cos(tb)}, by{cy - 2 * std::sin(tb), cy + 2 * std::sin(tb)};
    const double range = trial % 2 == 0 ? 0.0 : 0.05;
    // Every third pair has unequal radii: r_v and r_e then differ between the two owners.
    const double rb = trial % 3 == 0 ? 0.3 : 0.5;
    checkRodRodPath(ax, ay, bx, by, inv_e2, inv_e2, 0.5, rb, range);
    if (segmentsCross(Vec2(ax[0], ay[0]), Vec2(ax[1], ay[1]), Vec2(bx[0], by[0]), Vec2(bx[1], by[1]))) ++crossings;
    VertexEdgeHit h;
    hits += vertexEdge(Vec2(bx[0], by[0]), Vec2(ax[0], ay[0]), Vec2(ax[1] - ax[0], ay[1] - ay[0]), inv_e2, 0.5, 0.5,
                       range, h);
  }
  CHECK(hits > 200);       // the sample has contacts
  CHECK(crossings > 200);  // and crossing cores
  // A vertex exactly on the other core: no distance direction, the edge normal is used.
  checkRodRodPath({0, 4}, {0, 0}, {2, 2}, {0, 4}, inv_e2, inv_e2, 0.5, 0.5, 0.0);
  // A rod end on a wall (one long edge).
  checkRodRodPath({0, 4}, {0.9, 0.9}, {-50, 50}, {0, 0}, inv_e2, 1.0 / 10000.0, 0.5, 0.5, 0.0);
  // Collinear rods end to end: zero side products, no crossing; a touch at the ends.
  checkRodRodPath({0, 4}, {0, 0}, {4.9, 8.9}, {0, 0}, inv_e2, inv_e2, 0.5, 0.5, 0.0);
  // A vertex on the other core's line beyond its end: t clamps to 1, side product zero.
  checkRodRodPath({0, 4}, {0, 0}, {4.5, 4.5}, {0, 4}, inv_e2, inv_e2, 0.5, 0.5, 0.0);
  // A NaN coordinate (a blown-up rod): reported as vertexEdge reports it.
  checkRodRodPath({0, 4}, {0, 0}, {std::nan(""), 2}, {0.8, 0.8}, inv_e2, inv_e2, 0.5, 0.5, 0.0);
}
