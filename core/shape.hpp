#pragma once
// Convex spheropolygons: a convex core polygon swept by a disk of radius `radius`.
// A rod is the 2-vertex, 1-edge case; a disk is the 1-vertex, 0-edge case.
#include <vector>
#include "vec2.hpp"

namespace rods {

struct Shape {
  std::vector<Vec2> vertices;  // core polygon in the body frame, centroid at the origin, CCW
  double radius = 0.5;         // sweeping radius
  // Edges that take part in contacts: edge k joins vertex k and k+1 (mod n).
  // A rod has one edge (a closed 2-gon would count every contact twice), a disk none.
  int edgeCount() const {
    const int n = static_cast<int>(vertices.size());
    return n <= 1 ? 0 : (n == 2 ? 1 : n);
  }
  int vertexCount() const { return static_cast<int>(vertices.size()); }
  // Length over width of a rod (core length + 2r over 2r); 1 for any other shape.
  double aspectRatio() const {
    return vertexCount() == 2 ? ((vertices[1] - vertices[0]).norm() + 2 * radius) / (2 * radius) : 1.0;
  }
  // Largest distance of the swept shape from the body origin.
  double boundingRadius() const;
};

// Area, first and second moment of area about the body origin (multiply both by rho for m and I).
struct AreaMoments {
  double area = 0;
  double second_moment = 0;
  Vec2 first_moment{0.0, 0.0};  // zero when the body origin is the centroid
};

// Exact area and polar second moment of the swept shape (polygon + edge strips + vertex sectors).
AreaMoments areaMoments(const Shape& s);

// Rod of aspect ratio d (length/width) and width w: core segment of length (d-1) w along x.
Shape makeRod(double aspect_ratio, double width = 1.0);

// Convex spheropolygon from core vertices (any order that is convex; re-centred on its centroid).
// Throws std::invalid_argument if the polygon is not convex or has fewer than 3 vertices.
Shape makeSpheropolygon(std::vector<Vec2> core, double radius);

// Fixed wall: a rod-shaped core from a to b (world frame) with the given radius.
// Returns the shape (core centred at the origin along x) plus the pose to place it.
struct WallPlacement {
  Shape shape;
  Vec2 centre;
  double angle;
};
WallPlacement makeWall(const Vec2& a, const Vec2& b, double radius);

}  // namespace rods
