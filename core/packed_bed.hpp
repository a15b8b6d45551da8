#pragma once
// A dense bed for benchmarks and determinism tests: rods of one aspect ratio in a brick lattice of
// horizontal rows (random row offsets; optional random tilts), each lowered until it touches what
// is below, in the paper's box. Settling it takes a few tenths of a second, not a deposition.
#include <cstdint>

#include "world.hpp"

namespace rods {

struct PackedBedSpec {
  int count = 3000;
  double aspect_ratio = 5.0;
  double bond_number = 0.0;
  double box_width = 0.0;     // 0: 20 d
  double tilt = 0.0;          // maximum random tilt in radians (tilted lattices collapse)
  double gap = 0.0;           // vertical gap between rows, in widths
  std::uint64_t seed = 1;
};

World makePackedBed(const PackedBedSpec& spec, const ModelParams& params = {});

// Changes the time step, rescaling the Gear columns (r_k scales with dt^k) so the motion is kept.
void changeTimeStep(World& w, double new_dt);

}  // namespace rods
