#pragma once
// The mechanical energy of a world, term by term: what the contact model stores and what the
// dashpots and the Coulomb cap take out. With the dashpots off and no sliding, the total is
// conserved up to integration error; the tests use this to show that no force law creates energy.
#include "world.hpp"

namespace rods {

struct EnergyBudget {
  double kinetic = 0;   // translation and rotation of the mobile particles
  double gravity = 0;   // -m g . x, zero at the origin
  double elastic = 0;   // Hertz: 2/5 k_N delta^{5/2} per overlapping feature contact
  double cohesion = 0;  // -F_c (delta + d_c) per feature contact in range: zero at the range's edge
  double spring = 0;    // Cundall-Strack: 1/2 k_T |xi|^2
  double total() const { return kinetic + gravity + elastic + cohesion + spring; }
};

// `contacts`: the state's (the stepper's contacts()).
EnergyBudget energyBudget(const World& w, const ContactList& contacts);

}  // namespace rods
