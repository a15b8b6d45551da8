#pragma once
// What the deposition loop needs of a stepper: the serial reference stepper and the graph stepper
// (parallel/) are both driven through this, so the loop links core only.
#include <optional>

#include "serial_stepper.hpp"

namespace rods {

// The series row's in-situ columns (output.in_situ), per rod.
struct InSituColumns {
  double coordination = 0, kinetic_rotational = 0;
};

class LoopStepper {
 public:
  virtual ~LoopStepper() = default;
  // Throws std::runtime_error when the state cannot be stepped (a guard of the loop).
  virtual void step() = 0;
  // After particles were added to the world between steps.
  virtual void particlesChanged() = 0;
  // The state's contacts after the last step, sorted by key: the stepper owns them. A stepper may
  // leave their forces NaN (geometry and springs whole) after a step not announced by
  // recordForcesOfNextStep().
  virtual const ContactList& contacts() const = 0;
  virtual void recordForcesOfNextStep() {}
  // contacts() holds the last step's forces (or, before any step, the history's).
  virtual bool contactForcesKept() const { return true; }
  virtual const StepStats& lastStats() const = 0;
  // The in-situ columns of the last step for `rods` mobile rods; none when not measured.
  virtual std::optional<InSituColumns> inSitu(int /*rods*/) const { return std::nullopt; }
};

}  // namespace rods
