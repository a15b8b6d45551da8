#pragma once
// Settled dense beds for the benchmarks (bench/ and `rods bench`): a packed lattice settled 0.2 s
// at a coarse step by the graph stepper, then set back to the paper's step; cached on disk, since
// a 24000-rod bed takes a minute to settle.
#include <string>

#include "world.hpp"

namespace rods {

// The bed of `count` rods of aspect ratio d at Bond number bo (friction mu), loaded from
// cache_dir when there, else built and saved there (the folder is created). `built` (if given)
// says which.
World settledBed(int count, double d, double bo, const std::string& cache_dir, double mu = 0.5,
                 bool* built = nullptr);

// The cache file settledBed() uses for these parameters.
std::string settledBedFile(int count, double d, double bo, const std::string& cache_dir, double mu = 0.5);

}  // namespace rods
