#include "shape.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

namespace rods {

double Shape::boundingRadius() const {
  double r2 = 0;
  for (const Vec2& v : vertices) r2 = std::max(r2, v.squaredNorm());
  return std::sqrt(r2) + radius;
}

namespace {

// Area and second moment about the origin of a simple polygon (signed by orientation).
AreaMoments polygonMoments(const std::vector<Vec2>& p) {
  AreaMoments m;
  const size_t n = p.size();
  for (size_t i = 0; i < n; ++i) {
    const Vec2& a = p[i];
    const Vec2& b = p[(i + 1) % n];
    const double c = cross(a, b);
    m.area += 0.5 * c;
    m.second_moment += c * (a.squaredNorm() + a.dot(b) + b.squaredNorm()) / 12.0;
    m.first_moment += c * (a + b) / 6.0;
  }
  return m;
}

}  // namespace

AreaMoments areaMoments(const Shape& s) {
  const double r = s.radius;
  const double pi = std::numbers::pi;
  const int n = s.vertexCount();
  AreaMoments total;
  if (n == 0) return total;
  if (n == 1) {  // disk around the single vertex
    const double a = pi * r * r;
    total.area = a;
    total.second_moment = a * (r * r / 2 + s.vertices[0].squaredNorm());
    total.first_moment = a * s.vertices[0];
    return total;
  }
  // The swept shape is the core polygon, plus one rectangle of thickness r outside every boundary
  // edge, plus one circular sector per vertex filling the exterior angle. A 2-vertex core is
  // traversed as a closed 2-gon here (both sides of the segment), which is exactly right for area.
  if (n >= 3) total = polygonMoments(s.vertices);
  for (int i = 0; i < n; ++i) {
    const Vec2& a = s.vertices[i];
    const Vec2& b = s.vertices[(i + 1) % n];
    const Vec2 e = b - a;
    const Vec2 out = Vec2(e.y(), -e.x()).normalized() * r;  // outward for a CCW core
    const AreaMoments rect = polygonMoments({a, a + out, b + out, b});
    total.area += rect.area;
    total.second_moment += rect.second_moment;
    total.first_moment += rect.first_moment;
  }
  for (int i = 0; i < n; ++i) {
    const Vec2& v = s.vertices[i];
    const Vec2 e_in = v - s.vertices[(i + n - 1) % n];
    const Vec2 e_out = s.vertices[(i + 1) % n] - v;
    // Exterior angle between consecutive outward normals (pi at the ends of a segment).
    const double phi = std::atan2(cross(e_in, e_out), e_in.dot(e_out));
    const double ext = (n == 2) ? pi : phi;
    const double area = 0.5 * ext * r * r;
    const double i_vertex = ext * r * r * r * r / 4.0;  // about the vertex
    // Sector centroid lies on the bisector of the two outward normals.
    const Vec2 n_in = Vec2(e_in.y(), -e_in.x()).normalized();
    const Vec2 n_out = Vec2(e_out.y(), -e_out.x()).normalized();
    Vec2 bis = n_in + n_out;
    // At the end of a segment the normals are opposite; the sector then points along the core.
    bis = (bis.squaredNorm() > 1e-24) ? bis.normalized() : e_in.normalized();
    const double c_dist = 4.0 * r * std::sin(ext / 2) / (3.0 * ext);
    const Vec2 c = v + c_dist * bis;
    // Parallel axis theorem: I_origin = I_vertex - A |c - v|^2 + A |c|^2.
    total.area += area;
    total.second_moment += i_vertex - area * c_dist * c_dist + area * c.squaredNorm();
    total.first_moment += area * c;
  }
  return total;
}

Shape makeRod(double aspect_ratio, double width) {
  if (!(aspect_ratio >= 1.0) || !std::isfinite(aspect_ratio))
    throw std::invalid_argument("rod aspect ratio d must be finite and >= 1, got " +
                                std::to_string(aspect_ratio));
  if (!(width > 0.0) || !std::isfinite(width))
    throw std::invalid_argument("rod width must be finite and > 0, got " + std::to_string(width));
  Shape s;
  s.radius = width / 2;
  const double half = (aspect_ratio - 1.0) * width / 2;
  if (half == 0.0)
    s.vertices = {Vec2(0, 0)};
  else
    s.vertices = {Vec2(-half, 0), Vec2(half, 0)};
  return s;
}

Shape makeSpheropolygon(std::vector<Vec2> core, double radius) {
  if (core.size() < 3) throw std::invalid_argument("spheropolygon core needs >= 3 vertices");
  if (!(radius >= 0.0)) throw std::invalid_argument("spheropolygon radius must be >= 0");
  AreaMoments m = polygonMoments(core);
  if (m.area < 0) {
    std::reverse(core.begin(), core.end());
    m.area = -m.area;
  }
  const size_t n = core.size();
  for (size_t i = 0; i < n; ++i) {
    const Vec2 e1 = core[(i + 1) % n] - core[i];
    const Vec2 e2 = core[(i + 2) % n] - core[(i + 1) % n];
    if (cross(e1, e2) <= 0) throw std::invalid_argument("spheropolygon core is not strictly convex");
  }
  // Re-centre on the centroid of the swept shape (not the core's: they differ for asymmetric cores),
  // so that the body origin is the centre of mass.
  Shape s;
  s.vertices = std::move(core);
  s.radius = radius;
  const AreaMoments swept = areaMoments(s);
  const Vec2 c = swept.first_moment / swept.area;
  for (Vec2& v : s.vertices) v -= c;
  return s;
}

WallPlacement makeWall(const Vec2& a, const Vec2& b, double radius) {
  const Vec2 e = b - a;
  const double len = e.norm();
  if (!(len > 0.0)) throw std::invalid_argument("wall endpoints coincide");
  WallPlacement w;
  w.shape.radius = radius;
  w.shape.vertices = {Vec2(-len / 2, 0), Vec2(len / 2, 0)};
  w.centre = (a + b) / 2;
  w.angle = std::atan2(e.y(), e.x());
  return w;
}

}  // namespace rods
