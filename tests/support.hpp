#pragma once
// Small helpers shared by the physics tests: build tiny worlds by hand and measure them.
#include <cmath>
#include <numbers>

#include "serial_stepper.hpp"
#include "shape.hpp"
#include "world.hpp"

namespace rods::test {

inline constexpr double kPi = std::numbers::pi;

// Model defaults with gravity, friction, damping and cohesion switched off unless asked for.
inline ModelParams bareParams() {
  ModelParams p;
  p.gravity = Vec2(0, 0);
  p.mu = 0.0;
  p.gamma_n = 0.0;
  p.gamma_t = 0.0;
  p.cohesion_force = 0.0;
  return p;
}

// A particle's core as a segment (a rod's two end points).
struct Core {
  Vec2 p0, p1;
};
inline Core coreOf(const World& w, int i) {
  Core c;
  coreSegment(w, i, c.p0, c.p1);
  return c;
}

inline double rodMass(const World& w, double d) { return w.params.density * areaMoments(makeRod(d)).area; }

// Hertz head-on references (model.md).
inline double hertzDeltaMax(double m_eff, double v, double k_n) {
  return std::pow(5.0 * m_eff * v * v / (4.0 * k_n), 0.4);
}
inline double hertzContactTime(double m_eff, double v, double k_n) {
  return 2.94328 * hertzDeltaMax(m_eff, v, k_n) / v;
}

// Largest overlap among the contacts (0 if none).
inline double maxOverlap(const ContactList& contacts) {
  double m = 0;
  for (const Contact& c : contacts) m = std::max(m, c.delta);
  return m;
}

}  // namespace rods::test
