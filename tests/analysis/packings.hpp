#pragma once
// Hand-built packings for the analysis tests: rods placed one by one, contacts added by hand.
#include <cmath>
#include <numbers>

#include "packing.hpp"

namespace rods::analysis::test {

inline constexpr double kPi = std::numbers::pi;

inline Packing emptyPacking(double box_width, double density = 1, double gravity = 1) {
  Packing p;
  p.box_width = box_width;
  p.density = density;
  p.gravity = gravity;
  return p;
}

inline int addRod(Packing& p, double x, double y, double theta, double d) {
  p.x.push_back(x);
  p.y.push_back(y);
  p.theta.push_back(theta);
  p.aspect_ratio.push_back(d);
  p.area.push_back(rodArea(d));
  return p.rodCount() - 1;
}

// Force f acts on a at point; b (a rod or -1 for a wall) gets -f.
inline void addContact(Packing& p, int a, int b, const Vec2& point, const Vec2& f) {
  p.a.push_back(a);
  p.b.push_back(b);
  p.px.push_back(point.x());
  p.py.push_back(point.y());
  p.fx.push_back(f.x());
  p.fy.push_back(f.y());
}

// A column of n horizontal rods of aspect ratio d stacked at unit spacing in a box of width d,
// resting on the floor, each carrying the weight of those above through two contacts at its
// core ends (half the load each). Rod k has its centre at (d/2, k + 1/2).
inline Packing stackedColumn(int n, double d, double density, double gravity) {
  Packing p = emptyPacking(d, density, gravity);
  const double weight = density * gravity * rodArea(d), a = 0.5 * (d - 1);
  for (int k = 0; k < n; ++k) addRod(p, 0.5 * d, k + 0.5, 0.0, d);
  for (int k = 0; k < n; ++k) {
    // Rod k is pushed up by what lies below: the weight of rods k .. n-1.
    const double load = weight * (n - k);
    const int below = k == 0 ? -1 : k - 1;
    for (double side : {-a, a}) addContact(p, k, below, Vec2(0.5 * d + side, k), Vec2(0, 0.5 * load));
  }
  return p;
}

}  // namespace rods::analysis::test
