#include <catch2/catch.hpp>

#include "packings.hpp"
#include "rve_stress.hpp"

using namespace rods;
using namespace rods::analysis;
using test::addContact;
using test::addRod;
using Catch::Matchers::WithinAbs;
using Catch::Matchers::WithinRel;

namespace {
// Weight carried across a horizontal cut at height y of the stacked column (rods of unit height
// from y = 0 to y = n): rho g A (n - y).
double weightAbove(double y, int n, double d, double rho, double g) { return rho * g * rodArea(d) * (n - y); }
}  // namespace

TEST_CASE("RVE stress of a loaded column balances the weight above", "[analysis][rve]") {
  const double d = 5, rho = 2, g = 3, unit = rho * g * d;  // W = d
  for (int n : {100, 110, 90}) {  // 110, 90: the bottom row is 35 and 15 high
    const Packing p = test::stackedColumn(n, d, rho, g);
    const RveGrid grid = rveStress(p, particleStresses(p), 5 * d);
    CHECK(grid.nx == 1);  // W = d is closer to one column than to none
    CHECK(grid.ny == std::lround(n / 25.0));
    int rods = 0;
    for (int iy = 0; iy < grid.ny; ++iy) {
      const Rect r = grid.cell(0, iy);
      const Tensor2& s = grid.sigma[grid.index(0, iy)];
      // Sum rule: int over the row of sigma_yy dA = int_{y0}^{y1} (weight above y) dy. The rows
      // end on rod boundaries, so particle-centre weighting is exact here (rounding only).
      const double integral = 0.5 * (weightAbove(r.y0, n, d, rho, g) + weightAbove(r.y1, n, d, rho, g)) * (r.y1 - r.y0);
      CHECK_THAT(s(1, 1) * r.area() * unit, WithinRel(integral, 1e-12));
      CHECK_THAT(s(0, 0), WithinAbs(0.0, 1e-12));
      CHECK_THAT(s(0, 1), WithinAbs(0.0, 1e-12));
      rods += grid.rods[grid.index(0, iy)];
    }
    CHECK(rods == n);
    // The pressure profile is the hydrostatic line p = sigma_yy / 2 = phi rho g h / 2, phi = A/d,
    // at the row centres' depths (in units of rho g W, with x = h / W).
    const PressureProfile prof = pressureProfile(grid, p.box_width);
    REQUIRE(prof.depth.size() == static_cast<std::size_t>(grid.ny));
    for (std::size_t k = 0; k < prof.depth.size(); ++k) {
      const double h = prof.depth[k] * p.box_width;
      CHECK_THAT(prof.pressure[k], WithinRel(0.5 * rodArea(d) / d * rho * g * h / unit, 1e-12));
    }
    CHECK_THAT(prof.depth[0], WithinAbs(12.5 / d, 1e-12));
  }
}

TEST_CASE("RVE columns tile the width; rods count where their centre lies", "[analysis][rve]") {
  Packing p = test::emptyPacking(52, 1, 1);  // 52 / 10 rounds to 5 columns of 10.4
  addRod(p, 1, 0.5, 0, 2);
  addRod(p, 51.9, 0.5, 0, 2);
  addRod(p, 52.3, 0.5, 0, 2);  // centre pushed into the right wall: nearest column
  addRod(p, 30, 19.5, 0, 2);   // sets y_max = 20
  addContact(p, 0, -1, Vec2(1, 0), Vec2(0, 4));
  const RveGrid g = rveStress(p, particleStresses(p), 10);
  CHECK(g.nx == 5);
  CHECK_THAT(g.cell_width, WithinAbs(10.4, 1e-12));
  CHECK(g.ny == 2);
  CHECK(g.rods[g.index(0, 1)] == 1);
  CHECK(g.rods[g.index(4, 1)] == 2);
  CHECK(g.rods[g.index(2, 0)] == 1);
  // Rod 0: M_yy = -(-0.5)(4) = 2 over the cell area 10.4 x 10, unit rho g W = 52.
  CHECK_THAT(g.sigma[g.index(0, 1)](1, 1), WithinRel(2.0 / (104.0 * 52.0), 1e-12));
}
