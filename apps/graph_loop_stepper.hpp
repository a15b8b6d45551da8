#pragma once
// The graph stepper (parallel/) as the deposition loop's stepper.
#include "graph_stepper.hpp"
#include "loop_stepper.hpp"

namespace rods {

class GraphLoopStepper final : public LoopStepper {
 public:
  // `in_situ`: the stepper was made with GraphOptions::analysis (output.in_situ).
  GraphLoopStepper(GraphStepper& stepper, bool in_situ) : stepper_(stepper), in_situ_(in_situ) {}
  void step() override { stepper_.step(); }
  void particlesChanged() override { stepper_.particlesChanged(); }
  void syncWorld() override { stepper_.syncWorld(); }
  const StepStats& lastStats() const override { return stepper_.lastStats(); }
  std::optional<InSituColumns> inSitu(int rods) const override {
    if (!in_situ_) return std::nullopt;
    const InSituAnalysis& an = stepper_.lastAnalysis();
    return InSituColumns{an.coordination(rods), rods > 0 ? an.kinetic_rotational / rods : 0};
  }

 private:
  GraphStepper& stepper_;
  bool in_situ_;
};

}  // namespace rods
