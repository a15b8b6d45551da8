#include "in_flight.hpp"

#include <algorithm>
#include <vector>

#include "contact_geometry.hpp"

namespace rods {

namespace {

// Union-find over particles; every wall shares the root 0, which stays a root.
struct Supports {
  std::vector<int> parent;
  Supports(const World& w, const ContactList& contacts) : parent(static_cast<std::size_t>(w.particles.size())) {
    const ParticleStore& p = w.particles;
    for (int i = 0; i < p.size(); ++i) parent[i] = i < p.first_mobile ? 0 : i;
    for (const Contact& c : contacts)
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

}  // namespace

int rodsInFlight(const World& w, const ContactList& contacts) {
  Supports s(w, contacts);
  return s.unsupported(w);
}

int rodsInFlightAtEnd(const World& w, const ContactList& contacts) {
  const ParticleStore& p = w.particles;
  Supports s(w, contacts);
  const double g = w.params.gravity.norm();
  const double slow = 2.0 * g * kRestingGap;  // the squared speed of a hop kRestingGap high
  // Join slow unsupported rods to what lies within the gap, until nothing more joins (a rod may
  // rest on another that rests by a gap itself). Only the few unsupported rods are scanned.
  for (bool joined = true; joined;) {
    joined = false;
    for (int i = p.first_mobile; i < p.size(); ++i) {
      if (s.root(i) == 0 || p.velocity(i, w.params.dt).squaredNorm() >= slow) continue;
      Vec2 a0, a1;
      coreSegment(w, i, a0, a1);
      const double ri = w.shapes[p.shape[i]].radius;
      for (int j = 0; j < p.size(); ++j) {
        if (j == i || s.root(j) == s.root(i)) continue;
        Vec2 b0, b1;
        coreSegment(w, j, b0, b1);
        if (coreDistance(a0, a1, b0, b1) - ri - w.shapes[p.shape[j]].radius <= kRestingGap) joined |= s.join(i, j);
      }
    }
  }
  return s.unsupported(w);
}

}  // namespace rods
