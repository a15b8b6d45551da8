#pragma once
// One feature contact: geometry from the narrowphase, spring history, and the force it carries.
#include <cstdint>
#include <vector>

namespace rods {

// What a time step reads and writes of a contact: its geometry and its spring. The graph
// stepper's contact lists hold only this (72 bytes), its forces apart when they are kept.
struct ContactState {
  std::uint64_t key = 0;  // FeatureKey
  std::int32_t a = 0, b = 0;  // dense particle indices, id[a] < id[b]
  double nx = 0, ny = 0;  // unit normal pointing from b to a
  double px = 0, py = 0;  // contact point
  double delta = 0;       // overlap (negative: gap within the cohesion range)
  double xi_x = 0, xi_y = 0;  // tangential spring elongation (Cundall-Strack history)
};

// The force a contact's law gave in the last step: for output and for the parallel gather.
struct ContactForce {
  double fx = 0, fy = 0;  // force on a (b gets the opposite)
  double tau_a = 0, tau_b = 0;  // torques on a and b
};

struct Contact : ContactState, ContactForce {
  Contact() = default;
  Contact(const ContactState& s, const ContactForce& f) : ContactState(s), ContactForce(f) {}
};

// A state's feature contacts, sorted by key: they carry the tangential springs, so they are part
// of the state. The stepper that advances a World owns them (SerialStepper::contacts,
// GraphStepper::contacts); checkpoints and run files store them beside the World.
using ContactList = std::vector<Contact>;

}  // namespace rods
