#pragma once
// The averaging protocol (core/protocol/averaging.hpp) with the graph stepper on `threads`
// threads (0: all) and the process's stop signals: a stop signal (stop_signals.hpp) throws
// Interrupted.
#include "averaging.hpp"

namespace rods {

analysis::Packing averagedPacking(World& w, ContactList& contacts, double seconds, int threads,
                                  AveragingReport& report);

analysis::Packing balancedAveragedPacking(World& w, ContactList& contacts, double first_seconds, double max_window,
                                          double tolerance, int threads, AveragingReport& report, const WindowDone& on_window = {});

}  // namespace rods
