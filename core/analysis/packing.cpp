#include "packing.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

namespace rods::analysis {

void validate(const Packing& p) {
  const std::size_t n = p.x.size();
  if (!(p.box_width > 0)) throw std::invalid_argument("Packing: box_width must be positive");
  if (p.y.size() != n || p.theta.size() != n || p.aspect_ratio.size() != n || p.area.size() != n)
    throw std::invalid_argument("Packing: per-rod arrays differ in length");
  const std::size_t m = p.a.size();
  if (p.b.size() != m || p.px.size() != m || p.py.size() != m || p.fx.size() != m ||
      p.fy.size() != m)
    throw std::invalid_argument("Packing: per-contact arrays differ in length");
  const int rods = static_cast<int>(n);
  for (std::size_t c = 0; c < m; ++c) {
    for (int end : {p.a[c], p.b[c]})
      if (end < -1 || end >= rods)
        throw std::invalid_argument("Packing: contact " + std::to_string(c) +
                                    " names rod " + std::to_string(end));
    if (p.a[c] < 0 && p.b[c] < 0)
      throw std::invalid_argument("Packing: contact " + std::to_string(c) + " joins two walls");
  }
}

double rodArea(double aspect_ratio) { return aspect_ratio - 1.0 + std::numbers::pi / 4.0; }

double depositTop(const Packing& p) {
  double top = 0;
  for (int i = 0; i < p.rodCount(); ++i)
    top = std::max(top, p.y[i] + coreHalfLength(p.aspect_ratio[i]) * std::abs(std::sin(p.theta[i])) +
                            kRodRadius);
  return top;
}

double meanAspectRatio(const Packing& p) {
  if (p.aspect_ratio.empty()) return 1.0;
  double s = 0;
  for (double d : p.aspect_ratio) s += d;
  return s / static_cast<double>(p.aspect_ratio.size());
}

double maxAspectRatio(const Packing& p) {
  double m = 1.0;
  for (double d : p.aspect_ratio) m = std::max(m, d);
  return m;
}

double stressUnit(const Packing& p) {
  const double u = p.density * p.gravity * p.box_width;
  return u > 0 ? u : 1.0;
}

}  // namespace rods::analysis
