// The benchmarks' large beds are tiles of a smaller bed side by side: every rod of every tile is
// where the tile put it (every other tile mirrored), the box is as wide as the tiles, no two rods
// overlap across a seam, and the tiled bed steps.
#include <catch2/catch.hpp>

#include <cmath>

#include "contact_geometry.hpp"
#include "graph_stepper.hpp"
#include "random_pile.hpp"
#include "support.hpp"
#include "settled_bed.hpp"

using namespace rods;

using test::Core;
using test::coreOf;

TEST_CASE("tiles of a bed side by side, every other one mirrored", "[settled_bed]") {
  RandomPileSpec spec;
  spec.count = 80;
  spec.aspect_ratio = 3.0;
  spec.tries = 16;
  const World tile = makeRandomPile(spec);
  const double width = 60.0;  // 20 d
  const int tiles = 3;
  const World w = tileSideBySide(tile, spec.aspect_ratio, tiles);
  const ParticleStore& p = w.particles;
  const ParticleStore& q = tile.particles;
  REQUIRE(p.mobileCount() == tiles * q.mobileCount());
  REQUIRE(p.first_mobile == 3);
  // The box: the right wall's inner face at x = tiles * 20 d (addBox's walls have radius 0.5).
  CHECK(p.x[0][2] == Approx(tiles * width + 0.5));
  CHECK(w.params.cohesion_force == tile.params.cohesion_force);
  for (int t = 0; t < tiles; ++t)
    for (int k = 0; k < q.mobileCount(); ++k) {
      const int i = p.first_mobile + t * q.mobileCount() + k, j = q.first_mobile + k;
      const bool mirror = t % 2 == 1;
      CHECK(p.x[0][i] == Approx(t * width + (mirror ? width - q.x[0][j] : q.x[0][j])));
      CHECK(p.y[0][i] == q.y[0][j]);
      CHECK(p.th[0][i] == (mirror ? -q.th[0][j] : q.th[0][j]));
    }
  // No overlaps anywhere (the tile has none, and the seams are a wall thickness wide).
  double closest = INFINITY;
  for (int i = p.first_mobile; i < p.size(); ++i)
    for (int j = i + 1; j < p.size(); ++j) {
      const Core ci = coreOf(w, i), cj = coreOf(w, j);
      closest = std::min(closest, coreDistance(ci.p0, ci.p1, cj.p0, cj.p1));
    }
  CHECK(closest >= 1.0 - 1e-9);
  // It steps: 0.01 s at the paper's step, every rod still in the box.
  World stepped = w;
  GraphStepper s(stepped);
  REQUIRE_NOTHROW(s.run(2000));
  for (int i = p.first_mobile; i < p.size(); ++i) {
    CHECK(stepped.particles.x[0][i] > 0.0);
    CHECK(stepped.particles.x[0][i] < tiles * width);
  }
  CHECK_THROWS_WITH(tileSideBySide(tile, 3.0, 0), Catch::Contains("tiles must be >= 1, got 0"));
}
