#include <catch2/catch.hpp>

#include <random>

#include "analyze.hpp"
#include "packings.hpp"

using namespace rods;
using namespace rods::analysis;
using test::addContact;
using test::addRod;
using Catch::Matchers::WithinAbs;
using Catch::Matchers::WithinRel;

namespace {
// 6000 rods d = 10 in 600 rows of 10 in a box W = 100 (end to end, so no rod centre sits on an
// RVE edge), slightly tilted, each resting on the rod below through two contacts. The load through the cut at depth h below the top follows a
// Janssen curve c (1 - exp(-h / h_s)), as if the walls carried the rest.
Packing paperSizedPacking(double h_s_over_w) {
  const double d = 10, width = 100, period = width / 10;
  const int rows = 600;
  Packing p = test::emptyPacking(width, 1, 1);
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> tilt(-0.05, 0.05);
  for (int j = 0; j < rows; ++j)
    for (int i = 0; i < 10; ++i) addRod(p, period * (i + 0.5), j + 0.5, tilt(rng), d);
  const double top = rows, c = 500;
  auto load = [&](double y) { return c * -std::expm1(-(top - y) / (h_s_over_w * width)); };
  for (int j = 0; j < rows; ++j)
    for (int i = 0; i < 10; ++i)
      for (double side : {-4.0, 4.0})
        addContact(p, j * 10 + i, j == 0 ? -1 : (j - 1) * 10 + i, Vec2(period * (i + 0.5) + side, j),
                   Vec2(0, 0.5 * load(j)));
  return p;
}
}  // namespace

TEST_CASE("analyzePacking on a paper-sized packing: consistent and fast", "[analysis][analyze]") {
  const double h_s = 1.2;
  const Packing p = paperSizedPacking(h_s);
  REQUIRE(p.rodCount() == 6000);
  // (Its speed is a benchmark matter, not a test's: tests must pass on a loaded machine.)
  const AnalysisResult r = analyzePacking(p);

  CHECK_THAT(r.mean_aspect_ratio, WithinRel(10.0, 1e-12));
  // The rows fill the box from 0 to 600 (tilts raise the top by at most 4.5 sin 0.05).
  CHECK(r.y_max > 600.0);
  CHECK(r.y_max < 600.0 + 4.5 * 0.05);
  // The wrapper reports the bulk kernel's value. Ten rods of area 9 + pi/4 per unit row of width
  // 100; tilted rods are at most 4.5 cos 0.05 + 0.5 < 5 wide, so the side cuts at 10 and 90 miss
  // them, while the cuts at 0.2 and 0.8 y_max cross one row each, which can shift the fraction
  // by at most two rows' share of the 0.6 y_max high region.
  CHECK(r.bulk_fraction == areaFraction(p, bulkRegion(p)));
  const double row_fraction = 10 * rodArea(10) / 100;
  CHECK_THAT(r.bulk_fraction, WithinAbs(row_fraction, 2 * row_fraction / (0.6 * 600)));
  double integral = 0;
  for (double f : r.orientation.density) integral += f * r.orientation.bin_width;
  CHECK_THAT(integral, WithinAbs(1.0, 1e-12));
  // Tilts within +-0.05 rad: bins 0 and 35 of 5 degrees hold everything.
  CHECK(r.orientation.count[0] + r.orientation.count[35] == 6000);
  CHECK(r.q.pairs.size() == 300u);  // r < 3 d = 30 in bins of 0.1
  CHECK(r.principal_direction.total == 6000);
  CHECK(r.rve.nx == 2);
  CHECK(r.rve.ny == 12);  // y_max = 600.2: the bottom row takes the 0.2
  // Janssen load put in, Janssen shape out: the RVE rows average the curve over 50 of its
  // 120-deep scale and the profile is p = sigma_yy / 2 plus the tilt's small sigma_xx, so h_s
  // comes back within a few percent (10 % allowed) and converged.
  REQUIRE(r.janssen.converged);
  CHECK_THAT(r.janssen.h_s, WithinRel(h_s, 0.1));
  REQUIRE(r.field.sigma.size() == static_cast<std::size_t>(r.field.grid.nx * r.field.grid.ny));
  // Away from the top and floor, the field's RVE means follow the RVE values once the kernel
  // mass lost through the walls is put back: a node at x keeps the fraction
  // P(x) = (erf((W - x) / (sqrt 2 s)) + erf(x / (sqrt 2 s))) / 2 of an even load (8 % lost over
  // a 50-wide RVE with s = 10). What remains is the Janssen curvature over a kernel width
  // (s^2 / 2 h_s^2 ~ 0.3 %) and the uneven load pattern within 5 of a wall: 1 % allowed.
  const double s = r.field.width;
  for (int iy = 2; iy < r.rve.ny - 2; ++iy)
    for (int ix = 0; ix < r.rve.nx; ++ix) {
      const Rect cell = r.rve.cell(ix, iy);
      double kept = 0;
      int nodes = 0;
      for (int i = 0; i < r.field.grid.nx; ++i) {
        const double x = r.field.grid.node(i, 0).x();
        if (x < cell.x0 || x >= cell.x1) continue;
        kept += 0.5 * (std::erf((p.box_width - x) / (std::sqrt(2.0) * s)) + std::erf(x / (std::sqrt(2.0) * s)));
        ++nodes;
      }
      kept /= nodes;
      const int k = r.rve.index(ix, iy);
      CHECK_THAT(r.field_vs_rve.field_mean[k](1, 1) / kept, WithinRel(r.rve.sigma[k](1, 1), 0.01));
    }
}

TEST_CASE("analyzePacking rejects inconsistent input", "[analysis][analyze]") {
  Packing p = test::emptyPacking(10);
  addRod(p, 1, 1, 0, 2);
  addContact(p, 0, 3, Vec2(1, 1), Vec2(0, 1));
  CHECK_THROWS_AS(analyzePacking(p), std::invalid_argument);
  p.b[0] = -1;
  p.area.pop_back();
  CHECK_THROWS_AS(analyzePacking(p), std::invalid_argument);
}
