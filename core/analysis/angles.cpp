#include "angles.hpp"

#include <algorithm>
#include <stdexcept>

namespace rods::analysis {

AngleHistogram angleHistogram(const std::vector<double>& angles, int bins) {
  if (bins < 1) throw std::invalid_argument("angleHistogram: bins must be at least 1");
  AngleHistogram h;
  h.bin_width = std::numbers::pi / bins;
  h.centre.resize(bins);
  h.density.assign(bins, 0.0);
  h.count.assign(bins, 0);
  for (int k = 0; k < bins; ++k) h.centre[k] = (k + 0.5) * h.bin_width;
  for (double a : angles) {
    const int k = std::min(bins - 1, static_cast<int>(wrapHalfTurn(a) / h.bin_width));
    ++h.count[k];
  }
  h.total = static_cast<long>(angles.size());
  if (h.total > 0)
    for (int k = 0; k < bins; ++k)
      h.density[k] = static_cast<double>(h.count[k]) / (static_cast<double>(h.total) * h.bin_width);
  return h;
}

}  // namespace rods::analysis
