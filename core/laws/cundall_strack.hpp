#pragma once
// Cundall-Strack tangential spring with dashpot and Coulomb cap on the elastic repulsion.
#include <cmath>

#include "../vec2.hpp"

namespace rods::laws {

struct CundallStrack {
  static constexpr bool enabled = true;
  double k_t;
  double gamma_t;
  double mu;

  // Updates the spring xi (Euler, kept in the tangent plane) and returns the tangential force on a.
  // n: unit normal, v_t: tangential relative velocity of a with respect to b, f_elastic: k_n
  // delta^{3/2}. Without overlap there is no friction and the spring is forgotten.
  Vec2 force(Vec2& xi, const Vec2& n, const Vec2& v_t, double f_elastic, double m_eff,
             double dt) const {
    if (f_elastic <= 0.0) {
      xi.setZero();
      return Vec2(0, 0);
    }
    // Rotate the old spring into the current tangent plane, keeping its length.
    const double len = xi.norm();
    Vec2 s = xi - xi.dot(n) * n;
    const double slen = s.norm();
    if (slen > 0.0) s *= len / slen;
    s += v_t * dt;
    Vec2 f = -k_t * s - gamma_t * m_eff * v_t;
    const double cap = mu * f_elastic;
    const double f2 = f.squaredNorm();
    if (f2 > cap * cap) {
      f *= cap / std::sqrt(f2);
      const double s_len = s.norm();
      if (s_len * k_t > cap) s *= (cap / k_t) / s_len;
    }
    xi = s;
    return f;
  }
};

// The scene is frictionless: no spring, no history, no work.
struct NoFriction {
  static constexpr bool enabled = false;
};

}  // namespace rods::laws
