#pragma once
// The serial reference stepper as the protocols' stepper, for tests that link core only (it keeps
// world.contacts current itself, so there is nothing to sync).
#include "loop_stepper.hpp"
#include "serial_stepper.hpp"

namespace rods::test {

class SerialLoopStepper final : public LoopStepper {
 public:
  explicit SerialLoopStepper(World& w) : stepper_(w) {}
  void step() override { stepper_.step(); }
  void particlesChanged() override { stepper_.particlesChanged(); }
  void syncWorld() override {}
  const StepStats& lastStats() const override { return stepper_.lastStats(); }

 private:
  SerialStepper stepper_;
};

}  // namespace rods::test
