#pragma once
// Cell-list broadphase suited to elongated particles: every particle is binned into each cell its
// bounding box touches, so cells can be small (about a width) even for d = 10 rods. A pair is
// reported only by the cell holding the lower-left corner of the two boxes' intersection, so
// each overlapping pair appears exactly once without a hash set, and a band of cell rows can be
// processed on its own (the parallel stepper's tiles).
#include <algorithm>
#include <cstdint>
#include <vector>

namespace rods {

struct Aabb {
  double x0, y0, x1, y1;
  bool overlaps(const Aabb& o) const { return x0 <= o.x1 && o.x0 <= x1 && y0 <= o.y1 && o.y0 <= y1; }
};

// A uniform grid of square cells; coordinates outside are clamped to the border cells.
struct CellGrid {
  double x0 = 0, y0 = 0, h = 1, inv_h = 1;
  int nx = 1, ny = 1;
  CellGrid() = default;
  CellGrid(double x0_, double y0_, double h_, int nx_, int ny_)
      : x0(x0_), y0(y0_), h(h_), inv_h(1.0 / h_), nx(nx_), ny(ny_) {}
  int cellX(double x) const {
    const double c = (x - x0) * inv_h;
    return c <= 0 ? 0 : (c >= nx ? nx - 1 : static_cast<int>(c));
  }
  int cellY(double y) const {
    const double c = (y - y0) * inv_h;
    return c <= 0 ? 0 : (c >= ny ? ny - 1 : static_cast<int>(c));
  }
  // Covers `bounds` with cells of edge `h`, coarsened so that there are at most max_cells.
  static CellGrid covering(const Aabb& bounds, double h, double max_cells);
};

// Finds the overlapping pairs among `members` whose home cell lies in rows [row0, row1), with
// every box (box_of(i), an Aabb) grown by `grow_by` on each side (the Verlet skin's half; 0: the
// boxes as they are). Members must be ascending indices; indices below first_mobile are fixed
// and never paired together. Appends (id_lo << 32 | id_hi) to `pairs`, sorted ascending within
// this call.
class CellPairFinder {
 public:
  template <class BoxOf>
  void findPairs(const CellGrid& grid, int row0, int row1, BoxOf&& box_of, double grow_by,
                 const std::int32_t* members, std::size_t member_count, const std::uint32_t* ids,
                 int first_mobile, std::vector<std::uint64_t>& pairs) {
    findPairsIf(grid, row0, row1, box_of, grow_by, members, member_count, ids, first_mobile, pairs,
                [](std::uint64_t) { return true; });
  }
  // The same, appending only the pairs for which keep(pair) is true (a cheaper test than the
  // narrowphase's, before the pair is stored and sorted).
  template <class BoxOf, class Keep>
  void findPairsIf(const CellGrid& grid, int row0, int row1, BoxOf&& box_of, double grow_by,
                   const std::int32_t* members, std::size_t member_count, const std::uint32_t* ids,
                   int first_mobile, std::vector<std::uint64_t>& pairs, Keep&& keep);
  std::size_t memoryBytes() const {
    return (cell_start_.capacity() + entries_.capacity()) * sizeof(std::int32_t);
  }

 private:
  static Aabb grown(const Aabb& b, double by) { return Aabb{b.x0 - by, b.y0 - by, b.x1 + by, b.y1 + by}; }
  // Bins the members into the cells of rows [row0, row1); false when there are no rows.
  template <class BoxOf>
  bool bin(const CellGrid& grid, int row0, int row1, BoxOf&& box_of, double grow_by, const std::int32_t* members,
           std::size_t member_count);

  std::vector<std::int32_t> cell_start_;  // CSR offsets over the band's cells
  std::vector<std::int32_t> entries_;     // member indices grouped by cell
};

template <class BoxOf>
bool CellPairFinder::bin(const CellGrid& grid, int row0, int row1, BoxOf&& box_of, double grow_by,
                         const std::int32_t* members, std::size_t member_count) {
  const int nx = grid.nx;
  const int rows = row1 - row0;
  if (rows <= 0) return false;
  // Member m's cells: columns cx0..cx1 of the band's rows cy0..cy1 (none when cy0 > cy1). Found
  // twice (count, then fill) rather than stored: the finder's scratch stays small.
  struct Cells {
    int cx0, cy0, cx1, cy1;
  };
  auto cellsOf = [&](std::size_t m) {
    const Aabb b = grown(box_of(members[m]), grow_by);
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
  for (std::size_t c = 0; c < cells; ++c) cell_start_[c + 1] += cell_start_[c];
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

template <class BoxOf, class Keep>
void CellPairFinder::findPairsIf(const CellGrid& grid, int row0, int row1, BoxOf&& box_of, double grow_by,
                                 const std::int32_t* members, std::size_t member_count, const std::uint32_t* ids,
                                 int first_mobile, std::vector<std::uint64_t>& pairs, Keep&& keep) {
  const std::size_t first_pair = pairs.size();
  if (!bin(grid, row0, row1, box_of, grow_by, members, member_count)) return;
  const int nx = grid.nx;
  const int rows = row1 - row0;
  for (int cy = 0; cy < rows; ++cy) {
    for (int cx = 0; cx < nx; ++cx) {
      const int c = cy * nx + cx;
      const std::int32_t begin = cell_start_[c], end = cell_start_[c + 1];
      for (std::int32_t u = begin; u < end; ++u) {
        const int i = entries_[u];
        const Aabb bi = grown(box_of(i), grow_by);
        for (std::int32_t v = u + 1; v < end; ++v) {
          const int j = entries_[v];
          if (j < first_mobile) continue;  // members ascend: j > i, so both are fixed
          const Aabb bj = grown(box_of(j), grow_by);
          if (!bi.overlaps(bj)) continue;
          // Report the pair only from the cell of the intersection's lower-left corner.
          if (grid.cellX(std::max(bi.x0, bj.x0)) != cx || grid.cellY(std::max(bi.y0, bj.y0)) != cy + row0)
            continue;
          const std::uint32_t a = ids[i], b = ids[j];
          const std::uint64_t pair = a < b ? (std::uint64_t(a) << 32 | b) : (std::uint64_t(b) << 32 | a);
          if (keep(pair)) pairs.push_back(pair);
        }
      }
    }
  }
  std::sort(pairs.begin() + static_cast<std::ptrdiff_t>(first_pair), pairs.end());
}

// The serial broadphase: one grid over the mobile particles' boxes, all rows, all particles.
class CellBroadphase {
 public:
  void findPairs(const std::vector<Aabb>& boxes, const std::uint32_t* ids, int first_mobile,
                 double cell_size, std::vector<std::uint64_t>& pairs);
  int cellCount() const { return grid_.nx * grid_.ny; }

 private:
  CellGrid grid_;
  CellPairFinder finder_;
  std::vector<std::int32_t> all_;
};

}  // namespace rods
