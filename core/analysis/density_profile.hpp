#pragma once
// Area fraction against height, and the volume fraction of the bulk.
// Slab k covers [k h, (k+1) h] x [0, W] with h = y_max / slabs and y_max = depositTop(); its
// fraction is (sum over rods of the exact area of the rod inside the slab) / (W h). Parts of rods
// that poke into a wall or the floor lie outside every slab and are not counted.
#include <vector>

#include "clipped_area.hpp"
#include "packing.hpp"

namespace rods::analysis {

struct DensityProfile {
  double y_max = 0;                // top of the deposit, depositTop()
  double slab_height = 0;          // h = y_max / slabs
  std::vector<double> y_centre;    // slab centres divided by y_max, bottom first
  std::vector<double> fraction;    // area fraction of each slab
};

DensityProfile densityProfile(const Packing& p, int slabs);

// Exact area fraction of the rods inside rect (the sum of clipped rod areas over rect's area).
double areaFraction(const Packing& p, const Rect& rect);

// The bulk: heights in [y_lo, y_hi] y_max, and more than wall_margin from each side wall.
// wall_margin < 0 means one rod length, the largest aspect ratio in rod widths. When the margin
// leaves no width, the whole width is used.
Rect bulkRegion(const Packing& p, double y_lo = 0.2, double y_hi = 0.8, double wall_margin = -1);

}  // namespace rods::analysis
