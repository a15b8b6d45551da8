#include "averaged_packing.hpp"

#include <string>

#include "graph_loop_stepper.hpp"
#include "stop_signals.hpp"

namespace rods {

namespace {

AveragingStepper graphStepper(int threads) {
  return [threads](World& w) { return std::make_unique<GraphLoopStepper>(w, GraphOptions{threads}); };
}

void throwOnStopSignal(std::uint64_t step, std::uint64_t steps) {
  if (const int sig = stopRequested())
    throw Interrupted(sig, "averaging interrupted at step " + std::to_string(step) + " of " + std::to_string(steps) +
                               "; nothing was written");
}

}  // namespace

analysis::Packing averagedPacking(World& w, double seconds, int threads, AveragingReport& report) {
  return averagedPacking(w, seconds, graphStepper(threads), throwOnStopSignal, report);
}

analysis::Packing balancedAveragedPacking(World& w, double first_seconds, double max_window, double tolerance,
                                          int threads, AveragingReport& report, const WindowDone& on_window) {
  return balancedAveragedPacking(w, first_seconds, max_window, tolerance, graphStepper(threads), throwOnStopSignal,
                                 report, on_window);
}

}  // namespace rods
