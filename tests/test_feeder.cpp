// The feeder: on-schedule insertion, rods that never overlap, a blocked band that takes its draws
// in order and places nothing, and the deposit top (hand-computed cases).
#include <catch2/catch.hpp>

#include <cmath>

#include "contact_geometry.hpp"
#include "feeder.hpp"
#include "support.hpp"

using namespace rods;

namespace {

FeedSpec tallBox(int count, double d, double width) {
  FeedSpec f;
  f.count = count;
  f.aspect_ratio = d;
  f.box_width = width;
  f.box_height = 400;
  f.mode = FeedMode::FixedHeight;
  f.rate = 100;
  return f;
}

// Smallest gap between the cores of two mobile rods of length d, minus one width (negative: overlap),
// over the pairs with at least one rod from index `from` on.
double smallestGap(const World& w, double d, int from = 0) {
  const ParticleStore& p = w.particles;
  double gap = INFINITY;
  const auto ends = [&](int i, Vec2& a, Vec2& b) {
    const Vec2 u(std::cos(p.th[0][i]), std::sin(p.th[0][i]));
    a = p.position(i) - 0.5 * (d - 1) * u;
    b = p.position(i) + 0.5 * (d - 1) * u;
  };
  for (int i = p.first_mobile; i < p.size(); ++i)
    for (int j = std::max(i + 1, from); j < p.size(); ++j) {
      Vec2 a0, a1, b0, b1;
      ends(i, a0, a1);
      ends(j, b0, b1);
      gap = std::min(gap, coreDistance(a0, a1, b0, b1) - 1.0);
    }
  return gap;
}

}  // namespace

TEST_CASE("the feeder tries only at steps divisible by try_every_steps; the draws follow the steps", "[feeder]") {
  World w;
  addBox(w, 100, 400);
  const std::uint32_t rod = w.addShape(makeRod(5));
  FeedSpec f = tallBox(50, 5, 100);
  f.try_every_steps = 8;
  Feeder feeder(f, rod);
  // At t = 0.05 s six rods are due; at step 3 nothing is tried, at step 8 all six enter.
  w.step = 3;
  CHECK(feeder.feed(w, 0.05) == 0);
  CHECK(w.particles.mobileCount() == 0);
  w.step = 8;
  CHECK(feeder.feed(w, 0.05) == 6);
  // The same six as a feeder that tries at every step: skipped steps take no draws.
  World v;
  addBox(v, 100, 400);
  f.try_every_steps = 1;
  Feeder every(f, v.addShape(makeRod(5)));
  v.step = 3;
  REQUIRE(every.feed(v, 0.05) == 6);
  for (int i = w.particles.first_mobile; i < w.particles.size(); ++i) {
    CHECK(w.particles.x[0][i] == v.particles.x[0][i]);
    CHECK(w.particles.th[0][i] == v.particles.th[0][i]);
  }
  f.try_every_steps = 0;
  CHECK_THROWS_WITH(Feeder(f, rod), Catch::Contains("try_every_steps = 0"));
}

TEST_CASE("the feed keeps its schedule in an empty box: the k-th rod enters at k / rate", "[feeder]") {
  World w;
  addBox(w, 100, 400);
  Feeder feeder(tallBox(50, 5, 100), w.addShape(makeRod(5)));
  // t = 0 holds the first rod; at t = 0.105 s eleven are due (k = 0..10).
  CHECK(feeder.feed(w, 0.0) == 1);
  const double dt = w.params.dt;
  for (double t = dt; t <= 0.105; t += dt) feeder.feed(w, t);
  CHECK(feeder.inserted() == 11);
  CHECK(w.particles.mobileCount() == 11);
  CHECK(smallestGap(w, 5) >= 0.05 - 1e-12);  // the 5 % of w spare that fits() keeps
}

TEST_CASE("rods fed faster than the band admits never overlap, and the rest wait", "[feeder]") {
  World w;
  addBox(w, 20, 400);
  FeedSpec f = tallBox(200, 5, 20);
  f.rate = 1e5;  // all 200 due in the first 2 ms: the band of 20 x 5 w holds only a few
  Feeder feeder(f, w.addShape(makeRod(5)));
  const double dt = w.params.dt;
  for (int k = 0; k < 400; ++k) feeder.feed(w, k * dt);
  CHECK(feeder.inserted() > 1);
  CHECK(feeder.inserted() < 30);  // the band is 100 w^2; a rod is about 4.8 w^2
  CHECK(smallestGap(w, 5) >= 0.05 - 1e-12);
  const ParticleStore& p = w.particles;
  for (int i = p.first_mobile; i < p.size(); ++i) {
    CHECK(p.position(i).x() >= 0.5 * 5 + 0.05 - 1e-12);
    CHECK(p.position(i).x() <= 20 - 0.5 * 5 - 0.05 + 1e-12);
    CHECK(p.position(i).y() >= 400 - 5 - 1e-12);
    CHECK(p.position(i).y() <= 400 - 2.5 + 1e-12);
  }
}

TEST_CASE("a blocked band places nothing; each step takes 20 tries of 6 draws, and the rod waits", "[feeder]") {
  World w;
  addBox(w, 20, 400);
  FeedSpec f = tallBox(200, 5, 20);
  f.rate = 1000;
  const std::uint32_t rod = w.addShape(makeRod(5));
  Feeder feeder(f, rod);
  // Block the band (centres at y = 395..397.5) with rows of touching rods one w apart: no spot fits.
  for (int row = 0; row < 6; ++row)
    for (int k = 0; k < 4; ++k) w.addParticle(rod, Vec2(2.5 + 5.0 * k, 394.0 + row), 0.0);
  const int walls_and_rows = w.particles.size();
  const std::string state = feeder.randomState();
  const double dt = w.params.dt;
  for (int k = 0; k < 10; ++k) CHECK(feeder.feed(w, 0.15 + k * dt) == 0);
  CHECK(feeder.inserted() == 0);
  CHECK(w.particles.size() == walls_and_rows);
  Random expected(1);
  expected.setState(state);
  for (int k = 0; k < 10 * 20 * 6; ++k) expected.uniform();
  CHECK(feeder.randomState() == expected.state());
  // Clear the band (move the rows far down): the next call places every rod due that fits.
  ParticleStore& p = w.particles;
  for (int i = p.first_mobile; i < p.size(); ++i) p.y[0][i] -= 300.0;
  CHECK(feeder.feed(w, 0.15) > 0);
  CHECK(smallestGap(w, 5, walls_and_rows) >= 0.05 - 1e-12);
}

TEST_CASE("the deposit top is the top of the highest slab at least 30 % filled by touching rods", "[feeder]") {
  World w;
  addBox(w, 20, 400);
  FeedSpec f = tallBox(10, 2, 20);
  f.mode = FeedMode::DropHeight;
  f.drop_height = 2;
  const std::uint32_t rod = w.addShape(makeRod(2));
  Feeder feeder(f, rod);
  CHECK(feeder.depositTop(w) == 0.0);
  // A row of 7 touching rods (area 2 - 1 + pi/4 each) in the slab 2..4: 12.5 w^2 of the 40 w^2
  // slab, 31 %; the first slab is empty.
  for (int k = 0; k < 7; ++k) w.addParticle(rod, Vec2(2.0 + 2.5 * k, 3.0), 0.0);
  ParticleStore& p = w.particles;
  for (int i = p.first_mobile; i < p.size(); ++i) p.contact_count[i] = 1;
  CHECK(feeder.depositTop(w) == Approx(4.0));
  // Rods that touch nothing (in flight) do not count, however many.
  for (int k = 0; k < 7; ++k) w.addParticle(rod, Vec2(2.0 + 2.5 * k, 9.0), 0.0);
  CHECK(feeder.depositTop(w) == Approx(4.0));
  // One rod fewer in the touching row: 26 %, below the 30 %: the floor again.
  p.contact_count[p.first_mobile] = 0;
  CHECK(feeder.depositTop(w) == 0.0);
  // Drop mode: the line is drop_height + 1/2 rod lengths above the top.
  for (int i = p.first_mobile; i < p.first_mobile + 7; ++i) p.contact_count[i] = 1;
  CHECK(feeder.insertionHeight(w) == Approx(4.0 + 2 * 2 + 1.0));
}

TEST_CASE("in drop mode each rod enters within one rod length above the line, as the deposit grows and shrinks",
          "[feeder]") {
  // The feeder keeps the last deposit top as a hint; the line must still follow the full count.
  World w;
  addBox(w, 20, 400);
  FeedSpec f = tallBox(100, 2, 20);
  f.mode = FeedMode::DropHeight;
  f.drop_height = 1;
  f.rate = 1.0;  // one rod due per second: one per call below
  const std::uint32_t rod = w.addShape(makeRod(2));
  Feeder feeder(f, rod);
  ParticleStore& p = w.particles;
  int call = 0;
  for (const int rows : {2, 12, 5, 0, 9, 3, 20, 1}) {
    // A deposit of `rows` rows of 7 touching rods, one slab (2 w) apart, then the rods fed so far.
    World fresh;
    addBox(fresh, 20, 400);
    fresh.addShape(makeRod(2));
    for (int r = 0; r < rows; ++r)
      for (int k = 0; k < 7; ++k) fresh.addParticle(rod, Vec2(2.0 + 2.5 * k, 1.0 + 2.0 * r), 0.0);
    for (int i = fresh.particles.first_mobile; i < fresh.particles.size(); ++i) fresh.particles.contact_count[i] = 1;
    w = fresh;
    const double line = feeder.insertionHeight(w);
    CHECK(line == Approx(2.0 * rows + 3.0));
    REQUIRE(feeder.feed(w, double(call++)) == 1);
    const double y = p.position(p.size() - 1).y();
    CHECK(y >= line);
    CHECK(y <= line + 2.0);
  }
}
