#include "energy.hpp"

#include <cmath>

namespace rods {

EnergyBudget energyBudget(const World& w, const ContactList& contacts) {
  EnergyBudget e;
  const ModelParams& p = w.params;
  const ParticleStore& ps = w.particles;
  e.kinetic = w.kineticEnergy();
  for (int i = ps.first_mobile; i < ps.size(); ++i) e.gravity -= ps.mass[i] * p.gravity.dot(ps.position(i));
  for (const Contact& c : contacts) {
    if (c.delta > 0.0) e.elastic += 0.4 * p.k_n * c.delta * c.delta * std::sqrt(c.delta);
    // Pairs detected beyond d_c hold no cohesive energy.
    if (p.hasCohesion() && c.delta >= -p.cohesion_range)
      e.cohesion -= p.cohesion_force * (c.delta + p.cohesion_range);
    if (p.hasFriction()) e.spring += 0.5 * p.k_t * (c.xi_x * c.xi_x + c.xi_y * c.xi_y);
  }
  return e;
}

}  // namespace rods
