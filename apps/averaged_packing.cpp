#include "averaged_packing.hpp"

#include <string>
#include <utility>

#include "graph_loop_stepper.hpp"
#include "stop_signals.hpp"

namespace rods {

namespace {

AveragingStepper graphStepper(int threads) {
  return [threads](World& w, ContactList history) {
    return std::make_unique<GraphLoopStepper>(w, GraphOptions{threads}, std::move(history));
  };
}

void throwOnStopSignal(std::uint64_t step, std::uint64_t steps) {
  if (const int sig = stopRequested())
    throw Interrupted(sig, "averaging interrupted at step " + std::to_string(step) + " of " + std::to_string(steps) +
                               "; nothing was written");
}

}  // namespace

analysis::Packing averagedPacking(World& w, ContactList& contacts, double seconds, int threads,
                                  AveragingReport& report) {
  return averagedPacking(w, contacts, seconds, graphStepper(threads), throwOnStopSignal, report);
}

analysis::Packing balancedAveragedPacking(World& w, ContactList& contacts, double first_seconds, double max_window,
                                          double tolerance, int threads, AveragingReport& report,
                                          const WindowDone& on_window) {
  return balancedAveragedPacking(w, contacts, first_seconds, max_window, tolerance, graphStepper(threads), throwOnStopSignal,
                                 report, on_window);
}

}  // namespace rods
