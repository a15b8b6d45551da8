#pragma once
// A contact law composed at compile time from a normal, a tangential and a cohesive part.
// Disabled parts (NoFriction, NoCohesion) cost nothing: their branches are removed by if constexpr.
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

template <class Tangential, class Cohesion>
struct ContactLaw {
  HertzNormal normal;
  Tangential tangential;
  Cohesion cohesion;

  static constexpr bool kFriction = Tangential::enabled;
  static constexpr bool kCohesion = Cohesion::enabled;

  // Fills c.fx, c.fy, c.tau_a, c.tau_b (and updates the spring) from the contact geometry.
  void apply(Contact& c, const BodyMotion& a, const BodyMotion& b, double m_eff, double dt) const {
    const Vec2 n(c.nx, c.ny);
    const Vec2 p(c.px, c.py);
    const Vec2 ra = p - a.centre, rb = p - b.centre;
    const Vec2 v_rel = a.velocity + crossZ(a.omega, ra) - b.velocity - crossZ(b.omega, rb);
    const double v_n = v_rel.dot(n);
    const double f_el = normal.elastic(c.delta);
    double f_n = normal.repulsive(c.delta, f_el, m_eff, -v_n);
    if constexpr (kCohesion) f_n -= cohesion.attraction();
    Vec2 f = f_n * n;
    if constexpr (kFriction) {
      Vec2 xi(c.xi_x, c.xi_y);
      f += tangential.force(xi, n, v_rel - v_n * n, f_el, m_eff, dt);
      c.xi_x = xi.x();
      c.xi_y = xi.y();
    }
    c.fx = f.x();
    c.fy = f.y();
    c.tau_a = cross(ra, f);
    c.tau_b = -cross(rb, f);
  }
};

template <class Tangential, class Cohesion>
ContactLaw<Tangential, Cohesion> makeLaw(const ModelParams& p) {
  ContactLaw<Tangential, Cohesion> law{};
  law.normal = HertzNormal{p.k_n, p.gamma_n};
  if constexpr (Tangential::enabled) law.tangential = Tangential{p.k_t, p.gamma_t, p.mu};
  if constexpr (Cohesion::enabled) law.cohesion = Cohesion{p.cohesion_force};
  return law;
}

}  // namespace rods::laws
