#include "core_geometry.hpp"

#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

namespace rods {

double wrappedOrientation(double theta) {
  double t = std::fmod(theta, std::numbers::pi);
  if (t < 0) t += std::numbers::pi;
  return t < std::numbers::pi ? t : 0.0;  // fmod's rounding, or a NaN angle
}

void worldVertices(const World& w, int i, std::vector<Vec2>& out) {
  const ParticleStore& p = w.particles;
  const Shape& s = w.shapes[p.shape[i]];
  const double c = std::cos(p.angle(i)), sn = std::sin(p.angle(i));
  const Vec2 pos = p.position(i);
  out.clear();
  for (const Vec2& v : s.vertices)
    out.emplace_back(pos.x() + c * v.x() - sn * v.y(), pos.y() + sn * v.x() + c * v.y());
}

CoreGeometry coreGeometry(const World& w, int first, int last) {
  const ParticleStore& p = w.particles;
  if (first < 0 || last > p.size() || first > last)
    throw std::out_of_range("coreGeometry: particles [" + std::to_string(first) + ", " + std::to_string(last) +
                            ") outside [0, " + std::to_string(p.size()) + ")");
  CoreGeometry g;
  std::vector<Vec2> verts;
  for (int i = first; i < last; ++i) {
    worldVertices(w, i, verts);
    const auto node = static_cast<std::uint32_t>(g.radius.size());
    for (const Vec2& v : verts) {
      g.points.push_back(v.x());
      g.points.push_back(v.y());
      g.radius.push_back(w.shapes[p.shape[i]].radius);
    }
    g.orientation.push_back(wrappedOrientation(p.angle(i)));
    const auto n = static_cast<std::uint32_t>(verts.size());
    g.cells.push_back(n == 1 ? kXdmfPolyvertex : n == 2 ? kXdmfPolyline : kXdmfPolygon);
    g.cells.push_back(n);
    for (std::uint32_t k = 0; k < n; ++k) g.cells.push_back(node + k);
  }
  return g;
}

}  // namespace rods
