#pragma once
// The outcome of rods deposit and rods resume on the terminal, and its exit status.
#include <string>

#include "deposition_run.hpp"

namespace rods {

// Prints the outcome; returns 0 (settled), kExitNotSettled, or 128 + the signal of an
// interrupted run (as shells expect). `run`: the run folder, for the commands it suggests.
int reportRun(const DepositionResult& r, const std::string& run);

}  // namespace rods
