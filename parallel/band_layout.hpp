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
  int min_rows = 1;                // a band is at least this many rows (one particle box)
  std::vector<int> start_row;      // band b covers rows [start_row[b], start_row[b + 1])
  std::vector<int> band_of_row;    // per grid row

  int bandCount() const { return static_cast<int>(start_row.size()) - 1; }
  int row0(int b) const { return start_row[b]; }
  int row1(int b) const { return start_row[b + 1]; }
  // The band owning a box: the band of its lower edge's (clamped) cell row.
  int bandOfY(double y0) const { return band_of_row[grid.cellY(y0)]; }

  // domain: region to cover; cell: cell edge; max_box_height: tallest particle box (the band
  // floor); target_bands: how many bands to aim for; box_y0: lower edges of the particles' boxes,
  // so that the bands hold about equal numbers of particles (results do not depend on it).
  static BandLayout make(const Aabb& domain, double cell, double max_box_height, int target_bands,
                         const std::vector<double>& box_y0);
};

}  // namespace rods
