#pragma once
// Orientations of rods and principal directions are axes, not arrows: angles mod pi.
#include <cmath>
#include <numbers>
#include <vector>

namespace rods::analysis {

// theta mod pi, in [0, pi).
inline double wrapHalfTurn(double theta) {
  double t = std::fmod(theta, std::numbers::pi);
  if (t < 0) t += std::numbers::pi;
  return t >= std::numbers::pi ? 0.0 : t;  // fmod rounding can land exactly on pi
}

// A histogram of axial angles on [0, pi), normalised as a density: sum density * bin_width = 1.
struct AngleHistogram {
  double bin_width = 0;
  std::vector<double> centre;   // bin centres in radians
  std::vector<double> density;  // count / (total * bin_width); all 0 when there are no angles
  std::vector<long> count;
  long total = 0;
};

// Angles are wrapped with wrapHalfTurn first; bins >= 1.
AngleHistogram angleHistogram(const std::vector<double>& angles, int bins);

}  // namespace rods::analysis
