#include "rve_stress.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace rods::analysis {

Rect RveGrid::cell(int ix, int iy) const {
  const double top = y_top - iy * size;
  const double bottom = iy == ny - 1 ? 0.0 : top - size;
  return Rect{ix * cell_width, bottom, (ix + 1) * cell_width, top};
}

double RveGrid::depth(int iy) const {
  const Rect r = cell(0, iy);
  return y_top - 0.5 * (r.y0 + r.y1);
}

RveGrid rveStress(const Packing& p, const ParticleStress& s, double rve_size) {
  if (!(rve_size > 0)) throw std::invalid_argument("rveStress: rve_size must be positive");
  RveGrid g;
  g.y_top = depositTop(p);
  g.size = rve_size;
  g.nx = std::max(1, static_cast<int>(std::lround(p.box_width / rve_size)));
  g.cell_width = p.box_width / g.nx;
  // The bottom row reaches the floor: a sliver row of a few rod widths would hold no centres.
  g.ny = std::max(1, static_cast<int>(std::lround(g.y_top / rve_size)));
  const int cells = g.nx * g.ny;
  g.sigma.assign(cells, Tensor2::Zero());
  g.rods.assign(cells, 0);
  g.area.resize(cells);
  for (int iy = 0; iy < g.ny; ++iy)
    for (int ix = 0; ix < g.nx; ++ix) g.area[g.index(ix, iy)] = g.cell(ix, iy).area();

  for (int i = 0; i < p.rodCount(); ++i) {
    const int ix = std::clamp(static_cast<int>(std::floor(p.x[i] / g.cell_width)), 0, g.nx - 1);
    const int iy = std::clamp(static_cast<int>(std::floor((g.y_top - p.y[i]) / rve_size)), 0, g.ny - 1);
    g.sigma[g.index(ix, iy)] += s.sigma[i] * p.area[i];
    ++g.rods[g.index(ix, iy)];
  }
  for (int k = 0; k < cells; ++k)
    if (g.area[k] > 0) g.sigma[k] /= g.area[k];
  return g;
}

PressureProfile pressureProfile(const RveGrid& g, double box_width) {
  PressureProfile prof;
  for (int iy = 0; iy < g.ny; ++iy) {
    double moment_trace = 0, area = 0;
    int rods = 0;
    for (int ix = 0; ix < g.nx; ++ix) {
      const int k = g.index(ix, iy);
      moment_trace += g.sigma[k].trace() * g.area[k];
      area += g.area[k];
      rods += g.rods[k];
    }
    if (!(area > 0)) continue;
    prof.depth.push_back(g.depth(iy) / box_width);
    prof.pressure.push_back(0.5 * moment_trace / area);
    prof.rods.push_back(rods);
  }
  return prof;
}

}  // namespace rods::analysis
