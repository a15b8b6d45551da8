#pragma once
// One feature contact: geometry from the narrowphase, spring history, and the force it carries.
#include <cstdint>
#include <vector>

namespace rods {

struct Contact {
  std::uint64_t key = 0;  // FeatureKey
  std::int32_t a = 0, b = 0;  // dense particle indices, id[a] < id[b]
  double nx = 0, ny = 0;  // unit normal pointing from b to a
  double px = 0, py = 0;  // contact point
  double delta = 0;       // overlap (negative: gap within the cohesion range)
  double xi_x = 0, xi_y = 0;  // tangential spring elongation (Cundall-Strack history)
  double fx = 0, fy = 0;  // force on a (b gets the opposite)
  double tau_a = 0, tau_b = 0;  // torques on a and b
};

// A state's feature contacts, sorted by key: they carry the tangential springs, so they are part
// of the state. The stepper that advances a World owns them (SerialStepper::contacts,
// GraphStepper::contacts); checkpoints and run files store them beside the World.
using ContactList = std::vector<Contact>;

}  // namespace rods
