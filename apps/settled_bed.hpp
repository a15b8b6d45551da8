#pragma once
// Settled dense beds for the benchmarks (bench/ and `rods bench`), cached on disk since a
// 24000-rod bed takes minutes to build:
// - Deposited (the default): a random pile (core/random_pile.hpp) of tilted rods, settled 2 s at
//   a coarse step without cohesion, then 0.1 s at the paper's step with it (Bo > 0): dense (area
//   fraction about 0.78 at d = 5, Bo = 0), random orientations, bounding boxes that overlap many
//   neighbours, as a real deposit's do.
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
World settledBed(int count, double d, double bo, const std::string& cache_dir, double mu = 0.5,
                 bool* built = nullptr, BedKind kind = BedKind::Deposited);

// The cache file settledBed() uses for these parameters.
std::string settledBedFile(int count, double d, double bo, const std::string& cache_dir, double mu = 0.5,
                           BedKind kind = BedKind::Deposited);

}  // namespace rods
