#pragma once
// The contact network as a viewer draws it: each feature contact a 3-node polyline from the
// centre of a to the contact point to the centre of b, so that a line of width ~ force shows
// the force chains. A wall has no useful centre (the floor's is far from most of its contacts):
// there the line ends at the point of the wall's core nearest to the contact point.
#include <cstdint>
#include <vector>

#include "world.hpp"

namespace rods {

struct ContactNetwork {
  std::vector<double> points;            // 3m x 2: centre of a, contact point, centre of b
  std::vector<double> normal_force;      // m: |F . n| (F on a, n from b to a)
  std::vector<double> tangential_force;  // m: F . t, t = n turned by +90 degrees
  std::vector<std::uint8_t> cohesive;    // m: 1 where the normal force pulls (F . n < 0)
};

// One row per entry of `contacts` (the state's), in the same order (the rows of /final/contacts).
ContactNetwork contactNetwork(const World& w, const ContactList& contacts);

}  // namespace rods
