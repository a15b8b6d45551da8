#include "broadphase.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>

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

bool CellPairFinder::bin(const CellGrid& grid, int row0, int row1, const std::vector<Aabb>& boxes,
                         double grow_by, const std::int32_t* members, std::size_t member_count) {
  const int nx = grid.nx;
  const int rows = row1 - row0;
  if (rows <= 0) return false;
  // Member m's cells: columns cx0..cx1 of the band's rows cy0..cy1 (none when cy0 > cy1). Found
  // twice (count, then fill) rather than stored: the finder's scratch stays small.
  struct Cells {
    int cx0, cy0, cx1, cy1;
  };
  auto cellsOf = [&](std::size_t m) {
    const Aabb b = grown(boxes[members[m]], grow_by);
    // Cell indices are clamped into the grid (monotonically), so the home-cell rule stays exact.
    const int cy0 = grid.cellY(b.y0), cy1 = grid.cellY(b.y1);
    if (cy1 < row0 || cy0 >= row1) return Cells{0, 0, -1, -1};
    return Cells{grid.cellX(b.x0), std::max(cy0, row0) - row0, grid.cellX(b.x1), std::min(cy1, row1 - 1) - row0};
  };
  const std::size_t cells = static_cast<std::size_t>(nx) * rows;
  cell_start_.assign(cells + 1, 0);
  for (std::size_t m = 0; m < member_count; ++m) {
    const Cells r = cellsOf(m);
    for (int cy = r.cy0; cy <= r.cy1; ++cy)
      for (int cx = r.cx0; cx <= r.cx1; ++cx) ++cell_start_[cy * nx + cx + 1];
  }
  std::partial_sum(cell_start_.begin(), cell_start_.end(), cell_start_.begin());
  entries_.resize(cell_start_.back());
  // Filled from the back, members in descending order, so that each cell's list ascends; each
  // cursor cell_start_[c + 1] (the end of cell c) ends at the start of cell c.
  for (std::size_t m = member_count; m-- > 0;) {
    const Cells r = cellsOf(m);
    for (int cy = r.cy0; cy <= r.cy1; ++cy)
      for (int cx = r.cx0; cx <= r.cx1; ++cx) entries_[--cell_start_[cy * nx + cx + 1]] = members[m];
  }
  // Now cell_start_[c + 1] is the start of cell c: shift down by one, the total at the end.
  for (std::size_t c = 0; c < cells; ++c) cell_start_[c] = cell_start_[c + 1];
  cell_start_[cells] = static_cast<std::int32_t>(entries_.size());
  return true;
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
  finder_.findPairs(grid_, 0, grid_.ny, boxes, 0.0, all_.data(), all_.size(), ids, first_mobile, pairs);
}

}  // namespace rods
