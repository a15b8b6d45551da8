#pragma once
// Exact area of a rod (a segment swept by a disk) inside an axis-aligned rectangle.
// The rod is split into its core rectangle and two end half-disks, which tile it without
// overlap. The core rectangle is clipped as a polygon (shoelace area); each half-disk is a disk
// intersected with a convex polygon (the rectangle cut by the half-disk's diameter), whose area
// is a sum of disk-triangle pieces, each a triangle or a circular sector. No sampling: the only
// error is rounding (about 1e-15 of the rod area).
#include "vec2.hpp"

namespace rods::analysis {

struct Rect {
  double x0, y0, x1, y1;  // x0 <= x1, y0 <= y1
  double area() const { return (x1 - x0) * (y1 - y0); }
};

// Area of the rod with centre c, axis angle theta, core half length half_length and sweeping
// radius radius inside rect.
double rodAreaInRect(const Vec2& c, double theta, double half_length, double radius,
                     const Rect& rect);

// Signed area of the disk of radius r centred at the origin intersected with the triangle
// (origin, p, q): positive when p -> q turns counter-clockwise about the origin.
double diskTriangleArea(const Vec2& p, const Vec2& q, double r);

}  // namespace rods::analysis
