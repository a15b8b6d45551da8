#pragma once
// Radial orientation correlation Q(r) = < cos 2 (theta_i - theta_j) > over the pairs i < j whose
// centre distance falls in the bin [k dr, (k+1) dr), dr = r_max / bins. Parallel rods give 1,
// perpendicular rods -1, independent uniform orientations 0. Pairs are found with a cell list
// of cells no smaller than r_max, so the cost is O(N * neighbours within r_max); a large r_max
// simply makes the cells few, down to the O(N^2) all-pairs loop of one cell.
#include <vector>

#include "packing.hpp"

namespace rods::analysis {

struct OrientationCorrelation {
  double bin_width = 0;
  std::vector<double> r;       // bin centres
  std::vector<double> q;       // NaN where a bin holds no pair
  std::vector<long long> pairs;
};

OrientationCorrelation orientationCorrelation(const Packing& p, double r_max, int bins);

}  // namespace rods::analysis
