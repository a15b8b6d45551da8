#include "step_kernels.hpp"

#include <algorithm>
#include <cmath>

#include "feature_key.hpp"

namespace rods {

void WorldGeometry::layout(const World& w) {
  const ParticleStore& p = w.particles;
  const int n = p.size();
  offset.resize(n + 1);
  offset[0] = 0;
  for (int i = 0; i < n; ++i) offset[i + 1] = offset[i] + w.shapes[p.shape[i]].vertexCount();
  vx.resize(offset[n]);
  shape_info.clear();
  for (const Shape& s : w.shapes) {
    WorldGeometry::ShapeInfo info{s.vertexCount(), s.edgeCount(), s.radius, 0.0, 0.0, {0, 0, 0, 0}};
    if (s.vertexCount() == 2) {
      info.inv_edge2 = 1.0 / (s.vertices[1] - s.vertices[0]).squaredNorm();
      if (s.edgeCount() == 1) info.edge_length = (s.vertices[1] - s.vertices[0]).norm();
      info.body[0] = s.vertices[0].x();
      info.body[1] = s.vertices[0].y();
      info.body[2] = s.vertices[1].x();
      info.body[3] = s.vertices[1].y();
    }
    shape_info.push_back(info);
  }
  vy.resize(offset[n]);
  rods_only = std::all_of(shape_info.begin(), shape_info.end(), [](const ShapeInfo& s) {
    return s.vertex_count == 2 && s.edge_count == 1 && s.inv_edge2 > 0.0;
  });
}

double broadphaseSweepDiameter(const World& w) {
  const ParticleStore& p = w.particles;
  double diameter = 0.0;
  for (int i = p.first_mobile; i < p.size(); ++i) diameter = std::max(diameter, 2.0 * w.shapes[p.shape[i]].radius);
  return diameter > 0.0 ? diameter : 1.0;
}

double broadphaseCellSize(const World& w, double in_diameters) {
  const double diameter = broadphaseSweepDiameter(w);
  if (in_diameters > 0.0) return in_diameters * diameter;
  const ParticleStore& p = w.particles;
  std::vector<bool> seen(w.shapes.size(), false);  // a bounding radius per shape, not per particle
  double longest = 0.0;
  for (int i = p.first_mobile; i < p.size(); ++i) {
    if (seen[p.shape[i]]) continue;
    seen[p.shape[i]] = true;
    longest = std::max(longest, 2.0 * w.shapes[p.shape[i]].boundingRadius());
  }
  return std::max(diameter, 0.7 * longest);
}

Aabb computeGeometryOfPolygon(const World& w, WorldGeometry& g, double margin, int i) {
  const ParticleStore& p = w.particles;
  const Shape& s = w.shapes[p.shape[i]];
  const double c = std::cos(p.th[0][i]), sn = std::sin(p.th[0][i]);
  const double cx = p.x[0][i], cy = p.y[0][i];
  const int o = g.offset[i];
  const double r = s.radius + 0.5 * margin;
  Aabb box{cx, cy, cx, cy};
  for (int k = 0; k < s.vertexCount(); ++k) {
    const Vec2& v = s.vertices[k];
    const double x = cx + c * v.x() - sn * v.y();
    const double y = cy + sn * v.x() + c * v.y();
    g.vx[o + k] = x;
    g.vy[o + k] = y;
    if (k == 0) {
      box = Aabb{x, y, x, y};
    } else {
      box.x0 = std::min(box.x0, x); box.y0 = std::min(box.y0, y);
      box.x1 = std::max(box.x1, x); box.y1 = std::max(box.y1, y);
    }
  }
  return Aabb{box.x0 - r, box.y0 - r, box.x1 + r, box.y1 + r};
}

void computeGeometry(const World& w, WorldGeometry& g, int begin, int end) {
  for (int i = begin; i < end; ++i) computeGeometryOf(w, g, 0.0, i);
}

namespace {

// The narrowphase over pairs [begin, end), calling store(key, a, b, owner, hit) for each feature
// contact in key order.
template <class Store>
void forEachContactOfPairs(const World& w, const WorldGeometry& g, const std::uint64_t* pairs,
                           std::size_t begin, std::size_t end, double range, NarrowphaseStats& out_stats,
                           Store&& store) {
  // A local copy, written back at the end: the store's writes could alias out_stats, so updating
  // it in place would cost a load and a store per contact.
  NarrowphaseStats stats = out_stats;
  const double in_range = w.params.contactRange();
  auto emitFor = [&](std::uint32_t id_a, std::uint32_t id_b, int a, int b) {
    return [&, id_a, id_b, a, b](int owner, int vertex, int edge, const VertexEdgeHit& h) {
      store(FeatureKey::pack(id_a, id_b, owner, vertex, edge), a, b, owner, h);
      stats.max_overlap = std::max(stats.max_overlap, h.delta);
      if (h.delta >= -in_range) ++stats.contacts;  // not the pairs detected just beyond d_c
    };
  };
  if (g.rods_only) {  // nearly every scene: rods in a box of rod-shaped walls
    const std::uint32_t* shape = w.particles.shape.data();
    const WorldGeometry::ShapeInfo* info = g.shape_info.data();
    const double* vx = g.vx.data();
    const double* vy = g.vy.data();
    // The statistics in lanes, reduced at the end: a maximum and a count do not depend on order
    // (no NaN enters the maximum: maxOf keeps the old value, as std::max does).
    lanes::D4 deepest = lanes::splat(stats.max_overlap);
    const lanes::D4 counted_from = lanes::splat(-in_range);  // not the pairs detected just beyond d_c
    // No box test first: the kept pairs passed the core-separation test when found, so nearly all
    // of their boxes overlap (11,468 of 11,874 per step on the d = 5 bed), and the four distances
    // reject the others for about what the two boxes cost every pair.
    for (std::size_t k = begin; k < end; ++k) {
      const std::uint32_t id_a = static_cast<std::uint32_t>(pairs[k] >> 32);
      const std::uint32_t id_b = static_cast<std::uint32_t>(pairs[k]);
      const int a = static_cast<int>(id_a), b = static_cast<int>(id_b);  // ids are indices
      const WorldGeometry::ShapeInfo& ia = info[shape[a]];
      const WorldGeometry::ShapeInfo& ib = info[shape[b]];
      const RodRodLanes l = rodRodLanes(vx + 2 * a, vy + 2 * a, ia.radius, ia.inv_edge2, vx + 2 * b, vy + 2 * b,
                                        ib.radius, ib.inv_edge2, range);
      stats.core_crossings += l.cross;
      if (l.hits == 0) continue;
      deepest = lanes::select(l.hit_lanes, lanes::maxOf(deepest, l.delta), deepest);
      stats.contacts += lanes::countBits(l.hits & lanes::bits(l.delta >= counted_from));
      // Lane k is owner k / 2, vertex k % 2 (rodRodLanes), edge 0.
      const std::uint64_t pair_key = FeatureKey::pack(id_a, id_b, 0, 0, 0);
      auto emitLane = [&](int lane) {
        const VertexEdgeHit h{l.delta[lane], Vec2(l.nx[lane], l.ny[lane]), Vec2(l.px[lane], l.py[lane])};
        store(pair_key | FeatureKey::pack(0, 0, lane >> 1, lane & 1, 0), a, b, lane >> 1, h);
      };
      // Written out four times on purpose: a loop over the hit bits with one emit site was
      // measured slower (34 M more instructions in 200 steps of a 6000-rod bed, bench/README.md).
      if (l.hits & 1u) emitLane(0);
      if (l.hits & 2u) emitLane(1);
      if (l.hits & 4u) emitLane(2);
      if (l.hits & 8u) emitLane(3);
    }
    for (int lane = 0; lane < 4; ++lane) stats.max_overlap = std::max(stats.max_overlap, deepest[lane]);
    out_stats = stats;
    return;
  }
  for (std::size_t k = begin; k < end; ++k) {
    const std::uint32_t id_a = static_cast<std::uint32_t>(pairs[k] >> 32);
    const std::uint32_t id_b = static_cast<std::uint32_t>(pairs[k]);
    const int a = static_cast<int>(id_a), b = static_cast<int>(id_b);  // ids are indices
    // Kept pairs (the Verlet skin) are found with grown boxes: those whose boxes do not overlap
    // now cannot touch, and are skipped for four comparisons.
    if (!g.boxOf(w, a, range).overlaps(g.boxOf(w, b, range))) continue;
    const WorldShape sa = g.shapeOf(w, a), sb = g.shapeOf(w, b);
    auto emit = emitFor(id_a, id_b, a, b);
    if (isRodShape(sa) && isRodShape(sb)) {  // nearly every pair: rods and walls
      if (forEachRodRodContact(sa, sb, range, emit)) ++stats.core_crossings;
      continue;
    }
    forEachFeatureContact(sa, sb, range, emit);
    if (sa.vertex_count == 2 && sb.vertex_count == 2 &&
        segmentsCross(Vec2(sa.vx[0], sa.vy[0]), Vec2(sa.vx[1], sa.vy[1]), Vec2(sb.vx[0], sb.vy[0]),
                      Vec2(sb.vx[1], sb.vy[1])))
      ++stats.core_crossings;
  }
  out_stats = stats;
}

// The geometry of a feature contact; hit.normal points from the vertex to its edge, the contact
// stores the normal from b to a.
inline void setGeometry(ContactState& c, int owner, const VertexEdgeHit& h) {
  const double s = owner == 0 ? -1.0 : 1.0;
  c.nx = s * h.normal.x();
  c.ny = s * h.normal.y();
  c.px = h.point.x();
  c.py = h.point.y();
  c.delta = h.delta;
}

}  // namespace

template <class Record>
bool narrowphaseInPlace(const World& w, const WorldGeometry& g, const std::uint64_t* pairs,
                        std::size_t begin, std::size_t end, double range, std::vector<Record>& contacts,
                        std::vector<SpringRecord>& queue, NarrowphaseStats& stats) {
  ContactRewriter<Record> rewrite(contacts, queue);
  forEachContactOfPairs(w, g, pairs, begin, end, range, stats,
                        [&](std::uint64_t key, int a, int b, int owner, const VertexEdgeHit& h) {
                          Record& c = rewrite.place(key);
                          c.a = a;
                          c.b = b;
                          setGeometry(c, owner, h);
                        });
  return rewrite.finish();
}
template bool narrowphaseInPlace(const World&, const WorldGeometry&, const std::uint64_t*, std::size_t, std::size_t,
                                 double, std::vector<Contact>&, std::vector<SpringRecord>&, NarrowphaseStats&);
template bool narrowphaseInPlace(const World&, const WorldGeometry&, const std::uint64_t*, std::size_t, std::size_t,
                                 double, std::vector<ContactState>&, std::vector<SpringRecord>&, NarrowphaseStats&);

void narrowphase(const World& w, const WorldGeometry& g, const std::uint64_t* pairs,
                 std::size_t begin, std::size_t end, double range, std::vector<Contact>& out,
                 NarrowphaseStats& stats) {
  forEachContactOfPairs(w, g, pairs, begin, end, range, stats,
                        [&](std::uint64_t key, int a, int b, int owner, const VertexEdgeHit& h) {
                          Contact& c = out.emplace_back();
                          c.key = key;
                          c.a = a;
                          c.b = b;
                          setGeometry(c, owner, h);
                        });
}

void dropSeparatedRodPairs(const World& w, const WorldGeometry& g, std::vector<std::uint64_t>& pairs,
                           double margin) {
  std::size_t kept = 0;
  for (const std::uint64_t pair : pairs)
    if (!rodPairSeparated(w, g, pair, margin)) pairs[kept++] = pair;
  pairs.resize(kept);
}

void carrySprings(const std::vector<Contact>& previous, Contact* next, std::size_t count) {
  std::size_t i = 0;
  const std::size_t n_prev = previous.size();
  for (std::size_t k = 0; k < count; ++k) {
    const std::uint64_t key = next[k].key;
    while (i < n_prev && previous[i].key < key) ++i;
    if (i < n_prev && previous[i].key == key) {
      next[k].xi_x = previous[i].xi_x;
      next[k].xi_y = previous[i].xi_y;
    }
  }
}

void gatherForces(ParticleStore& p, const Contact* contacts, std::size_t count) {
  clearForceSums(p);
  for (std::size_t k = 0; k < count; ++k) addContactForce(p, contacts[k].a, contacts[k].b, contacts[k]);
}

}  // namespace rods
