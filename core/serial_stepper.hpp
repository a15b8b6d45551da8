#pragma once
// The serial reference stepper: predict, geometry, broadphase, narrowphase, springs, forces,
// gather, correct. The contact law and integrator are chosen once, at construction, from the
// scene (friction or not, cohesion or not); the per-contact code has no runtime switches.
#include <cstdint>
#include <vector>

#include "broadphase.hpp"
#include "step_kernels.hpp"
#include "world.hpp"

namespace rods {

struct StepperOptions {
  // Broadphase cell edge in sweep diameters; 0: 0.7 of the longest particle.
  double cell_size = 0.0;
};

struct StepStats {
  std::uint64_t candidate_pairs = 0;
  std::uint64_t contacts = 0;
  std::uint64_t core_crossings = 0;
  double max_overlap = 0.0;
};

class SerialStepper {
 public:
  // `history`: the state's contacts (a checkpoint's), whose springs the first step carries on.
  explicit SerialStepper(World& world, StepperOptions options = {}, ContactList history = {});
  void step();
  void run(std::uint64_t steps) {
    for (std::uint64_t s = 0; s < steps; ++s) step();
  }
  const StepStats& lastStats() const { return stats_; }
  // The state's contacts after the last step, sorted by key (this stepper owns them).
  const ContactList& contacts() const { return contacts_; }
  // Call after adding particles to the world between steps.
  void particlesChanged();

 private:
  template <class Integrator, class Law, bool kCohesion>
  void stepWith(const Integrator& integrator, const Law& law);
  template <class Integrator>
  void stepWithIntegrator(const Integrator& integrator);

  World& w_;
  double cell_size_ = 1.0;
  WorldGeometry geometry_;
  std::vector<Aabb> boxes_;  // every particle's, for the broadphase
  CellBroadphase broadphase_;
  std::vector<std::uint64_t> pairs_;
  ContactList contacts_;
  ContactList next_contacts_;
  StepStats stats_;
  int laid_out_for_ = -1;
};

}  // namespace rods
