#include "contact_network.hpp"

#include <algorithm>
#include <cmath>

#include "core_geometry.hpp"

namespace rods {
namespace {

// Where the line at particle i ends: its centre, or for a wall the nearest point of its core.
Vec2 lineEnd(const World& w, int i, const Vec2& contact_point) {
  const ParticleStore& p = w.particles;
  if (!p.isFixed(i) || w.shapes[p.shape[i]].vertexCount() != 2) return p.position(i);
  std::vector<Vec2> core;
  worldVertices(w, i, core);
  const Vec2 a = core[0], e = core[1] - core[0];
  const double len2 = e.squaredNorm();
  const double t = len2 > 0 ? std::clamp((contact_point - a).dot(e) / len2, 0.0, 1.0) : 0.0;
  return a + t * e;
}

}  // namespace

ContactNetwork contactNetwork(const World& w, const ContactList& contacts) {
  ContactNetwork net;
  const std::size_t m = contacts.size();
  net.points.reserve(6 * m);
  net.normal_force.reserve(m);
  net.tangential_force.reserve(m);
  net.cohesive.reserve(m);
  for (const Contact& c : contacts) {
    const Vec2 point(c.px, c.py), n(c.nx, c.ny), f(c.fx, c.fy);
    for (const Vec2& q : {lineEnd(w, c.a, point), point, lineEnd(w, c.b, point)}) {
      net.points.push_back(q.x());
      net.points.push_back(q.y());
    }
    const double fn = f.dot(n);
    net.normal_force.push_back(std::abs(fn));
    net.tangential_force.push_back(f.dot(perp(n)));
    net.cohesive.push_back(fn < 0 ? 1 : 0);
  }
  return net;
}

}  // namespace rods
