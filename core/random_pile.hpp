#pragma once
// A dense pile of randomly oriented rods, built in seconds for benchmarks: each rod is tried at
// `tries` random angles and offsets (within half a rod length) around one random spot, lowered
// from above the local surface until it touches the floor or another rod, and placed where it
// comes to rest lowest (a greedy sequential deposition that fills the spot's holes).
// Unlike makePackedBed's brick lattice, its tilted rods have bounding boxes that overlap many
// neighbours, as a real deposit's do; it still needs a short settling under gravity.
#include <cstdint>

#include "world.hpp"

namespace rods {

struct RandomPileSpec {
  int count = 1000;
  double aspect_ratio = 5.0;
  double bond_number = 0.0;
  double box_width = 0.0;  // 0: 20 d
  int tries = 8;           // candidate drops per rod; more gives a denser, flatter pile
  std::uint64_t seed = 1;
};

World makeRandomPile(const RandomPileSpec& spec, const ModelParams& params = {});

}  // namespace rods
