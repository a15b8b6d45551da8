#include "packed_bed.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

#include <algorithm>
#include <vector>

#include "contact_geometry.hpp"
#include "random.hpp"

namespace rods {

namespace {

struct Placed {
  Vec2 p0, p1;
};

}  // namespace

World makePackedBed(const PackedBedSpec& spec, const ModelParams& params) {
  if (spec.count < 1) throw std::invalid_argument("count must be >= 1");
  const double d = spec.aspect_ratio;
  const double width = spec.box_width > 0 ? spec.box_width : 20.0 * d;
  if (width < d + 0.1) throw std::invalid_argument("box narrower than a rod");
  // Rows of slots of length d + 0.05; each row is shifted by a random offset and every rod is
  // lowered onto what is below it (floor or earlier rods) until it touches, plus `gap`.
  const double slot = d + 0.05;
  const int per_row = std::max(1, static_cast<int>(std::floor((width - 0.05) / slot)));
  const double half = 0.5 * (d - 1.0);
  World w;
  w.params = params;
  const int rows = (spec.count + per_row - 1) / per_row;
  addBox(w, width, 2.0 * rows * (1.0 + d * std::sin(spec.tilt)) + 10.0 * d);
  const std::uint32_t rod = w.addShape(makeRod(d));
  Random rng(spec.seed);
  std::vector<Placed> placed;
  placed.reserve(spec.count);
  // Rows that can reach under a new rod: two for flat rods, more when tilted rods span rows.
  const std::size_t window =
      static_cast<std::size_t>(2 + std::ceil(d * std::sin(std::min(spec.tilt, 0.5 * M_PI)))) * per_row + 2;
  const auto firstBelow = [&] { return placed.size() > window ? placed.size() - window : std::size_t(0); };
  double shift = 0;
  for (int k = 0; k < spec.count; ++k) {
    const int c = k % per_row;
    if (c == 0) shift = rng.uniform(0.0, width - per_row * slot);
    const double x = shift + (c + 0.5) * slot;
    const double a = rng.uniform(-spec.tilt, spec.tilt);
    const Vec2 u(std::cos(a) * half, std::sin(a) * half);
    auto overlaps = [&](double y) {
      const Vec2 q0 = Vec2(x, y) - u, q1 = Vec2(x, y) + u;
      if (std::min(q0.y(), q1.y()) < 0.5) return true;  // floor face at y = 0
      for (std::size_t j = firstBelow(); j < placed.size(); ++j)
        if (coreDistance(q0, q1, placed[j].p0, placed[j].p1) < 1.0) return true;
      return false;
    };
    double lo = 0.5 + std::abs(u.y());
    double hi = lo;
    for (std::size_t j = firstBelow(); j < placed.size(); ++j)
      hi = std::max(hi, std::max(placed[j].p0.y(), placed[j].p1.y()) + 1.0 + std::abs(u.y()) + 1e-9);
    // Lower the rod from above everything in steps smaller than any feature, then bisect the last
    // step: the first overlap met on the way down is the support (holes further down don't count).
    double y = hi;
    while (y - 0.05 > lo && !overlaps(y - 0.05)) y -= 0.05;
    if (y - 0.05 <= lo && !overlaps(lo)) {
      y = lo;
    } else {
      double below = std::max(lo, y - 0.05);
      for (int it = 0; it < 50; ++it) {
        const double mid = 0.5 * (below + y);
        (overlaps(mid) ? below : y) = mid;
      }
    }
    y += spec.gap;
    placed.push_back({Vec2(x, y) - u, Vec2(x, y) + u});
    w.addParticle(rod, Vec2(x, y), a);
  }
  w.params.cohesion_force = spec.bond_number * w.meanMobileMass() * w.params.gravity.norm();
  return w;
}

void changeTimeStep(World& w, double new_dt) {
  if (!(new_dt > 0.0) || !std::isfinite(new_dt))
    throw std::invalid_argument("dt must be finite and > 0, got " + std::to_string(new_dt));
  const double ratio = new_dt / w.params.dt;
  double scale = 1.0;
  for (int k = 1; k < kGearOrder; ++k) {
    scale *= ratio;
    for (auto* col : {&w.particles.x[k], &w.particles.y[k], &w.particles.th[k]})
      for (double& v : *col) v *= scale;
  }
  w.params.dt = new_dt;
}

}  // namespace rods
