// The benchmarks' random pile: no two rods overlap, every rod rests on something, the tilts are
// spread, the same seed gives the same pile, and bad specs are refused by name.
#include <catch2/catch.hpp>

#include <cmath>

#include "contact_geometry.hpp"
#include "random_pile.hpp"
#include "support.hpp"

using namespace rods;

using test::Core;
using test::coreOf;

TEST_CASE("a random pile is dense, tilted, without overlaps, every rod supported", "[random_pile]") {
  RandomPileSpec spec;
  spec.count = 300;
  spec.aspect_ratio = 4.0;
  spec.tries = 64;
  const World w = makeRandomPile(spec);
  const ParticleStore& p = w.particles;
  REQUIRE(p.mobileCount() == 300);
  const double width = 80.0;  // 20 d
  double flat = 0, sum_cos2 = 0, area = 0, top = 0;
  for (int i = p.first_mobile; i < p.size(); ++i) {
    const Core ci = coreOf(w, i);
    // Inside the box: the sweep disk clears the floor (y = 0) and both walls (x = 0, x = W).
    CHECK(std::min(ci.p0.y(), ci.p1.y()) >= 0.5 - 1e-9);
    CHECK(std::min(ci.p0.x(), ci.p1.x()) >= 0.5 - 1e-9);
    CHECK(std::max(ci.p0.x(), ci.p1.x()) <= width - 0.5 + 1e-9);
    // Resting: on the floor, or touching another rod to within the bisection's precision.
    double nearest = std::min(ci.p0.y(), ci.p1.y()) - 0.5;
    for (int j = p.first_mobile; j < p.size(); ++j) {
      if (j == i) continue;
      const Core cj = coreOf(w, j);
      const double gap = coreDistance(ci.p0, ci.p1, cj.p0, cj.p1) - 1.0;
      CHECK(gap >= -1e-9);  // no overlaps
      nearest = std::min(nearest, gap);
    }
    CHECK(nearest < 1e-6);
    const double a = p.th[0][i];
    sum_cos2 += std::cos(2 * a);
    flat += std::abs(std::sin(a)) < std::sin(M_PI / 12) ? 1 : 0;
    area += w.area(i);
    top = std::max(top, std::max(ci.p0.y(), ci.p1.y()) + 0.5);
  }
  // Tilted, not a lattice of flat rods: a uniform spread has <cos 2 theta> = 0, flat rows 1.
  const double order = sum_cos2 / 300;
  CHECK(order > 0.1);
  CHECK(order < 0.8);
  CHECK(flat / 300 < 0.6);
  // Denser than a loose random fill: rod area over the box up to the top is above 0.5.
  CHECK(area / (width * top) > 0.5);
}

TEST_CASE("a random pile is reproducible from its seed", "[random_pile]") {
  RandomPileSpec spec;
  spec.count = 50;
  spec.tries = 8;
  const World a = makeRandomPile(spec), b = makeRandomPile(spec);
  spec.seed = 2;
  const World c = makeRandomPile(spec);
  REQUIRE(a.particles.size() == b.particles.size());
  bool same = true, differs = false;
  for (int i = 0; i < a.particles.size(); ++i) {
    same &= a.particles.x[0][i] == b.particles.x[0][i] && a.particles.th[0][i] == b.particles.th[0][i];
    differs |= a.particles.x[0][i] != c.particles.x[0][i];
  }
  CHECK(same);
  CHECK(differs);
}

TEST_CASE("a random pile refuses bad specs by name", "[random_pile]") {
  RandomPileSpec spec;
  spec.count = 0;
  CHECK_THROWS_WITH(makeRandomPile(spec), Catch::Contains("count"));
  spec.count = 10;
  spec.tries = 0;
  CHECK_THROWS_WITH(makeRandomPile(spec), Catch::Contains("tries"));
  spec.tries = 1;
  spec.aspect_ratio = 0.5;
  CHECK_THROWS_WITH(makeRandomPile(spec), Catch::Contains("aspect ratio"));
}
