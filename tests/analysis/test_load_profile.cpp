#include <catch2/catch.hpp>

#include "load_profile.hpp"
#include "packings.hpp"
#include "particle_stress.hpp"

using namespace rods;
using namespace rods::analysis;
using test::addContact;
using test::addRod;
using Catch::Matchers::WithinAbs;
using Catch::Matchers::WithinRel;

TEST_CASE("the load across a line of a stacked column is the weight above it", "[analysis][load]") {
  const double d = 5, rho = 2, g = 3, W = d;  // unit rho g W; the column fills the width
  const int n = 40;
  const Packing p = test::stackedColumn(n, d, rho, g);
  for (double spacing : {1.0, 2.5, 3.7}) {
    const LoadProfile l = loadProfile(p, spacing);
    CHECK(l.y_top == Approx(n));
    // Lines while more than d/2 above the floor.
    REQUIRE(l.depth.size() == static_cast<std::size_t>(std::ceil((n - 0.5 * d) / spacing) - 1));
    CHECK(n - l.depth.size() * spacing > 0.5 * d);
    CHECK(n - (l.depth.size() + 1) * spacing <= 0.5 * d);
    REQUIRE(l.band_depth.size() == l.depth.size() + 1);
    // The last band reaches down to the floor.
    CHECK_THAT(l.band_depth.back(), WithinRel(0.5 * (n + l.depth.size() * spacing) / W, 1e-12));
    for (std::size_t k = 0; k < l.depth.size(); ++k) {
      const double y = n - (k + 1) * spacing;
      // Rods whose centre (j + 1/2) lies strictly above y (a centre on the line is below it):
      // the column carries exactly their weight.
      const int above = n - 1 - static_cast<int>(std::floor(y - 0.5));
      INFO("spacing " << spacing << " line " << k << " at y = " << y);
      CHECK(l.rods_above[k] == above);
      CHECK_THAT(l.depth[k], WithinRel((k + 1) * spacing / W, 1e-12));
      CHECK_THAT(l.vertical_stress[k], WithinRel(above * rodArea(d) / (W * W), 1e-12));
      CHECK_THAT(l.weight[k], WithinRel(l.vertical_stress[k], 1e-12));
      CHECK(l.wall_support[k] == 0.0);  // only the bottom rod touches the floor
    }
    for (double s : l.wall_normal_stress) CHECK(s == 0.0);
  }
}

TEST_CASE("self-equilibrated forces carry no load; the RVE stress sees them", "[analysis][load]") {
  // A cohesive pair pulling with 1e4 times the weight and Hertz pushing back at a contact half a
  // width higher (at the upper rod's centre height): the net force on the upper rod is unchanged,
  // but the branch lengths differ. (The two cancel under any sign convention: this shows the
  // invariance, the other cases test the signs.)
  const double d = 5, W = d;
  Packing p = test::stackedColumn(20, d, 1, 1);
  const Packing plain = p;
  const double big = 1e4 * rodArea(d);
  addContact(p, 10, 9, Vec2(0.5 * W, 10.0), Vec2(0, -big));
  addContact(p, 10, 9, Vec2(0.5 * W, 10.5), Vec2(0, big));
  const LoadProfile with = loadProfile(p, 1.0), without = loadProfile(plain, 1.0);
  REQUIRE(with.vertical_stress.size() == without.vertical_stress.size());
  for (std::size_t k = 0; k < with.vertical_stress.size(); ++k)
    CHECK_THAT(with.vertical_stress[k], WithinAbs(without.vertical_stress[k], 1e-9));
  // Rod 10's particle moment changes by -0.5 big in yy: a self-stress the line measure ignores.
  const auto m = contactMoments(p), m0 = contactMoments(plain);
  CHECK_THAT(m[10](1, 1) - m0[10](1, 1), WithinRel(-0.5 * big, 1e-12));
}

TEST_CASE("wall friction carries a rod; the bands report the walls' stresses", "[analysis][load]") {
  // A d = 4 rod wedged across a box of width 4 at height 9.5, held by friction on both walls,
  // above a floor rod that it does not touch.
  const double W = 4, rho = 1, g = 2;
  Packing p = test::emptyPacking(W, rho, g);
  const double m_g = rho * g * rodArea(4);
  addRod(p, 2.0, 9.5, 0.0, 4.0);
  addRod(p, 2.0, 0.5, 0.0, 4.0);
  const double N = 3.0;
  addContact(p, 0, -1, Vec2(0.0, 9.5), Vec2(N, 0.25 * m_g));   // left wall
  addContact(p, 0, -1, Vec2(W, 9.5), Vec2(-N, 0.75 * m_g));    // right wall
  addContact(p, 1, -1, Vec2(2.0, 0.0), Vec2(0.0, m_g));        // the floor
  const LoadProfile l = loadProfile(p, 2.0);  // y_top = 10: lines at 8, 6, 4 (not 2: d/2 above the floor)
  REQUIRE(l.depth.size() == 3);
  for (std::size_t k = 0; k < 3; ++k) {
    CHECK(l.vertical_stress[k] == 0.0);  // nothing crosses a line
    CHECK_THAT(l.wall_support[k], WithinRel(m_g / (rho * g * W * W), 1e-12));
    CHECK_THAT(l.weight[k], WithinRel(l.wall_support[k], 1e-12));
  }
  REQUIRE(l.band_depth.size() == 4);
  CHECK_THAT(l.band_depth[3], WithinRel(8.0 / W, 1e-12));  // the last band: y from 4 down to 0
  CHECK_THAT(l.band_depth[0], WithinRel(1.0 / W, 1e-12));
  // Both walls' normal forces over 2 x the band height, in rho g W.
  CHECK_THAT(l.wall_normal_stress[0], WithinRel(2 * N / (2 * 2.0) / (rho * g * W), 1e-12));
  CHECK_THAT(l.wall_shear_stress[0], WithinRel(m_g / (2 * 2.0) / (rho * g * W), 1e-12));
  for (std::size_t b = 1; b < 4; ++b) CHECK(l.wall_normal_stress[b] == 0.0);  // the floor is no side wall
  CHECK_THROWS_AS(loadProfile(p, 0.0), std::invalid_argument);
}

TEST_CASE("the load does not depend on which side of a contact is a", "[analysis][load]") {
  // The same forces stored the other way round (b gets what a got): rod-rod contacts with the
  // lower rod as a, wall contacts with the wall as a.
  const double W = 4;
  Packing p = test::stackedColumn(12, W, 1, 1);
  const double m_g = rodArea(W);
  addContact(p, 6, -1, Vec2(0.0, 6.5), Vec2(2.0, 0.3 * m_g));  // a wall helps to carry rod 6
  addContact(p, 6, -1, Vec2(W, 6.5), Vec2(-1.0, 0.1 * m_g));
  Packing swapped = p;
  for (int c = 0; c < swapped.contactCount(); ++c) {
    std::swap(swapped.a[c], swapped.b[c]);
    swapped.fx[c] = -swapped.fx[c];
    swapped.fy[c] = -swapped.fy[c];
  }
  const LoadProfile l = loadProfile(p, 1.0), m = loadProfile(swapped, 1.0);
  REQUIRE(l.depth.size() == m.depth.size());
  for (std::size_t k = 0; k < l.depth.size(); ++k) {
    CHECK(l.vertical_stress[k] == m.vertical_stress[k]);
    CHECK(l.wall_support[k] == m.wall_support[k]);
  }
  CHECK(l.wall_normal_stress == m.wall_normal_stress);
  CHECK(l.wall_shear_stress == m.wall_shear_stress);
  // The wall support above the lines below rod 6 is the 0.4 m g of those two contacts.
  CHECK_THAT(l.wall_support.back(), WithinRel(0.4 * m_g / (W * W), 1e-12));
}

TEST_CASE("a cohesive wall contact that pulls counts as negative wall pressure", "[analysis][load]") {
  const double W = 4;
  Packing p = test::emptyPacking(W, 1, 1);
  addRod(p, 2.0, 9.5, 0.0, 4.0);
  addRod(p, 2.0, 0.5, 0.0, 4.0);
  addContact(p, 0, -1, Vec2(0.0, 9.5), Vec2(-3.0, 0.0));  // the left wall pulls the rod (-x)
  addContact(p, 0, -1, Vec2(W, 9.5), Vec2(3.0, 0.0));     // and so does the right one (+x)
  const LoadProfile l = loadProfile(p, 2.0);
  CHECK_THAT(l.wall_normal_stress[0], WithinRel(-6.0 / (2 * 2.0) / W, 1e-12));
  // One pulling, one pushing: no net wall pressure.
  p.fx[1] = -3.0;
  CHECK_THAT(loadProfile(p, 2.0).wall_normal_stress[0], WithinAbs(0.0, 1e-15));
  // Two walls joined by a contact is no packing.
  addContact(p, -1, -1, Vec2(0, 0), Vec2(0, 0));
  CHECK_THROWS_AS(loadProfile(p, 2.0), std::invalid_argument);
}
