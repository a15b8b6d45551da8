#pragma once
// The plain description of one settled deposit that every analysis kernel reads. Lengths are in
// rod widths w (w = 1): a rod of aspect ratio d is a segment of length d - 1 swept by a disk of
// radius 1/2, area d - 1 + pi/4.
#include <vector>

#include "vec2.hpp"

namespace rods::analysis {

struct Packing {
  double box_width = 0;  // inner width W; walls at x = 0, x = W, floor at y = 0
  // Per rod. theta is any real; the orientation is theta mod pi.
  std::vector<double> x, y, theta, aspect_ratio, area;
  // Feature contacts: a, b are rod indices or -1 for a wall; (px, py) the contact point;
  // (fx, fy) the force on a (b gets minus it).
  std::vector<int> a, b;
  std::vector<double> px, py, fx, fy;
  double density = 1, gravity = 1;  // rho and g, for stresses in units of rho g W

  int rodCount() const { return static_cast<int>(x.size()); }
  int contactCount() const { return static_cast<int>(a.size()); }
  Vec2 centre(int i) const { return Vec2(x[i], y[i]); }
  Vec2 contactPoint(int c) const { return Vec2(px[c], py[c]); }
  Vec2 contactForce(int c) const { return Vec2(fx[c], fy[c]); }
};

// Throws std::invalid_argument when array lengths disagree, a contact names a rod that does not
// exist or joins two walls, or the box width is not positive.
void validate(const Packing& p);

// Area of a rod of aspect ratio d and width 1.
double rodArea(double aspect_ratio);

// Half length of the rod's core segment and its sweeping radius (width 1).
inline double coreHalfLength(double aspect_ratio) { return 0.5 * (aspect_ratio - 1.0); }
inline constexpr double kRodRadius = 0.5;

// Top of the deposit: the highest point of any rod, max_i (y_i + a_i |sin theta_i| + 1/2).
double depositTop(const Packing& p);

// Mean and largest aspect ratio over the rods (1 for an empty packing).
double meanAspectRatio(const Packing& p);
double maxAspectRatio(const Packing& p);

// The stress unit rho g W; 1 when that product is not positive (a packing without gravity), so
// that stresses are then in the run's own units (force per length).
double stressUnit(const Packing& p);

}  // namespace rods::analysis
