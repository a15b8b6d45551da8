#pragma once
// Cell-list broadphase suited to elongated particles: every particle is binned into each cell its
// bounding box touches, so cells can be small (about a width) even for d = 10 rods. A pair is
// reported only by the cell holding the lower-left corner of the two boxes' intersection, so
// each overlapping pair appears exactly once without a hash set.
#include <cstdint>
#include <vector>

namespace rods {

struct Aabb {
  double x0, y0, x1, y1;
  bool overlaps(const Aabb& o) const { return x0 <= o.x1 && o.x0 <= x1 && y0 <= o.y1 && o.y0 <= y1; }
};

class CellBroadphase {
 public:
  // cell_size: edge of the square cells. Boxes [0, first_mobile) are fixed (never paired together).
  // Appends to `pairs` every overlapping pair as (id_lo << 32 | id_hi), sorted ascending.
  void findPairs(const std::vector<Aabb>& boxes, const std::uint32_t* ids, int first_mobile,
                 double cell_size, std::vector<std::uint64_t>& pairs);

  int cellCount() const { return nx_ * ny_; }
  std::size_t entryCount() const { return entries_.size(); }

 private:
  int nx_ = 0, ny_ = 0;
  std::vector<std::int32_t> cell_start_;  // CSR offsets, nx*ny + 1
  std::vector<std::int32_t> entries_;     // particle indices grouped by cell
  std::vector<std::int32_t> range_;       // per particle: cx0, cy0, cx1, cy1 (cx0 > cx1: unbinned)
};

}  // namespace rods
