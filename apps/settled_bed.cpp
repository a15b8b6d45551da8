#include "settled_bed.hpp"

#include <cstdio>
#include <filesystem>

#include "graph_stepper.hpp"
#include "packed_bed.hpp"
#include "world_archive.hpp"

namespace rods {

std::string settledBedFile(int count, double d, double bo, const std::string& cache_dir, double mu) {
  char name[160];
  std::snprintf(name, sizeof name, "/bed_n%d_d%g_bo%g_mu%g_v1.bin", count, d, bo, mu);
  return cache_dir + name;
}

World settledBed(int count, double d, double bo, const std::string& cache_dir, double mu, bool* built) {
  const std::string path = settledBedFile(count, d, bo, cache_dir, mu);
  if (built) *built = false;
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
  std::filesystem::create_directories(cache_dir);
  saveWorldBinary(w, path);
  if (built) *built = true;
  return w;
}

}  // namespace rods
