#include "coarse_grained_stress.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

namespace rods::analysis {
namespace {

// erf(a) - erf(b) for a >= b without cancellation when both lie in the same tail.
double erfDifference(double a, double b) {
  if (b > 0) return std::erfc(b) - std::erfc(a);
  if (a < 0) return std::erfc(-a) - std::erfc(-b);
  return std::erf(a) - std::erf(b);
}

}  // namespace

FieldGrid boxFieldGrid(const Packing& p, double spacing) {
  if (!(spacing > 0)) throw std::invalid_argument("boxFieldGrid: spacing must be positive");
  FieldGrid g;
  g.spacing = spacing;
  g.nx = std::max(1, static_cast<int>(std::ceil(p.box_width / spacing)));
  g.ny = std::max(1, static_cast<int>(std::ceil(depositTop(p) / spacing)));
  // Anchored like the RVE tiling (x from the left wall, rows down from the deposit top), so that
  // with a spacing dividing the RVE size every RVE holds whole, centred blocks of nodes.
  g.x0 = 0;
  g.y0 = depositTop(p) - g.ny * spacing;
  return g;
}

double segmentKernel(const Vec2& r, const Vec2& from, const Vec2& to, double s) {
  const Vec2 seg = to - from, rel = r - from;
  const double length = seg.norm();
  const double inv2s2 = 1.0 / (2 * s * s);
  // Below 1e-6 s the piece is a point to within (L/s)^2 ~ 1e-12.
  if (length < 1e-6 * s) {
    const Vec2 mid = rel - 0.5 * seg;
    return std::exp(-mid.squaredNorm() * inv2s2) / (2 * std::numbers::pi * s * s);
  }
  const Vec2 e = seg / length;
  const double along = rel.dot(e), across = cross(e, rel);
  const double k = 1.0 / (std::numbers::sqrt2 * s);
  return std::exp(-across * across * inv2s2) * erfDifference(along * k, (along - length) * k) /
         (2 * std::sqrt(2 * std::numbers::pi) * s * length);
}

StressField coarseGrainedStress(const Packing& p, const FieldGrid& grid, double width,
                                double cutoff) {
  if (!(width > 0) || !(cutoff > 0))
    throw std::invalid_argument("coarseGrainedStress: width and cutoff must be positive");
  StressField f;
  f.grid = grid;
  f.width = width;
  f.sigma.assign(static_cast<std::size_t>(grid.nx) * grid.ny, Tensor2::Zero());
  const double unit = stressUnit(p), reach = cutoff * width, reach2 = reach * reach;

  // Adds one branch piece carrying moment m along from -> to.
  auto spread = [&](const Vec2& from, const Vec2& to, const Tensor2& m) {
    const double lo_x = std::min(from.x(), to.x()) - reach, hi_x = std::max(from.x(), to.x()) + reach;
    const double lo_y = std::min(from.y(), to.y()) - reach, hi_y = std::max(from.y(), to.y()) + reach;
    const int i0 = std::max(0, static_cast<int>(std::ceil((lo_x - grid.x0) / grid.spacing - 0.5)));
    const int i1 = std::min(grid.nx - 1, static_cast<int>(std::floor((hi_x - grid.x0) / grid.spacing - 0.5)));
    const int j0 = std::max(0, static_cast<int>(std::ceil((lo_y - grid.y0) / grid.spacing - 0.5)));
    const int j1 = std::min(grid.ny - 1, static_cast<int>(std::floor((hi_y - grid.y0) / grid.spacing - 0.5)));
    const Vec2 seg = to - from;
    const double seg2 = seg.squaredNorm();
    for (int j = j0; j <= j1; ++j)
      for (int i = i0; i <= i1; ++i) {
        const Vec2 r = grid.node(i, j);
        const double t = seg2 > 0 ? std::clamp((r - from).dot(seg) / seg2, 0.0, 1.0) : 0.0;
        if ((r - from - t * seg).squaredNorm() > reach2) continue;
        f.sigma[grid.index(i, j)] += segmentKernel(r, from, to, width) * m;
      }
  };
  for (int c = 0; c < p.contactCount(); ++c) {
    const Vec2 point = p.contactPoint(c), force = p.contactForce(c);
    if (p.a[c] >= 0) {
      const Vec2 centre = p.centre(p.a[c]);
      spread(centre, point, -(point - centre) * force.transpose() / unit);
    }
    if (p.b[c] >= 0) {
      const Vec2 centre = p.centre(p.b[c]);
      spread(centre, point, (point - centre) * force.transpose() / unit);
    }
  }
  return f;
}

RveComparison compareWithRve(const StressField& field, const RveGrid& rve) {
  RveComparison out;
  const int cells = rve.nx * rve.ny;
  out.field_mean.assign(cells, Tensor2::Zero());
  out.nodes.assign(cells, 0);
  out.rve = rve.sigma;
  const FieldGrid& g = field.grid;
  for (int iy = 0; iy < rve.ny; ++iy)
    for (int ix = 0; ix < rve.nx; ++ix) {
      const Rect r = rve.cell(ix, iy);
      const int k = rve.index(ix, iy);
      // Nodes with centre in [x0, x1) x [y0, y1).
      const int i0 = std::max(0, static_cast<int>(std::ceil((r.x0 - g.x0) / g.spacing - 0.5)));
      const int i1 = std::min(g.nx, static_cast<int>(std::ceil((r.x1 - g.x0) / g.spacing - 0.5)));
      const int j0 = std::max(0, static_cast<int>(std::ceil((r.y0 - g.y0) / g.spacing - 0.5)));
      const int j1 = std::min(g.ny, static_cast<int>(std::ceil((r.y1 - g.y0) / g.spacing - 0.5)));
      for (int j = j0; j < j1; ++j)
        for (int i = i0; i < i1; ++i) {
          out.field_mean[k] += field.sigma[g.index(i, j)];
          ++out.nodes[k];
        }
      if (out.nodes[k] > 0) out.field_mean[k] /= out.nodes[k];
    }
  return out;
}

}  // namespace rods::analysis
