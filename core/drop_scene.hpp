#pragma once
// The small default scene: rods of one aspect ratio on a loose lattice above the floor of the
// paper's box (width 20 d), random orientations and small random velocities, dropped under gravity.
#include <cstdint>

#include "world.hpp"

namespace rods {

struct DropSceneSpec {
  int count = 300;
  double aspect_ratio = 5.0;
  double bond_number = 0.0;  // Bo = F_c / (m g), m the mean particle mass
  double box_width = 0.0;    // 0: 20 d
  double spacing = 1.1;      // lattice spacing in rod lengths
  double speed = 0.5;        // maximum initial speed (random direction)
  std::uint64_t seed = 1;
};

// Builds the world; params (except cohesion_force, which follows from Bo) are taken as given.
World makeDropScene(const DropSceneSpec& spec, const ModelParams& params = {});

}  // namespace rods
