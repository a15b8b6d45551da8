#include "broadphase.hpp"

#include <algorithm>
#include <cmath>

namespace rods {

CellGrid CellGrid::covering(const Aabb& g, double h, double max_cells) {
  const double want = std::ceil((g.x1 - g.x0) / h + 1) * std::ceil((g.y1 - g.y0) / h + 1);
  // A particle far away must not make the grid huge: coarsen instead.
  if (want > max_cells) h *= std::sqrt(want / max_cells);
  int nx = 1, ny = 1;
  for (;;) {
    nx = std::max(1, static_cast<int>(std::ceil((g.x1 - g.x0) / h)));
    ny = std::max(1, static_cast<int>(std::ceil((g.y1 - g.y0) / h)));
    if (double(nx) * ny <= max_cells) break;
    h *= 1.05;
  }
  return CellGrid(g.x0, g.y0, h, nx, ny);
}

void CellBroadphase::findPairs(const std::vector<Aabb>& boxes, const std::uint32_t* ids,
                               int first_mobile, double cell_size,
                               std::vector<std::uint64_t>& pairs) {
  pairs.clear();
  const int n = static_cast<int>(boxes.size());
  if (first_mobile >= n) return;
  // The grid covers the mobile particles only; fixed walls are clipped to it.
  Aabb g = boxes[first_mobile];
  for (int i = first_mobile + 1; i < n; ++i) {
    g.x0 = std::min(g.x0, boxes[i].x0); g.y0 = std::min(g.y0, boxes[i].y0);
    g.x1 = std::max(g.x1, boxes[i].x1); g.y1 = std::max(g.y1, boxes[i].y1);
  }
  grid_ = CellGrid::covering(g, cell_size, 8.0 * n + 64.0);
  // Boxes entirely outside the grid (fixed walls far away) must not be binned into border cells.
  all_.clear();
  for (int i = 0; i < n; ++i)
    if (boxes[i].overlaps(g)) all_.push_back(i);
  finder_.findPairs(grid_, 0, grid_.ny, [&](int i) -> const Aabb& { return boxes[i]; }, 0.0, all_.data(), all_.size(),
                    ids, first_mobile, pairs);
}

}  // namespace rods
