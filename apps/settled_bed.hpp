#pragma once
// Settled dense beds for the benchmarks (bench/ and `rods bench`), cached on disk since a
// 24000-rod bed takes minutes to build:
// - Deposited (the default): a random pile (core/random_pile.hpp) of tilted rods, settled
//   2.5 s x sqrt(N / 1500) at a coarse step without cohesion, then 0.1 s at the paper's step with
//   it (Bo > 0): dense (area fraction about 0.78 at d = 5, Bo = 0), random orientations, bounding
//   boxes that overlap many neighbours, as a real deposit's do. Beds above 6000 rods are tiles of
//   equal beds of at most 6000 side by side (every other one mirrored, box 20 d per tile), relaxed
//   0.1 s at the paper's step. Cache version 2 (version 1 settled 2 s, too short at N = 6000).
// - Brick: makePackedBed's lattice of flat rods settled 0.2 s; thin boxes, few candidate pairs;
//   kept as a labelled extra case (the beds of the benchmarks before rods 0.7.0).
// Both end at the paper's step, with the clock at zero.
#include <string>

#include "world.hpp"

namespace rods {

enum class BedKind { Deposited, Brick };

const char* bedKindName(BedKind kind);  // "deposited" or "brick"
// Parses "deposited" or "brick"; throws std::invalid_argument naming the allowed values.
BedKind parseBedKind(const std::string& name);

// The bed of `count` rods of aspect ratio d at Bond number bo (friction mu), loaded from
// cache_dir when there, else built and saved there (the folder is created). `built` (if given)
// says which.
// The bed comes with its contacts and springs: start a stepper from both.
WorldState settledBed(int count, double d, double bo, const std::string& cache_dir, double mu = 0.5,
                      bool* built = nullptr, BedKind kind = BedKind::Deposited);

// `tiles` copies of the bed `tile` (rods of aspect ratio d in makeRandomPile's box, 20 d wide)
// side by side in a box `tiles` times wider, every other copy mirrored (x -> 20 d - x, angle and
// x velocity negated) so that the bed does not repeat with the tile's period. Contacts and
// springs are not copied: step the bed a little before timing it.
World tileSideBySide(const World& tile, double d, int tiles);

// The cache file settledBed() uses for these parameters.
std::string settledBedFile(int count, double d, double bo, const std::string& cache_dir, double mu = 0.5,
                           BedKind kind = BedKind::Deposited);

}  // namespace rods
