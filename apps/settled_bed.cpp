#include "settled_bed.hpp"

#include <cstdio>
#include <filesystem>
#include <stdexcept>

#include "graph_stepper.hpp"
#include "packed_bed.hpp"
#include "random_pile.hpp"
#include "world_archive.hpp"

namespace rods {

const char* bedKindName(BedKind kind) { return kind == BedKind::Brick ? "brick" : "deposited"; }

BedKind parseBedKind(const std::string& name) {
  if (name == "deposited") return BedKind::Deposited;
  if (name == "brick") return BedKind::Brick;
  throw std::invalid_argument("bed kind '" + name + "' is not known; allowed: deposited, brick");
}

std::string settledBedFile(int count, double d, double bo, const std::string& cache_dir, double mu, BedKind kind) {
  char name[160];
  // The brick beds keep their old names, so caches made before the deposited beds stay valid.
  std::snprintf(name, sizeof name, kind == BedKind::Brick ? "/bed_n%d_d%g_bo%g_mu%g_v1.bin" : "/pile_n%d_d%g_bo%g_mu%g_v1.bin",
                count, d, bo, mu);
  return cache_dir + name;
}

namespace {

constexpr double kCoarseDt = 2e-5;

// Steps the bed `seconds` at step `dt`, then sets the paper's step back and the clock to zero.
void settle(World& w, double seconds, double dt) {
  const double paper_dt = w.params.dt;
  changeTimeStep(w, dt);
  {
    GraphStepper s(w);
    s.run(static_cast<std::uint64_t>(seconds / dt + 0.5));
    s.syncWorld();
  }
  changeTimeStep(w, paper_dt);
  w.step = 0;
  w.time = 0;
}

}  // namespace

World settledBed(int count, double d, double bo, const std::string& cache_dir, double mu, bool* built, BedKind kind) {
  const std::string path = settledBedFile(count, d, bo, cache_dir, mu, kind);
  if (built) *built = false;
  if (std::filesystem::exists(path)) return loadWorldBinary(path);
  ModelParams p;
  p.mu = mu;
  World w;
  if (kind == BedKind::Brick) {
    PackedBedSpec spec;
    spec.count = count;
    spec.aspect_ratio = d;
    spec.bond_number = bo;
    w = makePackedBed(spec, p);
    settle(w, 0.2, kCoarseDt);  // the weight compresses the contacts; the compression wave decays
  } else {
    RandomPileSpec spec;
    spec.count = count;
    spec.aspect_ratio = d;
    spec.bond_number = bo;
    spec.tries = 512;  // area fraction 0.72 as built at d = 5, 0.78 after settling
    w = makeRandomPile(spec, p);
    // Each rod rests on one point as built: the pile topples into place over about 1.5 s, with
    // rods falling at up to about 10 w/s. The coarse step resolves cohesion's switch-on only for
    // gap speeds up to 2 d_c / dt = 10 w/s (docs/model.md), so the pile settles without it; the
    // cohesion is then switched on for 0.1 s at the paper's step.
    const double cohesion = w.params.cohesion_force;
    w.params.cohesion_force = 0.0;
    settle(w, 2.0, kCoarseDt);
    if (cohesion > 0.0) {
      w.params.cohesion_force = cohesion;
      settle(w, 0.1, w.params.dt);
    }
  }
  std::filesystem::create_directories(cache_dir);
  saveWorldBinary(w, path);
  if (built) *built = true;
  return w;
}

}  // namespace rods
