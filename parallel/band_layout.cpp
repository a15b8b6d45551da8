#include "band_layout.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace rods {

BandLayout BandLayout::make(const Aabb& domain, double cell, double max_box_height,
                            int target_bands, const std::vector<double>& box_y0) {
  if (!(cell > 0) || !(domain.x1 > domain.x0) || !(domain.y1 > domain.y0))
    throw std::invalid_argument("band layout: empty domain or non-positive cell size");
  BandLayout L;
  const int nx = std::max(1, static_cast<int>(std::ceil((domain.x1 - domain.x0) / cell)));
  const int ny = std::max(1, static_cast<int>(std::ceil((domain.y1 - domain.y0) / cell)));
  L.grid = CellGrid(domain.x0, domain.y0, cell, nx, ny);
  // A box spans at most two bands when the band is at least as tall as the box (plus one row for
  // the clamping of its edges to cell rows).
  L.min_rows = static_cast<int>(std::ceil(max_box_height / cell)) + 1;
  // Cut the rows into bands of about equal particle counts, each at least min_rows tall.
  std::vector<int> per_row(ny, 0);
  for (double y : box_y0) ++per_row[L.grid.cellY(y)];
  const int bands = std::max(1, std::min(target_bands, ny / L.min_rows));
  const double per_band = std::max(1.0, double(box_y0.size()) / bands);
  L.start_row = {0};
  int count = 0;
  for (int r = 0; r < ny; ++r) {
    count += per_row[r];
    const int rows_in_band = r + 1 - L.start_row.back();
    const bool room_left = ny - (r + 1) >= L.min_rows;  // the rest can still form a band
    if (rows_in_band >= L.min_rows && count >= per_band && room_left &&
        L.bandCount() + 1 < bands) {
      L.start_row.push_back(r + 1);
      count = 0;
    }
  }
  L.start_row.push_back(ny);
  L.band_of_row.resize(ny);
  for (int b = 0; b < L.bandCount(); ++b)
    for (int r = L.start_row[b]; r < L.start_row[b + 1]; ++r) L.band_of_row[r] = b;
  return L;
}

}  // namespace rods
