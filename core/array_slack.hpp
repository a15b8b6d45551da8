#pragma once
// Unused capacity after a per-particle array. With several bands each core streams through its
// own part of every array; a stream that runs to an array's end makes the hardware prefetcher
// fetch on past it, into the next allocation, where the first particles belong to another band:
// those lines are then pulled from the core that writes them. On the Zen 5 VM of bench/README.md
// (a core-to-core round trip of about 460 ns) the correct pass of the lowest band took 2.5x as
// long over its first quarter as over its middle; 4 KiB of slack after every array removed that.
#include <cstddef>
#include <vector>

namespace rods {

inline constexpr std::size_t kArraySlackBytes = 4096;

// Ensures at least kArraySlackBytes of capacity after v's end, reallocating with twice that, so
// that an array growing by a particle at a time reallocates once per slack's worth. Keeps v's
// contents.
template <class T>
void keepSlackAfter(std::vector<T>& v) {
  const std::size_t slack = (kArraySlackBytes + sizeof(T) - 1) / sizeof(T);
  if (v.capacity() - v.size() >= slack) return;
  std::vector<T> moved;
  moved.reserve(v.size() + 2 * slack);
  moved.assign(v.begin(), v.end());
  v.swap(moved);
}

}  // namespace rods
