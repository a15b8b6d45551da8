#include "random_pile.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

#include "contact_geometry.hpp"
#include "random.hpp"

namespace rods {

namespace {

struct PlacedRod {
  Vec2 p0, p1;
  double top() const { return std::max(p0.y(), p1.y()) + 0.5; }
};

// Rods filed by the columns (one width wide) that their cores span.
class ColumnIndex {
 public:
  ColumnIndex(double width, int rods) : columns_(static_cast<std::size_t>(std::ceil(width)) + 1), seen_(rods, -1) {}
  void add(int k, const PlacedRod& r) {
    for (int c = column(std::min(r.p0.x(), r.p1.x()) - 0.5); c <= column(std::max(r.p0.x(), r.p1.x()) + 0.5); ++c)
      columns_[c].push_back(k);
  }
  // The rods whose columns meet [x0, x1], each once; `query` must differ between calls.
  void near(double x0, double x1, int query, std::vector<int>& out) {
    out.clear();
    for (int c = column(x0); c <= column(x1); ++c)
      for (int k : columns_[c])
        if (seen_[k] != query) {
          seen_[k] = query;
          out.push_back(k);
        }
  }

 private:
  int column(double x) const { return std::clamp(static_cast<int>(std::floor(x)), 0, int(columns_.size()) - 1); }
  std::vector<std::vector<int>> columns_;
  std::vector<int> seen_;
};

}  // namespace

World makeRandomPile(const RandomPileSpec& spec, const ModelParams& params) {
  if (spec.count < 1) throw std::invalid_argument("count must be >= 1, got " + std::to_string(spec.count));
  if (spec.tries < 1) throw std::invalid_argument("tries must be >= 1, got " + std::to_string(spec.tries));
  const double d = spec.aspect_ratio;
  if (!(d >= 1.0)) throw std::invalid_argument("aspect ratio must be >= 1, got " + std::to_string(d));
  const double width = spec.box_width > 0 ? spec.box_width : 20.0 * d;
  if (width < d + 0.1) throw std::invalid_argument("box narrower than a rod");
  const double half = 0.5 * (d - 1.0);
  Random rng(spec.seed);
  std::vector<PlacedRod> placed;
  placed.reserve(spec.count);
  ColumnIndex index(width, spec.count);
  std::vector<int> nearby;
  int query = 0;
  double pile_top = 0.0;
  std::vector<double> xs, ys, angles;
  for (int k = 0; k < spec.count; ++k) {
    double best_y = INFINITY, best_x = 0, best_a = 0;
    const double spot = rng.uniform(0.0, width);  // the tries fit the rod into one spot of the surface
    for (int t = 0; t < spec.tries; ++t) {
      const double a = rng.uniform(-0.5 * M_PI, 0.5 * M_PI);
      const Vec2 u(std::cos(a) * half, std::sin(a) * half);
      const double hx = std::abs(u.x()), hy = std::abs(u.y());
      const double x = std::clamp(spot + rng.uniform(-0.5, 0.5) * d, 0.5 + hx, width - 0.5 - hx);
      index.near(x - hx - 1.0, x + hx + 1.0, query++, nearby);
      // Highest first: lowering meets those first; the scan stops at rods entirely below.
      std::sort(nearby.begin(), nearby.end(), [&](int i, int j) { return placed[i].top() > placed[j].top(); });
      auto overlaps = [&](double y) {
        const Vec2 q0 = Vec2(x, y) - u, q1 = Vec2(x, y) + u;
        if (y - hy < 0.5) return true;  // the floor face at y = 0
        for (int j : nearby) {
          if (placed[j].top() < y - hy - 0.5) break;
          if (coreDistance(q0, q1, placed[j].p0, placed[j].p1) < 1.0) return true;
        }
        return false;
      };
      double y = (nearby.empty() ? 0.5 : placed[nearby.front()].top()) + hy + 0.6;
      const double step = 0.1;
      while (!overlaps(y - step)) y -= step;
      double below = y - step;  // overlapping; y is free: bisect to the contact
      for (int it = 0; it < 40; ++it) {
        const double mid = 0.5 * (below + y);
        (overlaps(mid) ? below : y) = mid;
      }
      if (y < best_y) {
        best_y = y;
        best_x = x;
        best_a = a;
      }
    }
    const Vec2 u(std::cos(best_a) * half, std::sin(best_a) * half);
    placed.push_back({Vec2(best_x, best_y) - u, Vec2(best_x, best_y) + u});
    index.add(k, placed.back());
    pile_top = std::max(pile_top, placed.back().top());
    xs.push_back(best_x);
    ys.push_back(best_y);
    angles.push_back(best_a);
  }
  World w;
  w.params = params;
  addBox(w, width, pile_top + 10.0 * d);
  const std::uint32_t rod = w.addShape(makeRod(d));
  for (int k = 0; k < spec.count; ++k) w.addParticle(rod, Vec2(xs[k], ys[k]), angles[k]);
  w.params.cohesion_force = spec.bond_number * w.meanMobileMass() * w.params.gravity.norm();
  return w;
}

}  // namespace rods
