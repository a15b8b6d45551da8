#include "in_flight.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

#include "contact_geometry.hpp"

namespace rods {

namespace {

// Union-find over particles; every wall shares the root 0, which stays a root.
struct Supports {
  std::vector<int> parent;
  explicit Supports(const World& w) : parent(static_cast<std::size_t>(w.particles.size())) {
    const ParticleStore& p = w.particles;
    for (int i = 0; i < p.size(); ++i) parent[i] = i < p.first_mobile ? 0 : i;
    for (const Contact& c : w.contacts)
      if (c.delta >= -w.params.cohesion_range) join(c.a, c.b);  // touching, not merely detected
  }
  int root(int i) {
    while (parent[i] != i) i = parent[i] = parent[parent[i]];
    return i;
  }
  bool join(int a, int b) {
    a = root(a);
    b = root(b);
    if (a == b) return false;
    parent[std::max(a, b)] = std::min(a, b);
    return true;
  }
  int unsupported(const World& w) {
    const ParticleStore& p = w.particles;
    int n = 0;
    for (int i = p.first_mobile; i < p.size(); ++i) n += p.first_mobile == 0 || root(i) != 0;
    return n;
  }
};

// A particle's core as a segment: a rod's two end points, or its centre twice.
void coreOf(const World& w, int i, Vec2& q0, Vec2& q1) {
  const ParticleStore& p = w.particles;
  const Shape& s = w.shapes[p.shape[i]];
  const Vec2 c = p.position(i);
  if (s.vertexCount() != 2) {
    q0 = q1 = c;
    return;
  }
  const Vec2 u(std::cos(p.th[0][i]), std::sin(p.th[0][i]));
  q0 = c + s.vertices[0].x() * u + s.vertices[0].y() * Vec2(-u.y(), u.x());
  q1 = c + s.vertices[1].x() * u + s.vertices[1].y() * Vec2(-u.y(), u.x());
}

}  // namespace

int rodsInFlight(const World& w) {
  Supports s(w);
  return s.unsupported(w);
}

int rodsInFlightAtEnd(const World& w) {
  const ParticleStore& p = w.particles;
  Supports s(w);
  const double g = w.params.gravity.norm();
  const double slow = 2.0 * g * kRestingGap;  // the squared speed of a hop kRestingGap high
  // Join slow unsupported rods to what lies within the gap, until nothing more joins (a rod may
  // rest on another that rests by a gap itself). Only the few unsupported rods are scanned.
  for (bool joined = true; joined;) {
    joined = false;
    for (int i = p.first_mobile; i < p.size(); ++i) {
      if (s.root(i) == 0 || p.velocity(i, w.params.dt).squaredNorm() >= slow) continue;
      Vec2 a0, a1;
      coreOf(w, i, a0, a1);
      const double ri = w.shapes[p.shape[i]].radius;
      for (int j = 0; j < p.size(); ++j) {
        if (j == i || s.root(j) == s.root(i)) continue;
        Vec2 b0, b1;
        coreOf(w, j, b0, b1);
        if (coreDistance(a0, a1, b0, b1) - ri - w.shapes[p.shape[j]].radius <= kRestingGap) joined |= s.join(i, j);
      }
    }
  }
  return s.unsupported(w);
}

}  // namespace rods
