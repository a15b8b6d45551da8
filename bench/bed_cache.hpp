#pragma once
// Settled beds for the benchmarks: built once (packed lattice, settled 0.2 s at a coarse step
// with the graph stepper) and cached on disk, since a 24000-rod bed takes a minute to settle.
#include <cstdio>
#include <filesystem>
#include <string>

#include "graph_stepper.hpp"
#include "packed_bed.hpp"
#include "world_archive.hpp"

#ifndef RODS_BED_CACHE_DIR
#define RODS_BED_CACHE_DIR "."
#endif

namespace rods::bench {

inline World settledBed(int count, double d, double bo, double mu = 0.5) {
  const std::string dir = std::getenv("RODS_BED_CACHE") ? std::getenv("RODS_BED_CACHE") : RODS_BED_CACHE_DIR;
  char name[160];
  std::snprintf(name, sizeof name, "/bed_n%d_d%g_bo%g_mu%g_v1.bin", count, d, bo, mu);
  const std::string path = dir + name;
  if (std::filesystem::exists(path)) return loadWorldBinary(path);
  PackedBedSpec spec;
  spec.count = count;
  spec.aspect_ratio = d;
  spec.bond_number = bo;
  ModelParams p;
  p.mu = mu;
  World w = makePackedBed(spec, p);
  const double paper_dt = w.params.dt;
  changeTimeStep(w, 2e-5);
  {
    GraphStepper s(w);
    s.run(10000);  // 0.2 s: the weight compresses the contacts; the compression wave decays
    s.syncWorld();
  }
  changeTimeStep(w, paper_dt);
  w.step = 0;
  w.time = 0;
  std::filesystem::create_directories(dir);
  saveWorldBinary(w, path);
  return w;
}

}  // namespace rods::bench
