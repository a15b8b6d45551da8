#include "density_profile.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace rods::analysis {
namespace {
// Vertical half extent of a rod's swept shape about its centre.
double halfHeight(double d, double theta) {
  return coreHalfLength(d) * std::abs(std::sin(theta)) + kRodRadius;
}
}  // namespace

DensityProfile densityProfile(const Packing& p, int slabs) {
  if (slabs < 1) throw std::invalid_argument("densityProfile: slabs must be at least 1");
  DensityProfile prof;
  prof.y_max = depositTop(p);
  prof.y_centre.resize(slabs);
  prof.fraction.assign(slabs, 0.0);
  if (prof.y_max <= 0) return prof;
  const double h = prof.y_max / slabs;
  prof.slab_height = h;
  for (int k = 0; k < slabs; ++k) prof.y_centre[k] = (k + 0.5) * h / prof.y_max;

  for (int i = 0; i < p.rodCount(); ++i) {
    const double d = p.aspect_ratio[i], ext = halfHeight(d, p.theta[i]);
    // Only the slabs the rod's vertical extent touches.
    const int k0 = std::max(0, static_cast<int>(std::floor((p.y[i] - ext) / h)));
    const int k1 = std::min(slabs - 1, static_cast<int>(std::floor((p.y[i] + ext) / h)));
    for (int k = k0; k <= k1; ++k) {
      const Rect slab{0.0, k * h, p.box_width, (k + 1) * h};
      prof.fraction[k] += rodAreaInRect(p.centre(i), p.theta[i], coreHalfLength(d), kRodRadius, slab);
    }
  }
  for (double& f : prof.fraction) f /= p.box_width * h;
  return prof;
}

double areaFraction(const Packing& p, const Rect& rect) {
  if (!(rect.area() > 0)) return 0.0;
  double covered = 0;
  for (int i = 0; i < p.rodCount(); ++i)
    covered += rodAreaInRect(p.centre(i), p.theta[i], coreHalfLength(p.aspect_ratio[i]), kRodRadius,
                             rect);
  return covered / rect.area();
}

Rect bulkRegion(const Packing& p, double y_lo, double y_hi, double wall_margin) {
  const double top = depositTop(p);
  const double margin = wall_margin < 0 ? maxAspectRatio(p) : wall_margin;
  Rect r{margin, y_lo * top, p.box_width - margin, y_hi * top};
  if (!(r.x0 < r.x1)) {
    r.x0 = 0;
    r.x1 = p.box_width;
  }
  return r;
}

}  // namespace rods::analysis
