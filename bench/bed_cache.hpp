#pragma once
// The benchmarks' settled beds (apps/settled_bed.hpp), cached in the build tree unless
// RODS_BED_CACHE names another folder.
#include <cstdlib>
#include <string>

#include "settled_bed.hpp"

#ifndef RODS_BED_CACHE_DIR
#define RODS_BED_CACHE_DIR "."
#endif

namespace rods::bench {

inline WorldState settledBed(int count, double d, double bo, double mu = 0.5, BedKind kind = BedKind::Deposited) {
  const char* env = std::getenv("RODS_BED_CACHE");
  return rods::settledBed(count, d, bo, env ? std::string(env) : std::string(RODS_BED_CACHE_DIR), mu, nullptr, kind);
}

}  // namespace rods::bench
