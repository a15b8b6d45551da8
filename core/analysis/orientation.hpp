#pragma once
// Orientation distribution f(theta) of the rods' axes, theta in [0, pi) measured from the
// horizontal, normalised so that its integral over [0, pi) is 1 (a uniform distribution is 1/pi).
#include "angles.hpp"
#include "packing.hpp"

namespace rods::analysis {

AngleHistogram orientationDistribution(const Packing& p, int bins);

}  // namespace rods::analysis
