#pragma once
// The contact law composed at compile time: Hertz normal repulsion with damping plus a tangential
// part (CundallStrack or NoFriction, whose branch is removed by if constexpr). Cohesion is its own
// kernel (applyCohesion, the serial stepper's pass), run only when the scene has it; the step
// graph adds it in the law's lanes (evaluateForces<true>, laws::applyToFourContacts).
#include "../contact.hpp"
#include "../params.hpp"
#include "../vec2.hpp"
#include "constant_cohesion.hpp"
#include "cundall_strack.hpp"
#include "hertz_normal.hpp"

namespace rods::laws {

// Kinematics of the two bodies at the contact.
struct BodyMotion {
  Vec2 centre;
  Vec2 velocity;
  double omega;
};

template <class Tangential>
struct ContactLaw {
  HertzNormal normal;
  Tangential tangential;

  static constexpr bool kFriction = Tangential::enabled;

  // Sets `out` (force and torques) and updates c's spring from the contact geometry. A Contact
  // passes itself as both.
  void apply(ContactState& c, ContactForce& out, const BodyMotion& a, const BodyMotion& b, double m_eff,
             double dt) const {
    const Vec2 n(c.nx, c.ny);
    const Vec2 p(c.px, c.py);
    const Vec2 ra = p - a.centre, rb = p - b.centre;
    const Vec2 v_rel = a.velocity + crossZ(a.omega, ra) - b.velocity - crossZ(b.omega, rb);
    const double v_n = v_rel.dot(n);
    const double f_el = normal.elastic(c.delta);
    Vec2 f = normal.repulsive(c.delta, f_el, m_eff, -v_n) * n;
    if constexpr (kFriction) {
      Vec2 xi(c.xi_x, c.xi_y);
      f += tangential.force(xi, n, v_rel - v_n * n, f_el, m_eff, dt);
      c.xi_x = xi.x();
      c.xi_y = xi.y();
    }
    out.fx = f.x();
    out.fy = f.y();
    out.tau_a = cross(ra, f);
    out.tau_b = -cross(rb, f);
  }
  void apply(Contact& c, const BodyMotion& a, const BodyMotion& b, double m_eff, double dt) const {
    apply(c, c, a, b, m_eff, dt);
  }
};

template <class Tangential>
ContactLaw<Tangential> makeLaw(const ModelParams& p) {
  ContactLaw<Tangential> law{};
  law.normal = HertzNormal{p.k_n, p.gamma_n};
  if constexpr (Tangential::enabled) law.tangential = Tangential{p.k_t, p.gamma_t, p.mu};
  return law;
}

// Adds the constant attraction -F_c phi n (on a; +F_c phi n on b) and its torques to `out`, which
// already holds the contact's repulsive and tangential force (phi: constant_cohesion.hpp).
inline void addCohesion(const ContactState& c, ContactForce& out, const ConstantCohesion& law,
                        const BodyMotion& a, const BodyMotion& b) {
  const Vec2 n(c.nx, c.ny);
  const Vec2 p(c.px, c.py);
  const Vec2 ra = p - a.centre, rb = p - b.centre;
  const Vec2 v_rel = a.velocity + crossZ(a.omega, ra) - b.velocity - crossZ(b.omega, rb);
  const Vec2 f = -law.attraction(-c.delta, v_rel.dot(n)) * n;
  out.fx += f.x();
  out.fy += f.y();
  out.tau_a += cross(ra, f);
  out.tau_b -= cross(rb, f);
}
inline void addCohesion(Contact& c, const ConstantCohesion& law, const BodyMotion& a, const BodyMotion& b) {
  addCohesion(c, c, law, a, b);
}

}  // namespace rods::laws
