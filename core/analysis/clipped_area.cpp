#include "clipped_area.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>

namespace rods::analysis {
namespace {

// A convex polygon of at most 12 vertices on the stack: a rectangle cut by up to 8 half-planes
// never has more, and the hot loop must not allocate.
struct Polygon {
  std::array<Vec2, 12> v;
  int n = 0;
};

Polygon rectPolygon(const Rect& r) {
  Polygon p;
  p.v[0] = Vec2(r.x0, r.y0);
  p.v[1] = Vec2(r.x1, r.y0);
  p.v[2] = Vec2(r.x1, r.y1);
  p.v[3] = Vec2(r.x0, r.y1);
  p.n = 4;
  return p;
}

// Keeps the part of the convex polygon where normal . x <= offset (Sutherland-Hodgman, one plane).
Polygon clip(const Polygon& in, const Vec2& normal, double offset) {
  Polygon out;
  for (int i = 0; i < in.n; ++i) {
    const Vec2& p = in.v[i];
    const Vec2& q = in.v[(i + 1) % in.n];
    const double dp = normal.dot(p) - offset, dq = normal.dot(q) - offset;
    if (dp <= 0) out.v[out.n++] = p;
    if ((dp < 0 && dq > 0) || (dp > 0 && dq < 0)) out.v[out.n++] = p + (dp / (dp - dq)) * (q - p);
  }
  return out;
}

Polygon clipToRect(Polygon p, const Rect& r) {
  p = clip(p, Vec2(-1, 0), -r.x0);
  p = clip(p, Vec2(1, 0), r.x1);
  p = clip(p, Vec2(0, -1), -r.y0);
  return clip(p, Vec2(0, 1), r.y1);
}

double shoelace(const Polygon& p) {
  double s = 0;
  for (int i = 0; i < p.n; ++i) s += cross(p.v[i], p.v[(i + 1) % p.n]);
  return 0.5 * s;
}

Rect intersect(const Rect& a, const Rect& b) {
  return Rect{std::max(a.x0, b.x0), std::max(a.y0, b.y0), std::min(a.x1, b.x1),
              std::min(a.y1, b.y1)};
}
bool isEmpty(const Rect& r) { return !(r.x0 < r.x1 && r.y0 < r.y1); }
bool contains(const Rect& outer, const Rect& inner) {
  return outer.x0 <= inner.x0 && outer.y0 <= inner.y0 && outer.x1 >= inner.x1 &&
         outer.y1 >= inner.y1;
}

// Area of the half-disk {|x - centre| <= r, outward . (x - centre) >= 0} inside rect.
double halfDiskAreaInRect(const Vec2& centre, const Vec2& outward, double r, const Rect& rect) {
  const Rect box = intersect(rect, Rect{centre.x() - r, centre.y() - r, centre.x() + r, centre.y() + r});
  if (isEmpty(box)) return 0.0;
  Polygon poly = clip(rectPolygon(box), -outward, -outward.dot(centre));
  double s = 0;
  for (int i = 0; i < poly.n; ++i)
    s += diskTriangleArea(poly.v[i] - centre, poly.v[(i + 1) % poly.n] - centre, r);
  return s;
}

}  // namespace

double diskTriangleArea(const Vec2& p, const Vec2& q, double r) {
  const Vec2 d = q - p;
  const double dd = d.squaredNorm();
  if (dd == 0) return 0.0;
  auto sector = [r](const Vec2& u, const Vec2& v) {
    return 0.5 * r * r * std::atan2(cross(u, v), u.dot(v));
  };
  // |p + t d| = r at t = (-pd -+ sqrt(disc)) / dd; the chord [t1, t2] is inside the disk.
  const double pd = p.dot(d);
  const double disc = pd * pd - dd * (p.squaredNorm() - r * r);
  if (disc <= 0) return sector(p, q);
  const double root = std::sqrt(disc);
  const double t1 = std::clamp((-pd - root) / dd, 0.0, 1.0);
  const double t2 = std::clamp((-pd + root) / dd, 0.0, 1.0);
  const Vec2 a = p + t1 * d, b = p + t2 * d;
  return sector(p, a) + 0.5 * cross(a, b) + sector(b, q);
}

double rodAreaInRect(const Vec2& c, double theta, double half_length, double radius,
                     const Rect& rect) {
  const Vec2 u(std::cos(theta), std::sin(theta));
  const Vec2 n = perp(u);
  const double ex = half_length * std::abs(u.x()) + radius;
  const double ey = half_length * std::abs(u.y()) + radius;
  const Rect bounds{c.x() - ex, c.y() - ey, c.x() + ex, c.y() + ey};
  const Rect box = intersect(rect, bounds);
  if (isEmpty(box)) return 0.0;
  if (contains(rect, bounds))
    return 4.0 * half_length * radius + std::numbers::pi * radius * radius;

  const Vec2 A = c - half_length * u, B = c + half_length * u;
  double core = 0;
  if (half_length > 0) {
    Polygon rod;
    rod.v[0] = A - radius * n;
    rod.v[1] = B - radius * n;
    rod.v[2] = B + radius * n;
    rod.v[3] = A + radius * n;
    rod.n = 4;
    core = shoelace(clipToRect(rod, box));
  }
  return core + halfDiskAreaInRect(B, u, radius, box) + halfDiskAreaInRect(A, -u, radius, box);
}

}  // namespace rods::analysis
