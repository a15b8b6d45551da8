#pragma once
// Vertex-edge contact detection between spheropolygons (model.md, after Alonso-Marroquin).
// Every (vertex of a, edge of b) and (vertex of b, edge of a) pair within range is one feature
// contact. Exact while the overlap is below the smaller width; see coresCross for the deep case.
#include <algorithm>
#include <cmath>
#if defined(__SSE2__)
#include <emmintrin.h>
#endif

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

// Vertex-edge offsets of two vertices against one edge, as vertexEdge computes them: for
// vertex k (vx[k], vy[k]), the vector (dx[k], dy[k]) to the closest point of the edge from
// (qx[0], qy[0]) to (qx[1], qy[1]), its squared length d2[k], and the signs of
// side_k = cross(e, v - q0), the vertex's side of the edge's line (as segmentsCross computes it),
// as bits: bit k when side_k > 0, bit 2 + k when side_k < 0 (neither for 0 or NaN); and `near`,
// bit k when !(d2[k] > reach2), vertexEdge's in-range test (so a NaN distance is near, as there).
struct TwoOffsets {
  double dx[2], dy[2], d2[2];
  unsigned side_signs, near;
};
// True when the two vertices lie strictly on opposite sides of the edge's line (segmentsCross's
// test on the side products): side_signs 0b1001 (+, -) or 0b0110 (-, +).
inline bool straddlesEdge(unsigned side_signs) { return (0x240u >> side_signs) & 1u; }
inline void twoVertexEdgeOffsets(const double* vx, const double* vy, const double* qx, const double* qy,
                                 double inv_e2, double reach2, TwoOffsets& o) {
#if defined(__SSE2__)
  // Both vertices at once in the two lanes: the same IEEE operations in the same order, and
  // max/min with clamp's operand order (so a NaN passes through as it does in std::clamp).
  const __m128d VX = _mm_loadu_pd(vx), VY = _mm_loadu_pd(vy);
  const __m128d X0 = _mm_set1_pd(qx[0]), Y0 = _mm_set1_pd(qy[0]);
  const __m128d EX = _mm_set1_pd(qx[1] - qx[0]), EY = _mm_set1_pd(qy[1] - qy[0]);
  const __m128d RX = _mm_sub_pd(VX, X0), RY = _mm_sub_pd(VY, Y0);
  const __m128d along = _mm_add_pd(_mm_mul_pd(RX, EX), _mm_mul_pd(RY, EY));
  const __m128d side = _mm_sub_pd(_mm_mul_pd(EX, RY), _mm_mul_pd(EY, RX));
  o.side_signs = static_cast<unsigned>(_mm_movemask_pd(_mm_cmpgt_pd(side, _mm_setzero_pd())) |
                                       (_mm_movemask_pd(_mm_cmplt_pd(side, _mm_setzero_pd())) << 2));
  __m128d t = _mm_mul_pd(along, _mm_set1_pd(inv_e2));
  t = _mm_min_pd(_mm_set1_pd(1.0), _mm_max_pd(_mm_setzero_pd(), t));
  const __m128d DX = _mm_sub_pd(_mm_add_pd(X0, _mm_mul_pd(t, EX)), VX);
  const __m128d DY = _mm_sub_pd(_mm_add_pd(Y0, _mm_mul_pd(t, EY)), VY);
  _mm_storeu_pd(o.dx, DX);
  _mm_storeu_pd(o.dy, DY);
  const __m128d D2 = _mm_add_pd(_mm_mul_pd(DX, DX), _mm_mul_pd(DY, DY));
  _mm_storeu_pd(o.d2, D2);
  o.near = static_cast<unsigned>(_mm_movemask_pd(_mm_cmpngt_pd(D2, _mm_set1_pd(reach2))));
#else
  const double ex = qx[1] - qx[0], ey = qy[1] - qy[0];
  double side[2];
  for (int k = 0; k < 2; ++k) {
    const double t = std::clamp(((vx[k] - qx[0]) * ex + (vy[k] - qy[0]) * ey) * inv_e2, 0.0, 1.0);
    o.dx[k] = (qx[0] + t * ex) - vx[k];
    o.dy[k] = (qy[0] + t * ey) - vy[k];
    o.d2[k] = o.dx[k] * o.dx[k] + o.dy[k] * o.dy[k];
    side[k] = ex * (vy[k] - qy[0]) - ey * (vx[k] - qx[0]);
  }
  o.side_signs = (side[0] > 0 ? 1u : 0u) | (side[1] > 0 ? 2u : 0u) | (side[0] < 0 ? 4u : 0u) |
                 (side[1] < 0 ? 8u : 0u);
  o.near = (!(o.d2[0] > reach2) ? 1u : 0u) | (!(o.d2[1] > reach2) ? 2u : 0u);
#endif
}

// The rod-rod case of forEachFeatureContact: the same four vertex-edge tests with the same
// arithmetic, operation for operation (so the same bits), two at a time. All four distances are
// known before the first branch, so a pair's misses cost no branch each. Returns
// segmentsCross(a's core, b's core), from the same side products.
template <class Emit>
[[gnu::always_inline]] inline bool forEachRodRodContact(const WorldShape& a, const WorldShape& b, double range,
                                                        Emit&& emit) {
  const double ra = a.radius, rb = b.radius;
  const double reach = ra + rb + range;  // r_v + r_e + range for either owner (a sum commutes)
  const double reach2 = reach * reach;
  TwoOffsets on_b, on_a;  // a's vertices against b's edge; b's vertices against a's edge
  twoVertexEdgeOffsets(a.vx, a.vy, b.vx, b.vy, b.inv_edge2, reach2, on_b);
  twoVertexEdgeOffsets(b.vx, b.vy, a.vx, a.vy, a.inv_edge2, reach2, on_a);
  const unsigned hits = on_b.near | (on_a.near << 2);
  const bool cross = straddlesEdge(on_a.side_signs) & straddlesEdge(on_b.side_signs);
  if (hits == 0) return cross;
  const double r_sum = ra + rb;
  VertexEdgeHit hit;
  // vertexEdge's hit branch for vertex k of p (radius r_v) against q's edge (radius r_e).
  auto fill = [&](const TwoOffsets& o, int k, const WorldShape& p, const WorldShape& q, double r_v,
                  double r_e) {
    const double d2 = o.d2[k];
    const double dist = std::sqrt(d2);
    hit.delta = r_sum - dist;
    if (dist > 0.0) {
      const double inv_dist = 1.0 / dist;
      const double nx = o.dx[k] * inv_dist, ny = o.dy[k] * inv_dist;
      const double to_point = (r_v * r_v - r_e * r_e + d2) * 0.5 * inv_dist;  // vertex to radical line
      hit.normal = Vec2(nx, ny);
      hit.point = Vec2(p.vx[k] + nx * to_point, p.vy[k] + ny * to_point);
    } else {
      const double s = std::sqrt(q.inv_edge2);
      hit.normal = Vec2(-(q.vy[1] - q.vy[0]) * s, (q.vx[1] - q.vx[0]) * s);
      hit.point = Vec2(p.vx[k] + hit.normal.x() * r_v, p.vy[k] + hit.normal.y() * r_v);
    }
  };
  // Written out four times on purpose: a loop over the hit bits with one emit site was measured
  // slower (34 M more instructions in 200 steps of a 6000-rod bed, bench/README.md).
  if (hits & 1u) {
    fill(on_b, 0, a, b, ra, rb);
    emit(0, 0, 0, hit);
  }
  if (hits & 2u) {
    fill(on_b, 1, a, b, ra, rb);
    emit(0, 1, 0, hit);
  }
  if (hits & 4u) {
    fill(on_a, 0, b, a, rb, ra);
    emit(1, 0, 0, hit);
  }
  if (hits & 8u) {
    fill(on_a, 1, b, a, rb, ra);
    emit(1, 1, 0, hit);
  }
  return cross;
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
