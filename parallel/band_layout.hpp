#pragma once
// Tiles of the step graph: horizontal bands of cell rows spanning the domain's width. The paper's
// box is tall and 20 d wide, so bands are its natural tiles: a band at least as tall as the
// largest particle box means a particle touches only its own band and the one above, and every
// stage of a band depends on at most its two neighbours.
#include <vector>

#include "broadphase.hpp"

namespace rods {

struct BandLayout {
  CellGrid grid;
  int rows_per_band = 1;
  int band_count = 1;

  int row0(int b) const { return b * rows_per_band; }
  int row1(int b) const { return b == band_count - 1 ? grid.ny : (b + 1) * rows_per_band; }
  // The band owning a box: the band of its lower edge's (clamped) cell row.
  int bandOfY(double y0) const {
    const int b = grid.cellY(y0) / rows_per_band;
    return b < band_count ? b : band_count - 1;
  }

  // domain: region to cover; cell: cell edge; max_box_height: tallest particle box (the band
  // floor); target_bands: how many bands to aim for (more bands, more parallelism and overhead).
  static BandLayout make(const Aabb& domain, double cell, double max_box_height, int target_bands);
};

}  // namespace rods
