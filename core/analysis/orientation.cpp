#include "orientation.hpp"

namespace rods::analysis {

AngleHistogram orientationDistribution(const Packing& p, int bins) {
  return angleHistogram(p.theta, bins);
}

}  // namespace rods::analysis
