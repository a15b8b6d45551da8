// Which rods are in flight: the strict landing test (touching contacts only) and the verdict on a
// final state, which lets a slow rod rest on what lies within kRestingGap of it (hand-placed rods,
// floor's inner face at y = 0, rods of d = 3 lying flat: their surface is 0.5 below the centre).
#include <catch2/catch.hpp>

#include "in_flight.hpp"
#include "support.hpp"

using namespace rods;

namespace {
World boxWithRods(const std::vector<std::pair<double, Vec2>>& heights_and_velocities) {
  World w;
  addBox(w, 20, 20);
  const std::uint32_t rod = w.addShape(makeRod(3));
  double x = 3;
  for (const auto& [y, v] : heights_and_velocities) {
    w.addParticle(rod, Vec2(x, y), 0.0, v);
    x += 4;
  }
  return w;
}
}  // namespace

TEST_CASE("a slow rod within the resting gap of the floor is in flight only for the strict test", "[in-flight]") {
  // 1e-4 w above the floor, at rest: between two micro-bounces. No contact lists it.
  World w = boxWithRods({{0.5 + 1e-4, Vec2(0, 0)}});
  CHECK(rodsInFlight(w, {}) == 1);
  CHECK(rodsInFlightAtEnd(w, {}) == 0);
}

TEST_CASE("a fast rod, or one farther than the resting gap, is in flight at the end", "[in-flight]") {
  // sqrt(2 g kRestingGap) = 0.447 w/s at g = 10: 1 w/s up is a real bounce.
  World fast = boxWithRods({{0.5 + 1e-4, Vec2(0, 1.0)}});
  CHECK(rodsInFlightAtEnd(fast, {}) == 1);
  World slow_enough = boxWithRods({{0.5 + 1e-4, Vec2(0.3, 0.3)}});  // |v| = 0.42 w/s
  CHECK(rodsInFlightAtEnd(slow_enough, {}) == 0);
  World high = boxWithRods({{0.5 + 2 * kRestingGap, Vec2(0, 0)}});
  CHECK(rodsInFlightAtEnd(high, {}) == 1);
  World two = boxWithRods({{0.5 + 1e-4, Vec2(0, 0)}, {5.0, Vec2(0, 0)}});  // the second 4.5 w up
  CHECK(rodsInFlightAtEnd(two, {}) == 1);
}

TEST_CASE("a rod resting by a gap on a rod that rests by a gap is supported", "[in-flight]") {
  // The upper rod comes first in index order, so one pass over the rods cannot join it.
  World w;
  addBox(w, 20, 20);
  const std::uint32_t rod = w.addShape(makeRod(3));
  const double lower = 0.5 + 0.005, upper = lower + 1.0 + 0.005;
  w.addParticle(rod, Vec2(5, upper), 0.0);
  w.addParticle(rod, Vec2(5.5, lower), 0.0);
  CHECK(rodsInFlight(w, {}) == 2);
  CHECK(rodsInFlightAtEnd(w, {}) == 0);
  // Lifted by twice the gap, the lower rod no longer rests, nor does the upper one on it.
  w.particles.y[0][w.particles.first_mobile + 1] = 0.5 + 2 * kRestingGap;
  w.particles.y[0][w.particles.first_mobile] = 0.5 + 3 * kRestingGap + 1.0;
  CHECK(rodsInFlightAtEnd(w, {}) == 2);
}
