#pragma once
// 2D vector type and the few operations Eigen does not name for 2D.
#include <Eigen/Core>

namespace rods {

using Vec2 = Eigen::Matrix<double, 2, 1>;

// z component of the 3D cross product of two in-plane vectors.
inline double cross(const Vec2& a, const Vec2& b) { return a.x() * b.y() - a.y() * b.x(); }

// omega_z x r for an in-plane r: the velocity of a point at offset r on a body spinning at omega.
inline Vec2 crossZ(double omega, const Vec2& r) { return Vec2(-omega * r.y(), omega * r.x()); }

// The vector rotated by +90 degrees.
inline Vec2 perp(const Vec2& a) { return Vec2(-a.y(), a.x()); }

}  // namespace rods
