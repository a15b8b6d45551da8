#include "broadphase.hpp"

#include <algorithm>
#include <cmath>

namespace rods {

void CellBroadphase::findPairs(const std::vector<Aabb>& boxes, const std::uint32_t* ids,
                               int first_mobile, double cell_size, std::vector<std::uint64_t>& pairs) {
  pairs.clear();
  const int n = static_cast<int>(boxes.size());
  if (first_mobile >= n) {
    nx_ = ny_ = 0;
    return;
  }
  // The grid covers the mobile particles only; fixed walls are clipped to it.
  Aabb g = boxes[first_mobile];
  for (int i = first_mobile + 1; i < n; ++i) {
    g.x0 = std::min(g.x0, boxes[i].x0); g.y0 = std::min(g.y0, boxes[i].y0);
    g.x1 = std::max(g.x1, boxes[i].x1); g.y1 = std::max(g.y1, boxes[i].y1);
  }
  double h = cell_size;
  // A particle far away must not make the grid huge: cap the cell count and coarsen instead.
  const double max_cells = 8.0 * n + 64.0;
  const double want = std::ceil((g.x1 - g.x0) / h + 1) * std::ceil((g.y1 - g.y0) / h + 1);
  if (want > max_cells) h *= std::sqrt(want / max_cells);
  for (;;) {
    nx_ = std::max(1, static_cast<int>(std::ceil((g.x1 - g.x0) / h)));
    ny_ = std::max(1, static_cast<int>(std::ceil((g.y1 - g.y0) / h)));
    if (double(nx_) * ny_ <= max_cells) break;
    h *= 1.05;
  }
  const double inv_h = 1.0 / h;
  auto cellX = [&](double x) { return std::clamp(static_cast<int>((x - g.x0) * inv_h), 0, nx_ - 1); };
  auto cellY = [&](double y) { return std::clamp(static_cast<int>((y - g.y0) * inv_h), 0, ny_ - 1); };

  range_.assign(4 * static_cast<size_t>(n), 0);
  cell_start_.assign(static_cast<size_t>(nx_) * ny_ + 1, 0);
  for (int i = 0; i < n; ++i) {
    const Aabb& b = boxes[i];
    std::int32_t* r = &range_[4 * static_cast<size_t>(i)];
    if (!b.overlaps(g)) {
      r[0] = 1; r[2] = 0;  // empty range
      continue;
    }
    r[0] = cellX(b.x0); r[1] = cellY(b.y0); r[2] = cellX(b.x1); r[3] = cellY(b.y1);
    for (int cy = r[1]; cy <= r[3]; ++cy)
      for (int cx = r[0]; cx <= r[2]; ++cx) ++cell_start_[cy * nx_ + cx + 1];
  }
  for (size_t c = 1; c < cell_start_.size(); ++c) cell_start_[c] += cell_start_[c - 1];
  entries_.resize(cell_start_.back());
  std::vector<std::int32_t> fill(cell_start_.begin(), cell_start_.end() - 1);
  for (int i = 0; i < n; ++i) {
    const std::int32_t* r = &range_[4 * static_cast<size_t>(i)];
    for (int cy = r[1]; cy <= r[3]; ++cy)
      for (int cx = r[0]; cx <= r[2]; ++cx) entries_[fill[cy * nx_ + cx]++] = i;
  }

  for (int cy = 0; cy < ny_; ++cy) {
    for (int cx = 0; cx < nx_; ++cx) {
      const int c = cy * nx_ + cx;
      const std::int32_t begin = cell_start_[c], end = cell_start_[c + 1];
      for (std::int32_t u = begin; u < end; ++u) {
        const int i = entries_[u];
        const Aabb& bi = boxes[i];
        for (std::int32_t v = u + 1; v < end; ++v) {
          const int j = entries_[v];
          if (j < first_mobile) continue;  // entries are in index order: j > i, so i fixed too
          const Aabb& bj = boxes[j];
          if (!bi.overlaps(bj)) continue;
          // Report the pair only from the cell of the intersection's lower-left corner.
          if (cellX(std::max(bi.x0, bj.x0)) != cx || cellY(std::max(bi.y0, bj.y0)) != cy) continue;
          const std::uint32_t a = ids[i], b = ids[j];
          pairs.push_back(a < b ? (std::uint64_t(a) << 32 | b) : (std::uint64_t(b) << 32 | a));
        }
      }
    }
  }
  std::sort(pairs.begin(), pairs.end());
}

}  // namespace rods
