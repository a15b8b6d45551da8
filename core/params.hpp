#pragma once
// Physical parameters of the contact model (model.md, "Units and defaults").
#include "vec2.hpp"

namespace rods {

struct ModelParams {
  Vec2 gravity{0.0, -10.0};  // acceleration vector; |g| = 10
  double k_n = 1e3;          // Hertz normal stiffness: F_el = k_n delta^{3/2}
  double k_t = 1e2;          // tangential spring (linear), 0.1 k_n
  double gamma_n = 3e2;      // normal damping rate (1/s), multiplies m_eff
  double gamma_t = 1e2;      // tangential damping rate (1/s)
  double mu = 0.5;           // Coulomb friction coefficient; 0 switches friction off
  double cohesion_force = 0; // F_c per feature contact; 0 switches cohesion off
  double cohesion_range = 1e-4;  // d_c: attraction acts while the gap is <= d_c
  double density = 1e-6;     // areal density rho
  double dt = 5e-6;          // time step

  bool hasFriction() const { return mu > 0.0; }
  bool hasCohesion() const { return cohesion_force > 0.0; }
  // Gap within which a feature pair is in range of a force: d_c with cohesion, touching otherwise.
  double contactRange() const { return hasCohesion() ? cohesion_range : 0.0; }
  // Gap within which the narrowphase keeps a feature pair: twice d_c with cohesion, so that the
  // attraction's switch-on can be resolved inside the step (constant_cohesion.hpp) for gap
  // speeds up to 2 d_c / dt (40 w/s at the defaults).
  double detectionRange() const { return hasCohesion() ? 2.0 * cohesion_range : 0.0; }
};

}  // namespace rods
