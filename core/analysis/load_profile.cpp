#include "load_profile.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace rods::analysis {

namespace {

// Wall contacts come with the wall on either side; return the force on the rod.
struct WallContact {
  int rod;
  double fx, fy, px, py;
  bool side;  // a side wall rather than the floor
};

bool wallContact(const Packing& p, int c, WallContact& w) {
  if (p.a[c] >= 0 && p.b[c] >= 0) return false;
  const bool rod_is_a = p.a[c] >= 0;
  const double sign = rod_is_a ? 1.0 : -1.0;
  w = {rod_is_a ? p.a[c] : p.b[c], sign * p.fx[c], sign * p.fy[c], p.px[c], p.py[c], false};
  w.side = std::min(p.px[c], p.box_width - p.px[c]) < p.py[c];
  return w.rod >= 0;
}

}  // namespace

LoadProfile loadProfile(const Packing& p, double spacing) {
  validate(p);
  if (!(spacing > 0)) throw std::invalid_argument("loadProfile: spacing must be positive");
  LoadProfile r;
  r.y_top = depositTop(p);
  r.spacing = spacing;
  const double W = p.box_width, unit = stressUnit(p) * W;
  const double weight_of_area = p.density * p.gravity;  // force per rod area
  // Lines stop half a rod length above the floor: no rod with its centre above such a line can
  // touch the floor, so S is the side walls' support alone.
  const double lowest = 0.5 * maxAspectRatio(p);
  const int lines = std::max(0, static_cast<int>(std::ceil((r.y_top - lowest) / spacing)) - 1);

  std::vector<double> line_y(lines);
  for (int k = 0; k < lines; ++k) line_y[k] = r.y_top - (k + 1) * spacing;
  // The lines fall with k, so "centre above line k" holds for k >= the first line below it
  // (a centre on a line is not above it).
  std::vector<int> first_below(p.rodCount());
  for (int i = 0; i < p.rodCount(); ++i) {
    const auto below = std::partition_point(line_y.begin(), line_y.end(), [&](double l) { return l >= p.y[i]; });
    first_below[i] = static_cast<int>(below - line_y.begin());
  }

  // Difference arrays over lines: an entry added at [from, to) covers lines from..to-1.
  std::vector<double> dT(lines + 1, 0.0), dS(lines + 1, 0.0), dG(lines + 1, 0.0);
  std::vector<int> dN(lines + 1, 0);
  for (int i = 0; i < p.rodCount(); ++i) {
    dG[first_below[i]] += p.area[i] * weight_of_area;
    dN[first_below[i]] += 1;
  }
  const int bands = lines + 1;
  std::vector<double> band_fx(bands, 0.0), band_fy(bands, 0.0);
  for (int c = 0; c < p.contactCount(); ++c) {
    WallContact w;
    if (wallContact(p, c, w)) {
      dS[first_below[w.rod]] += w.fy;
      if (w.side) {
        const int band = std::clamp(static_cast<int>(std::floor((r.y_top - w.py) / spacing)), 0, bands - 1);
        // Compression positive: the left wall pushes rods to +x, the right wall to -x; a cohesive
        // wall contact that pulls counts negative.
        band_fx[band] += w.px < 0.5 * W ? w.fx : -w.fx;
        band_fy[band] += w.fy;
      }
      continue;
    }
    // Rod-rod: the contact crosses the lines between the two centres; the upper rod is the
    // one above them, and it feels +F if it is a, -F if it is b.
    const int ka = first_below[p.a[c]], kb = first_below[p.b[c]];
    if (ka == kb) continue;
    const double f_on_upper = ka < kb ? p.fy[c] : -p.fy[c];
    dT[std::min(ka, kb)] += f_on_upper;
    dT[std::max(ka, kb)] -= f_on_upper;
  }
  // Rods above line k are those with first_below <= k: prefix sums for G, S and N.
  double T = 0, S = 0, G = 0;
  int N = 0;
  for (int k = 0; k < lines; ++k) {
    T += dT[k];
    S += dS[k];
    G += dG[k];
    N += dN[k];
    r.depth.push_back((r.y_top - line_y[k]) / W);
    r.vertical_stress.push_back(T / unit);
    r.wall_support.push_back(S / unit);
    r.weight.push_back(G / unit);
    r.rods_above.push_back(N);
  }
  for (int b = 0; b < bands; ++b) {
    const double top = r.y_top - b * spacing, bottom = b + 1 < bands ? top - spacing : 0.0;
    const double h = top - bottom;
    if (!(h > 0)) continue;
    r.band_depth.push_back((r.y_top - 0.5 * (top + bottom)) / W);
    r.wall_normal_stress.push_back(band_fx[b] / (2.0 * h) / stressUnit(p));
    r.wall_shear_stress.push_back(band_fy[b] / (2.0 * h) / stressUnit(p));
  }
  return r;
}

}  // namespace rods::analysis
