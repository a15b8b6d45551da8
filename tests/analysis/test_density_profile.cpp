#include <catch2/catch.hpp>

#include "density_profile.hpp"
#include "packings.hpp"

using namespace rods;
using namespace rods::analysis;
using test::addContact;
using test::addRod;
using Catch::Matchers::WithinAbs;

TEST_CASE("brick lattice of horizontal rods: every slab has the row's fraction", "[analysis][density]") {
  // Rows of 4 rods d = 3 with unit gaps, odd rows shifted by half a gap (the rods stay inside
  // [0, W]); each row fills [k, k+1].
  const double d = 3, period = 4, width = 16;
  const int rows = 10;
  Packing p = test::emptyPacking(width);
  for (int k = 0; k < rows; ++k)
    for (int i = 0; i < 4; ++i)
      addRod(p, (i + 0.5) * period + (k % 2) * 0.5, k + 0.5, 0.0, d);
  const DensityProfile prof = densityProfile(p, rows);
  CHECK(prof.y_max == rows);
  REQUIRE(prof.fraction.size() == static_cast<std::size_t>(rows));
  const double expected = 4 * rodArea(d) / width;  // one row per unit slab
  for (int k = 0; k < rows; ++k) {
    CHECK_THAT(prof.fraction[k], WithinAbs(expected, 1e-12));
    CHECK_THAT(prof.y_centre[k], WithinAbs((k + 0.5) / rows, 1e-15));
  }
  // Slabs of 2.5 rows: the fractions change, but their sum still counts each rod once.
  const DensityProfile coarse = densityProfile(p, 4);
  double total = 0;
  for (double f : coarse.fraction) total += f * coarse.slab_height * width;
  CHECK_THAT(total, WithinAbs(rows * 4 * rodArea(d), 1e-10));
}

TEST_CASE("a tilted rod crossing slab boundaries is shared out exactly", "[analysis][density]") {
  Packing p = test::emptyPacking(20);
  addRod(p, 10, 5.5, 0.9, 10);  // top at 5.5 + 4.5 sin 0.9 + 0.5 = 9.525
  addRod(p, 10, 0.5, 0.0, 10);  // a floor rod, so y_max is set by the first one
  const DensityProfile prof = densityProfile(p, 37);
  double total = 0;
  for (double f : prof.fraction) total += f * prof.slab_height * p.box_width;
  // Each slab's piece is exact; the sum must give both rods' areas up to rounding.
  CHECK_THAT(total, WithinAbs(2 * rodArea(10), 1e-9));
  CHECK_THAT(prof.y_max, WithinAbs(6.0 + 4.5 * std::sin(0.9), 1e-14));
}

TEST_CASE("bulk fraction of lattices with known fill", "[analysis][density]") {
  SECTION("square lattice of unit disks: pi/4") {
    Packing p = test::emptyPacking(10);
    for (int j = 0; j < 10; ++j)
      for (int i = 0; i < 10; ++i) addRod(p, i + 0.5, j + 0.5, 0.0, 1.0);
    const Rect bulk = bulkRegion(p);
    // Margin one rod length (1), heights 0.2 and 0.8 of y_max = 10: cells cut along lattice lines.
    CHECK_THAT(bulk.x0, WithinAbs(1.0, 1e-15));
    CHECK_THAT(bulk.x1, WithinAbs(9.0, 1e-15));
    CHECK_THAT(bulk.y0, WithinAbs(2.0, 1e-15));
    CHECK_THAT(bulk.y1, WithinAbs(8.0, 1e-15));
    CHECK_THAT(areaFraction(p, bulk), WithinAbs(test::kPi / 4, 1e-13));
  }
  SECTION("standing rods d = 2 in 1 x 2 cells: (1 + pi/4) / 2") {
    Packing p = test::emptyPacking(12);
    for (int j = 0; j < 10; ++j)
      for (int i = 0; i < 12; ++i) addRod(p, i + 0.5, 2 * j + 1, test::kPi / 2, 2.0);
    const Rect bulk = bulkRegion(p);  // x in [2, 10], y in [4, 16]: whole cells
    CHECK_THAT(areaFraction(p, bulk), WithinAbs((1 + test::kPi / 4) / 2, 1e-13));
    // A margin that leaves no width falls back to the whole width.
    const Rect wide = bulkRegion(p, 0.2, 0.8, 7.0);
    CHECK(wide.x0 == 0.0);
    CHECK(wide.x1 == 12.0);
  }
}
