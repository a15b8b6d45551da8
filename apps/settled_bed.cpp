#include "settled_bed.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <utility>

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
  std::snprintf(name, sizeof name, kind == BedKind::Brick ? "/bed_n%d_d%g_bo%g_mu%g_v1.bin" : "/pile_n%d_d%g_bo%g_mu%g_v2.bin",
                count, d, bo, mu);
  return cache_dir + name;
}

namespace {

constexpr double kCoarseDt = 2e-5;

// Steps the bed `seconds` at step `dt`, then sets the paper's step back and the clock to zero.
void settle(WorldState& bed, double seconds, double dt) {
  World& w = bed.world;
  const double paper_dt = w.params.dt;
  changeTimeStep(w, dt);
  {
    GraphStepper s(w, {}, std::move(bed.contacts));
    s.run(static_cast<std::uint64_t>(seconds / dt + 0.5));
    bed.contacts = s.contacts();
  }
  changeTimeStep(w, paper_dt);
  w.step = 0;
  w.time = 0;
}

// A 6000-rod pile settled 6 s at the coarse step held 0.78, 1.66, 2.28 and 2.28 feature contacts
// per rod at 1.5, 3, 4.5 and 6 s: it settles in about the time a rod takes to fall through it,
// which grows as the root of its height (its rod count, in the paper's fixed box width). 2.5 s
// at 1500 rods, 5 s at 6000.
double depositedSettleSeconds(int count) { return 2.5 * std::sqrt(count / 1500.0); }

// Beds above this many rods are tiles of a bed of this many rods, side by side: settling a
// 24000-rod pile directly would take about 40 minutes on one core.
constexpr int kLargestDirectPile = 6000;

WorldState depositedPile(int count, double d, double bo, const ModelParams& p) {
  RandomPileSpec spec;
  spec.count = count;
  spec.aspect_ratio = d;
  spec.bond_number = bo;
  spec.tries = 512;  // area fraction 0.72 as built at d = 5, 0.78 after settling
  WorldState bed{makeRandomPile(spec, p), {}};
  World& w = bed.world;
  // Each rod rests on one point as built: the pile topples into place, with rods falling at up
  // to about 10 w/s. The coarse step resolves cohesion's switch-on only for gap speeds up to
  // 2 d_c / dt = 10 w/s (docs/model.md), so the pile settles without it; the cohesion is then
  // switched on for 0.1 s at the paper's step.
  const double cohesion = w.params.cohesion_force;
  w.params.cohesion_force = 0.0;
  settle(bed, depositedSettleSeconds(count), kCoarseDt);
  if (cohesion > 0.0) {
    w.params.cohesion_force = cohesion;
    settle(bed, 0.1, w.params.dt);
  }
  return bed;
}

}  // namespace

World tileSideBySide(const World& tile, double d, int tiles) {
  if (tiles < 1) throw std::invalid_argument("tiles must be >= 1, got " + std::to_string(tiles));
  if (tile.particles.mobileCount() < 1) throw std::invalid_argument("the tile holds no rods");
  const double width = 20.0 * d;  // makeRandomPile's box
  World w;
  w.params = tile.params;
  w.integrator = tile.integrator;
  w.gear_c0 = tile.gear_c0;
  const ParticleStore& p = tile.particles;
  double top = 0.0;
  for (int i = p.first_mobile; i < p.size(); ++i) top = std::max(top, p.y[0][i]);
  addBox(w, tiles * width, top + 10.0 * d);
  const std::uint32_t rod = w.addShape(tile.shapes[p.shape[p.first_mobile]]);
  const double dt = tile.params.dt;
  for (int t = 0; t < tiles; ++t) {
    const bool mirror = t % 2 == 1;
    for (int i = p.first_mobile; i < p.size(); ++i) {
      const double x = mirror ? width - p.x[0][i] : p.x[0][i];
      const Vec2 v = p.velocity(i, dt);
      const double sign = mirror ? -1.0 : 1.0;  // a mirror flips x velocity, angle and spin
      w.addParticle(rod, Vec2(t * width + x, p.y[0][i]), sign * p.th[0][i], Vec2(sign * v.x(), v.y()),
                    sign * p.angularVelocity(i, dt));
    }
  }
  return w;
}

WorldState settledBed(int count, double d, double bo, const std::string& cache_dir, double mu, bool* built,
                      BedKind kind) {
  const std::string path = settledBedFile(count, d, bo, cache_dir, mu, kind);
  if (built) *built = false;
  if (std::filesystem::exists(path)) return loadWorldBinary(path);
  ModelParams p;
  p.mu = mu;
  WorldState bed;
  if (kind == BedKind::Brick) {
    PackedBedSpec spec;
    spec.count = count;
    spec.aspect_ratio = d;
    spec.bond_number = bo;
    bed.world = makePackedBed(spec, p);
    settle(bed, 0.2, kCoarseDt);  // the weight compresses the contacts; the compression wave decays
  } else {
    const int tiles = (count + kLargestDirectPile - 1) / kLargestDirectPile;
    if (tiles > 1 && count % tiles == 0) {
      const WorldState tile = settledBed(count / tiles, d, bo, cache_dir, mu, nullptr, kind);
      bed.world = tileSideBySide(tile.world, d, tiles);
      settle(bed, 0.1, bed.world.params.dt);  // closes the seams (one wall thickness wide), builds the new springs
    } else {
      bed = depositedPile(count, d, bo, p);
    }
  }
  std::filesystem::create_directories(cache_dir);
  saveWorldBinary(bed, path);
  if (built) *built = true;
  return bed;
}

}  // namespace rods
