#include "orientation_correlation.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace rods::analysis {

OrientationCorrelation orientationCorrelation(const Packing& p, double r_max, int bins) {
  if (bins < 1 || !(r_max > 0))
    throw std::invalid_argument("orientationCorrelation: need bins >= 1 and r_max > 0");
  OrientationCorrelation out;
  out.bin_width = r_max / bins;
  out.r.resize(bins);
  for (int k = 0; k < bins; ++k) out.r[k] = (k + 0.5) * out.bin_width;
  std::vector<double> sum(bins, 0.0);
  out.pairs.assign(bins, 0);

  const int n = p.rodCount();
  // cos 2(ti - tj) = c_i c_j + s_i s_j: no trigonometry inside the pair loop.
  std::vector<double> c2(n), s2(n);
  for (int i = 0; i < n; ++i) {
    c2[i] = std::cos(2 * p.theta[i]);
    s2[i] = std::sin(2 * p.theta[i]);
  }

  if (n > 1) {
    double x0 = p.x[0], x1 = p.x[0], y0 = p.y[0], y1 = p.y[0];
    for (int i = 1; i < n; ++i) {
      x0 = std::min(x0, p.x[i]); x1 = std::max(x1, p.x[i]);
      y0 = std::min(y0, p.y[i]); y1 = std::max(y1, p.y[i]);
    }
    // Cells at least r_max wide (so neighbours lie in adjacent cells), at most 2048 per side.
    const int nx = std::clamp(static_cast<int>((x1 - x0) / r_max), 1, 2048);
    const int ny = std::clamp(static_cast<int>((y1 - y0) / r_max), 1, 2048);
    const double cx = std::max((x1 - x0) / nx, r_max), cy = std::max((y1 - y0) / ny, r_max);
    auto cellOf = [&](int i) {
      const int ix = std::min(nx - 1, static_cast<int>((p.x[i] - x0) / cx));
      const int iy = std::min(ny - 1, static_cast<int>((p.y[i] - y0) / cy));
      return iy * nx + ix;
    };
    // Counting sort of the rods by cell.
    std::vector<int> start(nx * ny + 1, 0), order(n), cell(n);
    for (int i = 0; i < n; ++i) ++start[(cell[i] = cellOf(i)) + 1];
    for (int k = 0; k < nx * ny; ++k) start[k + 1] += start[k];
    std::vector<int> fill(start.begin(), start.end() - 1);
    for (int i = 0; i < n; ++i) order[fill[cell[i]]++] = i;

    const double r2max = r_max * r_max, inv_dr = 1.0 / out.bin_width;
    auto visit = [&](int i, int j) {
      const double dx = p.x[i] - p.x[j], dy = p.y[i] - p.y[j];
      const double r2 = dx * dx + dy * dy;
      if (r2 >= r2max) return;
      const int k = std::min(bins - 1, static_cast<int>(std::sqrt(r2) * inv_dr));
      sum[k] += c2[i] * c2[j] + s2[i] * s2[j];
      ++out.pairs[k];
    };
    // Half stencil: each unordered pair of cells once.
    const int stencil[4][2] = {{1, 0}, {-1, 1}, {0, 1}, {1, 1}};
    for (int iy = 0; iy < ny; ++iy)
      for (int ix = 0; ix < nx; ++ix) {
        const int self = iy * nx + ix;
        for (int a = start[self]; a < start[self + 1]; ++a)
          for (int b = a + 1; b < start[self + 1]; ++b) visit(order[a], order[b]);
        for (const auto& s : stencil) {
          const int jx = ix + s[0], jy = iy + s[1];
          if (jx < 0 || jx >= nx || jy >= ny) continue;
          const int other = jy * nx + jx;
          for (int a = start[self]; a < start[self + 1]; ++a)
            for (int b = start[other]; b < start[other + 1]; ++b) visit(order[a], order[b]);
        }
      }
  }
  out.q.resize(bins);
  for (int k = 0; k < bins; ++k)
    out.q[k] = out.pairs[k] > 0 ? sum[k] / static_cast<double>(out.pairs[k])
                                : std::numeric_limits<double>::quiet_NaN();
  return out;
}

}  // namespace rods::analysis
