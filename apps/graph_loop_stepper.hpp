#pragma once
// The graph stepper (parallel/) as the protocols' stepper (core/protocol/loop_stepper.hpp).
#include "graph_stepper.hpp"
#include "loop_stepper.hpp"

#include <utility>

namespace rods {

class GraphLoopStepper final : public LoopStepper {
 public:
  GraphLoopStepper(World& w, const GraphOptions& options, ContactList history = {})
      : stepper_(w, options, std::move(history)), in_situ_(options.analysis) {}
  void step() override { stepper_.step(); }
  void particlesChanged() override { stepper_.particlesChanged(); }
  void recordForcesOfNextStep() override { stepper_.recordForcesOfNextStep(); }
  bool contactForcesKept() const override { return stepper_.forcesKept(); }
  const ContactList& contacts() const override { return stepper_.contacts(); }
  const StepStats& lastStats() const override { return stepper_.lastStats(); }
  // The in-situ columns when the stepper was made with GraphOptions::analysis (output.in_situ).
  std::optional<InSituColumns> inSitu(int rods) const override {
    if (!in_situ_) return std::nullopt;
    const InSituAnalysis& an = stepper_.lastAnalysis();
    return InSituColumns{an.coordination(rods), rods > 0 ? an.kinetic_rotational / rods : 0};
  }
  const GraphStepper& graph() const { return stepper_; }

 private:
  GraphStepper stepper_;
  bool in_situ_;
};

}  // namespace rods
