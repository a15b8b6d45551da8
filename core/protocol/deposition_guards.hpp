#pragma once
// The deposition's guards against a state that is no longer physics: energy rising without
// input (or not finite) and too deep an overlap, each described for the diagnostic.
#include <string>

#include "loop_stepper.hpp"
#include "run_progress.hpp"
#include "world.hpp"

namespace rods {

// Kinetic plus gravitational potential energy of particle i (potential zero at the origin).
double mechanicalEnergy(const World& w, int i);

// With fixed walls, KE + PE can only exceed the energy put in by the cohesive work (at most F_c
// times d_c plus the overlap per contact); elastic energy and dissipation only lower it. 0.1 % of
// the input is left for integration error. Empty: no problem.
std::string energyProblem(const World& w, const RunProgress& pr, const StepStats& st);

// The deepest of the stepper's contacts, described for the overlap guard.
std::string deepestContact(const World& w, const LoopStepper& stepper, double limit);

}  // namespace rods
