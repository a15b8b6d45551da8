#pragma once
// The time step as one oneTBB flow graph over bands of cells (see band_layout.hpp), built once
// and re-run every step. Per band b:
//
//   predict/b -> [all predicts] -> bin/b -> broadphase/b -> narrowphase/b -> springs/b -> force/b
//     -> cohesion/b -> gather/b -> correct/b -> analysis/b
//
// (with one band, one thread, force/0 does the cohesion and the gather too: forceAndGather)
// with the cross-band edges the data needs: bin/b waits for every predict (a particle may have
// moved into b from anywhere), broadphase/b for bin/{b-1,b}, gather/b for the forces of bands
// {b, b+1} (a particle's contacts live in its band and the one above). springs/ exists only with
// friction, cohesion/ only with Bo > 0, analysis/ only when measured in-situ.
//
// Forces are written once per feature contact and summed per particle in contact-key order, so
// the result is bit-identical to the SerialStepper for any thread count and band layout.
#include <cstdint>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "band_layout.hpp"
#include "scene_features.hpp"
#include "serial_stepper.hpp"
#include "world.hpp"

namespace rods {

struct GraphOptions {
  int threads = 0;            // 0: all cores
  bool analysis = false;      // in-situ kinetic energy and contact counts per step
  double cell_size = 0.0;     // in sweep diameters; 0: 0.7 of the longest particle
  int bands_per_thread = 1;   // layout target (bands hold equal particle counts); results do
                              // not depend on it
  // Verlet skin in sweep diameters: candidate pairs are found with boxes grown by it and kept
  // until some vertex has moved half of it (0: found every step). Results do not depend on it.
  double skin = kDefaultSkin;
  static constexpr double kDefaultSkin = 0.05;
  // One band (one thread) then stores no contact force, except in the steps announced by
  // recordForcesOfNextStep(): after the others contacts() has NaN forces (its geometry and
  // springs are whole). Results do not depend on it.
  bool forces_on_request = false;
  // > 0: at most one band per this many mobile particles (and at least one band), so that a
  // small scene on several threads is not slowed by the bands' joins: the layout is redone as
  // the feed crosses a multiple. 0: bands_per_thread * threads bands whatever the count.
  // Results do not depend on it.
  int min_particles_per_band = 0;
  // The value `rods deposit` uses when the thread count is automatic (run.threads = 0): two
  // bands on two threads were measured slower than one below about 1100 rods (bench/README.md).
  static constexpr int kAutoParticlesPerBand = 700;
};

// Computed by the graph's analysis node (GraphOptions::analysis) from the step's state.
struct InSituAnalysis {
  double kinetic_energy = 0;      // translation and rotation
  double kinetic_rotational = 0;  // its rotational part
  std::uint64_t contacts = 0;     // feature contacts within range (gap <= d_c, or touching)
  std::uint64_t rod_pairs = 0;    // rod-rod pairs with at least one such contact
  std::uint64_t wall_pairs = 0;   // rod-wall pairs with at least one such contact
  // Mean number of neighbours (rods and walls) per rod in contact range.
  double coordination(int rods) const { return rods > 0 ? double(2 * rod_pairs + wall_pairs) / rods : 0.0; }
};

class GraphStepper {
 public:
  // `history`: the state's contacts (a checkpoint's), whose springs the first step carries on.
  GraphStepper(World& world, GraphOptions options = {}, ContactList history = {});
  ~GraphStepper();
  GraphStepper(const GraphStepper&) = delete;
  GraphStepper& operator=(const GraphStepper&) = delete;

  void step();
  void run(std::uint64_t steps) {
    for (std::uint64_t s = 0; s < steps; ++s) step();
  }
  // The state's contacts after the last step, sorted by key, as the serial stepper keeps them:
  // merged from the bands at the first call after a step (the bands own them while stepping).
  const ContactList& contacts() const;
  // The next step keeps its contact forces for contacts() (GraphOptions::forces_on_request).
  void recordForcesOfNextStep();
  // The last step kept its contact forces: contacts() has them.
  bool forcesKept() const;
  // Call after adding particles to the world between steps.
  void particlesChanged();

  const StepStats& lastStats() const { return stats_; }
  const InSituAnalysis& lastAnalysis() const { return analysis_; }
  // Names of the graph's nodes, "stage/band", in construction order.
  std::vector<std::string> nodeNames() const;
  int bandCount() const;
  // Heap bytes held by the particle arrays, the contacts and the stepper's buffers.
  std::size_t memoryBytes() const;
  // memoryBytes() by part ("particles", "contacts", ...), in a fixed order; they sum to it.
  std::vector<std::pair<std::string, std::size_t>> memoryParts() const;
  int threads() const { return threads_; }
  // How many steps found their candidate pairs (the others reused them), since construction.
  std::uint64_t pairFindings() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  StepStats stats_;
  InSituAnalysis analysis_;
  int threads_ = 1;
};

}  // namespace rods
