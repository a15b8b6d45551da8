#pragma once
// Vertex-edge contact detection between spheropolygons (model.md, after Alonso-Marroquin).
// Every (vertex of a, edge of b) and (vertex of b, edge of a) pair within range is one feature
// contact. Exact while the overlap is below the smaller width; see coresCross for the deep case.
#include <algorithm>
#include <cmath>
#include "lanes4.hpp"
#include "vec2.hpp"

namespace rods {

// A particle's shape in world coordinates, as the narrowphase needs it.
struct WorldShape {
  const double* vx;  // world vertex coordinates, vertex_count of them
  const double* vy;
  int vertex_count;
  int edge_count;
  double radius;
  double inv_edge2;  // 1/|e|^2 when all edges have the same length (rods), else 0
};

struct VertexEdgeHit {
  double delta;  // r_v + r_e - distance
  Vec2 normal;   // unit vector from the vertex towards the closest edge point
  Vec2 point;    // contact point on the radical line of the two disks
};

// Tests vertex V (sweep radius r_v) against the edge X0 + t e (sweep radius r_e); inv_e2 is
// 1/|e|^2 (0 for a point). Returns true when the gap -delta is <= range.
inline bool vertexEdge(const Vec2& v, const Vec2& x0, const Vec2& e, double inv_e2, double r_v,
                       double r_e, double range, VertexEdgeHit& hit) {
  const double t = std::clamp((v - x0).dot(e) * inv_e2, 0.0, 1.0);
  const Vec2 d = x0 + t * e - v;
  const double dist2 = d.squaredNorm();
  const double reach = r_v + r_e + range;
  if (dist2 > reach * reach) return false;
  const double dist = std::sqrt(dist2);
  hit.delta = r_v + r_e - dist;
  if (dist > 0.0) {
    const double inv_dist = 1.0 / dist;
    hit.normal = d * inv_dist;
    hit.point = v + hit.normal * ((r_v * r_v - r_e * r_e + dist2) * 0.5 * inv_dist);
  } else {
    // Vertex exactly on the core: no direction is defined; pick the edge normal (or x for points).
    hit.normal = inv_e2 > 0.0 ? Vec2(perp(e) * std::sqrt(inv_e2)) : Vec2(1.0, 0.0);
    hit.point = v + hit.normal * r_v;
  }
  return true;
}

inline bool vertexEdge(const Vec2& v, const Vec2& x0, const Vec2& e, double r_v, double r_e,
                       double range, VertexEdgeHit& hit) {
  const double e2 = e.squaredNorm();
  return vertexEdge(v, x0, e, e2 > 0.0 ? 1.0 / e2 : 0.0, r_v, r_e, range, hit);
}

// True when the two cores are farther apart than `reach` along the normal or the direction of
// one of them (a separating axis: both ends of the other core beyond reach on the same side of
// the first core's line, or beyond its ends). Every point of one core is then farther than reach
// from the other, so no vertex-edge test of the pair can find a contact. len_a and len_b are the
// cores' lengths |ea|, |eb| (> 0).
inline bool coresSeparated(const Vec2& a0, const Vec2& ea, double len_a, const Vec2& b0, const Vec2& eb,
                           double len_b, double reach) {
  auto outside = [reach](const Vec2& origin, const Vec2& e, double len, const Vec2& q0, const Vec2& q1) {
    const double limit = reach * len;
    const double s0 = cross(e, q0 - origin), s1 = cross(e, q1 - origin);  // across the line, x |e|
    if ((s0 > limit && s1 > limit) || (s0 < -limit && s1 < -limit)) return true;
    const double t0 = e.dot(q0 - origin), t1 = e.dot(q1 - origin);  // along it, x |e|
    const double end = len * len + limit;
    return (t0 > end && t1 > end) || (t0 < -limit && t1 < -limit);
  };
  return outside(a0, ea, len_a, b0, b0 + eb) || outside(b0, eb, len_b, a0, a0 + ea);
}

// The four vertex-edge tests of a rod pair, lane by lane: lanes 0, 1 are a's vertices against
// b's edge, lanes 2, 3 b's vertices against a's edge (lane k is owner k / 2, vertex k % 2, so the
// lanes come in key order). `hits` has bit k (and `hit_lanes` lane k) set where vertexEdge would
// return true; the other fields hold vertexEdge's results in the hit lanes when hits != 0.
struct RodRodLanes {
  unsigned hits;
  lanes::M4 hit_lanes;
  bool cross;  // segmentsCross(a's core, b's core), from the same side products
  lanes::D4 delta, nx, ny, px, py;
};

// The same arithmetic as vertexEdge, operation for operation (so the same bits), on the four
// lanes of one D4. All four distances are computed before the first branch, and the normals and
// points of all four lanes after it, so a pair costs one square root and one division for its
// four tests. ax, ay (bx, by) point at a rod's two vertices' x and y (WorldGeometry's vx, vy).
[[gnu::always_inline]] inline RodRodLanes rodRodLanes(const double* ax, const double* ay, double ra,
                                                      double inv_e2a, const double* bx, const double* by,
                                                      double rb, double inv_e2b, double range) {
  using lanes::D4;
  using lanes::M4;
  using lanes::splat;
  RodRodLanes out{};  // zeros where no lane hits: a copy never reads indeterminate values
  const double reach = ra + rb + range;  // r_v + r_e + range for either owner (a sum commutes)
  const D4 vx = lanes::loadTwoPairs(ax, bx), vy = lanes::loadTwoPairs(ay, by);
  // Each lane's edge: from q0 to q1 of the other rod.
  const D4 x0 = lanes::permute<2, 2, 0, 0>(vx), y0 = lanes::permute<2, 2, 0, 0>(vy);
  const D4 ex = lanes::permute<3, 3, 1, 1>(vx) - x0, ey = lanes::permute<3, 3, 1, 1>(vy) - y0;
  const D4 rx = vx - x0, ry = vy - y0;
  const D4 along = rx * ex + ry * ey;
  const D4 side = ex * ry - ey * rx;
  const D4 inv_e2 = {inv_e2b, inv_e2b, inv_e2a, inv_e2a};
  const D4 zero = splat(0.0), one = splat(1.0);
  const D4 t = lanes::clamp(along * inv_e2, zero, one);  // std::clamp's: a NaN passes through
  const D4 dx = (x0 + t * ex) - vx, dy = (y0 + t * ey) - vy;
  const D4 d2 = dx * dx + dy * dy;
  out.hit_lanes = ~(d2 > splat(reach * reach));  // vertexEdge's !(d2 > reach2)
  out.hits = lanes::bits(out.hit_lanes);
  // segmentsCross: each rod's two vertices strictly on opposite sides of the other's line. Lane k
  // of `opposite` is set when its vertex is above the line and its partner vertex below.
  const M4 opposite = (side > zero) & (lanes::permute<1, 0, 3, 2>(side) < zero);
  const unsigned straddles = lanes::bits(opposite);
  out.cross = (straddles & 3u) != 0 && (straddles & 12u) != 0;
  if (out.hits == 0) return out;
  // vertexEdge's hit branch for every lane at once (vertex radius r_v, edge radius r_e).
  const D4 r_v = {ra, ra, rb, rb}, r_e = {rb, rb, ra, ra};
  const D4 dist = lanes::sqrt(d2);
  out.delta = splat(ra + rb) - dist;
  const D4 inv_dist = one / dist;
  out.nx = dx * inv_dist;
  out.ny = dy * inv_dist;
  const D4 to_point = ((r_v * r_v - r_e * r_e + d2) * splat(0.5)) * inv_dist;  // vertex to radical line
  out.px = vx + out.nx * to_point;
  out.py = vy + out.ny * to_point;
  const M4 on_core = out.hit_lanes & ~(dist > zero);
  if (lanes::any(on_core)) {  // a vertex exactly on the other core: the edge's normal, perp(e) / |e|
    const D4 s = lanes::sqrt(inv_e2);
    const D4 nx = (-ey) * s, ny = ex * s;
    out.nx = lanes::select(on_core, nx, out.nx);
    out.ny = lanes::select(on_core, ny, out.ny);
    out.px = lanes::select(on_core, vx + nx * r_v, out.px);
    out.py = lanes::select(on_core, vy + ny * r_v, out.py);
  }
  return out;
}

// The rod-rod case of forEachFeatureContact (rodRodLanes): emit(owner, vertex, 0, hit) for each
// hit lane in key order. Returns segmentsCross(a's core, b's core).
template <class Emit>
[[gnu::always_inline]] inline bool forEachRodRodContact(const WorldShape& a, const WorldShape& b, double range,
                                                        Emit&& emit) {
  const RodRodLanes l = rodRodLanes(a.vx, a.vy, a.radius, a.inv_edge2, b.vx, b.vy, b.radius, b.inv_edge2, range);
  if (l.hits == 0) return l.cross;
  VertexEdgeHit hit;
  auto emitLane = [&](int k) {
    hit.delta = l.delta[k];
    hit.normal = Vec2(l.nx[k], l.ny[k]);
    hit.point = Vec2(l.px[k], l.py[k]);
    emit(k >> 1, k & 1, 0, hit);
  };
  if (l.hits & 1u) emitLane(0);
  if (l.hits & 2u) emitLane(1);
  if (l.hits & 4u) emitLane(2);
  if (l.hits & 8u) emitLane(3);
  return l.cross;
}

// True for the shapes forEachRodRodContact handles: two vertices joined by one edge of known length.
inline bool isRodShape(const WorldShape& s) {
  return s.vertex_count == 2 && s.edge_count == 1 && s.inv_edge2 > 0.0;
}

// Calls emit(owner, vertex, edge, hit) for every feature contact of the pair, in key order
// (owner 0 first, then vertex, then edge). Between two disks (no edges on either side) the single
// vertex-vertex contact is reported once, with owner 0.
template <class Emit>
inline void forEachFeatureContact(const WorldShape& a, const WorldShape& b, double range,
                                  Emit&& emit) {
  VertexEdgeHit hit;
  auto vertexAgainstEdges = [&](const WorldShape& p, const WorldShape& q, int owner) {
    for (int i = 0; i < p.vertex_count; ++i) {
      const Vec2 v(p.vx[i], p.vy[i]);
      for (int k = 0; k < q.edge_count; ++k) {
        const int k1 = (k + 1 == q.vertex_count) ? 0 : k + 1;
        const Vec2 x0(q.vx[k], q.vy[k]);
        const Vec2 e(q.vx[k1] - q.vx[k], q.vy[k1] - q.vy[k]);
        const double inv_e2 = q.inv_edge2 > 0.0 ? q.inv_edge2 : 1.0 / e.squaredNorm();
        if (vertexEdge(v, x0, e, inv_e2, p.radius, q.radius, range, hit)) emit(owner, i, k, hit);
      }
    }
  };
  if (isRodShape(a) && isRodShape(b)) {
    forEachRodRodContact(a, b, range, emit);
    return;
  }
  if (a.edge_count == 0 && b.edge_count == 0) {
    const Vec2 va(a.vx[0], a.vy[0]);
    const Vec2 vb(b.vx[0], b.vy[0]);
    if (vertexEdge(va, vb, Vec2(0, 0), a.radius, b.radius, range, hit)) emit(0, 0, 0, hit);
    return;
  }
  vertexAgainstEdges(a, b, 0);
  vertexAgainstEdges(b, a, 1);
}

// True when the core segments of two rods properly intersect: the overlap is then at least a
// full width and the vertex-edge method no longer sees it (a deep-overlap diagnostic).
inline bool segmentsCross(const Vec2& p0, const Vec2& p1, const Vec2& q0, const Vec2& q1) {
  const Vec2 r = p1 - p0, s = q1 - q0;
  const double d1 = cross(r, q0 - p0), d2 = cross(r, q1 - p0);
  const double d3 = cross(s, p0 - q0), d4 = cross(s, p1 - q0);
  return ((d1 > 0 && d2 < 0) || (d1 < 0 && d2 > 0)) && ((d3 > 0 && d4 < 0) || (d3 < 0 && d4 > 0));
}

// Distance between two segments (zero when they cross): rods overlap when it is below the sum of
// their radii. Used for placement, not on the hot path.
inline double coreDistance(const Vec2& p0, const Vec2& p1, const Vec2& q0, const Vec2& q1) {
  if (segmentsCross(p0, p1, q0, q1)) return 0.0;
  auto pointSegment = [](const Vec2& v, const Vec2& a, const Vec2& b) {
    const Vec2 e = b - a;
    const double e2 = e.squaredNorm();
    const double t = e2 > 0 ? std::clamp((v - a).dot(e) / e2, 0.0, 1.0) : 0.0;
    return (a + t * e - v).norm();
  };
  return std::min(std::min(pointSegment(p0, q0, q1), pointSegment(p1, q0, q1)),
                  std::min(pointSegment(q0, p0, p1), pointSegment(q1, p0, p1)));
}

}  // namespace rods
