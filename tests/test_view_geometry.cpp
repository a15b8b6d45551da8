// What run.xmf shows: the particle cores as XDMF cells and the contact network as lines.
#include <catch2/catch.hpp>
#include <cmath>
#include <limits>
#include <numbers>
#include <vector>

#include "contact_network.hpp"
#include "core_geometry.hpp"

using namespace rods;
constexpr double kPi = std::numbers::pi;

namespace {

// Box 50 x 40 (3 walls of radius 0.5), two rods of d = 5, one disk and one triangle.
World mixedShapes() {
  World w;
  addBox(w, 50, 40);
  const auto rod = w.addShape(makeRod(5));
  const auto disk = w.addShape(makeRod(1));
  const auto tri = w.addShape(makeSpheropolygon({Vec2(0, 0), Vec2(2, 0), Vec2(0, 2)}, 0.25));
  w.addParticle(rod, Vec2(10, 5), 0.0);
  w.addParticle(rod, Vec2(20, 5), -kPi / 2);
  w.addParticle(disk, Vec2(40, 5), 0.3);
  w.addParticle(tri, Vec2(25, 20), 1.0);
  return w;
}

Vec2 point(const CoreGeometry& g, std::size_t k) { return Vec2(g.points[2 * k], g.points[2 * k + 1]); }

// The 3 points of contact line k, x0 y0 x1 y1 x2 y2.
std::vector<double> line(const ContactNetwork& net, std::size_t k) {
  return std::vector<double>(net.points.begin() + 6 * k, net.points.begin() + 6 * k + 6);
}

bool near(const std::vector<double>& got, const std::vector<double>& want) {
  if (got.size() != want.size()) return false;
  for (std::size_t k = 0; k < got.size(); ++k)
    if (std::abs(got[k] - want[k]) > 1e-12) return false;
  return true;
}

}  // namespace

TEST_CASE("orientation is theta wrapped to [0, pi)", "[io][view]") {
  CHECK(wrappedOrientation(0.0) == 0.0);
  CHECK(wrappedOrientation(-kPi / 2) == Approx(kPi / 2));
  CHECK(wrappedOrientation(3 * kPi + 0.25) == Approx(0.25));
  CHECK(wrappedOrientation(-7 * kPi - 0.25) == Approx(kPi - 0.25));
  CHECK(wrappedOrientation(std::numeric_limits<double>::quiet_NaN()) == 0.0);
  for (double t = -40; t < 40; t += 0.173) {
    const double o = wrappedOrientation(t);
    INFO(t);
    CHECK(o >= 0.0);
    CHECK(o < kPi);
    // The same direction: theta and the wrapped value differ by a whole number of pi.
    const double turns = (t - o) / kPi;
    CHECK(turns == Approx(std::round(turns)).margin(1e-9));
  }
}

TEST_CASE("particle cores: a rod is a line, a disk a point, a spheropolygon a polygon", "[io][view]") {
  const World w = mixedShapes();
  const int m0 = w.particles.first_mobile;
  const CoreGeometry g = coreGeometry(w, m0, w.particles.size());

  REQUIRE(g.orientation.size() == 4);
  REQUIRE(g.radius.size() == 2 + 2 + 1 + 3);
  REQUIRE(g.points.size() == 2 * g.radius.size());
  // XDMF Mixed: type, node count, nodes, for each particle in order.
  const std::vector<std::uint32_t> cells = {2, 2, 0, 1, 2, 2, 2, 3, 1, 1, 4, 3, 3, 5, 6, 7};
  CHECK(g.cells == cells);

  // Rod of d = 5 (core length 4) at (10, 5), angle 0; the second one is vertical.
  CHECK(point(g, 0).isApprox(Vec2(8, 5)));
  CHECK(point(g, 1).isApprox(Vec2(12, 5)));
  CHECK((point(g, 2) - Vec2(20, 7)).norm() < 1e-12);
  CHECK((point(g, 3) - Vec2(20, 3)).norm() < 1e-12);
  CHECK(g.orientation[1] == Approx(kPi / 2));
  CHECK(g.orientation[2] == Approx(0.3));
  // The disk's core is its centre; the triangle's vertices are its body-frame vertices turned
  // by theta = 1 and moved to its centre, so its legs keep their length 2.
  CHECK(point(g, 4).isApprox(Vec2(40, 5)));
  const Shape& tri = w.shapes[w.particles.shape[m0 + 3]];
  for (int k = 0; k < 3; ++k) {
    const Vec2 v = tri.vertices[k];
    const Vec2 turned(std::cos(1.0) * v.x() - std::sin(1.0) * v.y(), std::sin(1.0) * v.x() + std::cos(1.0) * v.y());
    CHECK((point(g, 5 + k) - (Vec2(25, 20) + turned)).norm() < 1e-12);
  }
  CHECK((point(g, 6) - point(g, 5)).norm() == Approx(2.0));
  CHECK((point(g, 7) - point(g, 5)).norm() == Approx(2.0));
  for (int k = 0; k < 4; ++k) CHECK(g.radius[k] == 0.5);
  for (int k = 5; k < 8; ++k) CHECK(g.radius[k] == 0.25);

  SECTION("the walls are lines along their cores") {
    const CoreGeometry walls = coreGeometry(w, 0, m0);
    REQUIRE(walls.orientation.size() == 3);
    CHECK(point(walls, 0).isApprox(Vec2(-1, -0.5)));  // the floor, under x = -1 .. 51
    CHECK(point(walls, 1).isApprox(Vec2(51, -0.5)));
    CHECK(walls.cells == std::vector<std::uint32_t>({2, 2, 0, 1, 2, 2, 2, 3, 2, 2, 4, 5}));
  }
  SECTION("a range outside the world is refused") {
    CHECK_THROWS_AS(coreGeometry(w, 0, w.particles.size() + 1), std::out_of_range);
    CHECK(coreGeometry(w, m0, m0).cells.empty());
  }
}

TEST_CASE("contact network: centre, contact point, centre; a wall's end is on its core", "[io][view]") {
  World w = mixedShapes();
  const int floor = 0, rod = w.particles.first_mobile, vertical = rod + 1;
  // The rod at (10, 5) resting on the floor (a is the wall: ids are ordered), pushed down and
  // sideways: n points from b to a, the force is on a.
  Contact on_floor;
  on_floor.a = floor;
  on_floor.b = rod;
  on_floor.nx = 0, on_floor.ny = -1;
  on_floor.px = 11, on_floor.py = 4.5;
  on_floor.fx = 0.3, on_floor.fy = -2.0;
  // The two rods pulling on each other (cohesion): the force on a points towards b.
  Contact pulling;
  pulling.a = rod;
  pulling.b = vertical;
  pulling.nx = -1, pulling.ny = 0;
  pulling.px = 16, pulling.py = 5;
  pulling.fx = 0.5, pulling.fy = 0.1;
  ContactList contacts{on_floor, pulling};

  const ContactNetwork net = contactNetwork(w, contacts);
  REQUIRE(net.points.size() == 12);
  CHECK(near(line(net, 0), {11, -0.5, 11, 4.5, 10, 5}));
  CHECK(near(line(net, 1), {10, 5, 16, 5, 20, 5}));
  CHECK(net.normal_force[0] == Approx(2.0));
  CHECK(net.tangential_force[0] == Approx(0.3));  // t = n turned by +90 degrees = (1, 0)
  CHECK(net.cohesive[0] == 0);
  CHECK(net.normal_force[1] == Approx(0.5));
  CHECK(net.tangential_force[1] == Approx(-0.1));  // t = (0, -1)
  CHECK(net.cohesive[1] == 1);

  SECTION("a contact beyond a wall's end stops at the end of its core") {
    contacts[0].px = -3;
    CHECK(near(line(contactNetwork(w, contacts), 0), {-1, -0.5, -3, 4.5, 10, 5}));
  }
}
