#pragma once
// The serial reference stepper as the protocols' stepper, for tests that link core only.
#include "loop_stepper.hpp"
#include "serial_stepper.hpp"

#include <utility>

namespace rods::test {

class SerialLoopStepper final : public LoopStepper {
 public:
  explicit SerialLoopStepper(World& w, ContactList history = {}) : stepper_(w, {}, std::move(history)) {}
  void step() override { stepper_.step(); }
  void particlesChanged() override { stepper_.particlesChanged(); }
  const ContactList& contacts() const override { return stepper_.contacts(); }
  const StepStats& lastStats() const override { return stepper_.lastStats(); }

 private:
  SerialStepper stepper_;
};

}  // namespace rods::test
