#pragma once
// Mean stress in representative volume elements (the paper's eq. StressT with particle-centre
// weighting, w_v = 1 when the rod's centre lies in the RVE):
//   sigma_RVE = (1 / A_RVE) sum_{i: centre in RVE} sigma_i A_i = (1 / A_RVE) sum M_i / (rho g W).
// The RVEs tile the box in rows hanging down from the deposit top y_max: row 0 covers
// [y_max - L, y_max], row k [y_max - (k+1) L, y_max - k L], n_y = max(1, round(y_max / L)) rows;
// the last row reaches down to the floor, so it is between L/2 and 3L/2 high (a thin sliver of
// a row at the floor would hold no rod centres and read as zero pressure). Columns: n_x = max(1, round(W / L)) equal columns of width
// W / n_x (as close to L as tiling the width allows). A rod whose centre lies outside the box
// (pushed into a wall) counts in the nearest RVE.
// Pressure p = trace / 2 = (sigma_xx + sigma_yy) / 2, the 2D mean normal stress. (The paper
// plots "the trace"; multiply by 2 to compare magnitudes, h_s is unaffected.)
#include <vector>

#include "clipped_area.hpp"
#include "particle_stress.hpp"

namespace rods::analysis {

struct RveGrid {
  double y_top = 0;       // deposit top, the upper edge of row 0
  double size = 0;        // nominal edge L
  double cell_width = 0;  // W / nx
  int nx = 0, ny = 0;
  std::vector<Tensor2> sigma;  // row-major, index iy * nx + ix, row 0 at the top
  std::vector<int> rods;       // rods whose centre lies in the cell
  std::vector<double> area;    // the cell's area (full cells L * W / nx)

  Rect cell(int ix, int iy) const;
  double depth(int iy) const;  // depth h of the row centre below y_top
  int index(int ix, int iy) const { return iy * nx + ix; }
};

// rve_size is L in rod widths (the paper: 5 d).
RveGrid rveStress(const Packing& p, const ParticleStress& s, double rve_size);

// Pressure against depth x = h / W, one point per row (top first): the mean of the row's cell
// pressures weighted by cell area, which is the pressure of the row as a whole.
struct PressureProfile {
  std::vector<double> depth;     // x = h / W of the row centre
  std::vector<double> pressure;  // in units of rho g W
  std::vector<int> rods;         // rods counted in the row
};

PressureProfile pressureProfile(const RveGrid& g, double box_width);

}  // namespace rods::analysis
