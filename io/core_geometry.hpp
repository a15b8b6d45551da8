#pragma once
// The core of each particle in the world frame, as a viewer draws it: a rod's core is a 2-node
// line, a disk's a single point, a spheropolygon's a polygon. Sweeping each core by its radius
// (ParaView's Tube filter on the lines and polygon edges, spheres or disks at the points) gives
// the true shapes, so the viewer needs no glyph set-up of its own.
#include <cstdint>
#include <vector>

#include "world.hpp"

namespace rods {

// XDMF's cell type codes in a Mixed topology (each followed by its node count, then the nodes).
inline constexpr std::uint32_t kXdmfPolyvertex = 1, kXdmfPolyline = 2, kXdmfPolygon = 3;

struct CoreGeometry {
  std::vector<double> points;  // P x 2: the core vertices, particle after particle
  std::vector<double> radius;  // P: the sweeping radius of each point's particle
  std::vector<double> orientation;  // n: theta wrapped to [0, pi) (a rod's direction)
  // XDMF Mixed connectivity, one cell per particle: a rod is (2 2 i i+1), a disk (1 1 i), a
  // polygon of m vertices (3 m i ... i+m-1). Written explicitly, although a rods-only grid could
  // leave it implicit, because the Xdmf3 readers draw no cells without it; it compresses to
  // almost nothing.
  std::vector<std::uint32_t> cells;
};

// theta mod pi in [0, pi) (0 for a NaN angle).
double wrappedOrientation(double theta);

// Core vertices of particle i in the world frame (replaces `out`).
void worldVertices(const World& w, int i, std::vector<Vec2>& out);

// The cores of particles [first, last) of the world, in index order.
CoreGeometry coreGeometry(const World& w, int first, int last);

}  // namespace rods
