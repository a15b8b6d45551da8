#include "band_layout.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace rods {

BandLayout BandLayout::make(const Aabb& domain, double cell, double max_box_height,
                            int target_bands) {
  if (!(cell > 0) || !(domain.x1 > domain.x0) || !(domain.y1 > domain.y0))
    throw std::invalid_argument("band layout: empty domain or non-positive cell size");
  BandLayout L;
  const int nx = std::max(1, static_cast<int>(std::ceil((domain.x1 - domain.x0) / cell)));
  const int ny = std::max(1, static_cast<int>(std::ceil((domain.y1 - domain.y0) / cell)));
  L.grid = CellGrid(domain.x0, domain.y0, cell, nx, ny);
  // A box spans at most two bands when the band is at least as tall as the box (plus one row for
  // the clamping of its edges to cell rows).
  const int min_rows = static_cast<int>(std::ceil(max_box_height / cell)) + 1;
  const int wanted = static_cast<int>(std::ceil(double(ny) / std::max(1, target_bands)));
  L.rows_per_band = std::max(min_rows, wanted);
  L.band_count = std::max(1, ny / L.rows_per_band);  // the last band takes the remainder rows
  return L;
}

}  // namespace rods
