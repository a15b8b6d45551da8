#pragma once
// The stages of one time step as kernels over index ranges. The serial stepper runs each over the
// whole range; the parallel stepper runs them per tile. None of them allocates per contact.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

#include "broadphase.hpp"
#include "contact.hpp"
#include "contact_geometry.hpp"
#include "contact_rewrite.hpp"
#include "laws/contact_law.hpp"
#include "lanes4.hpp"
#include "laws/contact_law_lanes.hpp"
#include "world.hpp"

namespace rods {

// World-frame vertices of every particle, flat, with a CSR offset per particle. Bounding boxes are
// not stored: boxOf() computes one from the vertices where it is needed (the pair finding, the
// narrowphase's quick rejection), so a step writes and keeps 32 bytes less per particle.
struct WorldGeometry {
  std::vector<std::int32_t> offset;  // size n + 1
  std::vector<double> vx, vy;

  // Sizes the buffers for the particles' shapes and copies the shapes' table below (call when
  // particles or shapes were added or changed).
  void layout(const World& w);
  // Per shape: vertex and edge counts, radius, 1/|e|^2 for rods (filled by layout()).
  struct ShapeInfo {
    int vertex_count, edge_count;
    double radius, inv_edge2;
    double edge_length;  // |e| of a rod's core (0 for other shapes)
    double body[4];      // body-frame vertices x0, y0, x1, y1 of a 2-vertex shape (rods, walls)
  };
  std::vector<ShapeInfo> shape_info;
  // Every shape is a rod (two vertices, one edge; walls are rods too): particle i's vertices are
  // then 2i and 2i + 1, and the narrowphase takes its rod-rod path without asking.
  bool rods_only = false;

  WorldShape shapeOf(const World& w, int i) const {
    const ShapeInfo& s = shape_info[w.particles.shape[i]];
    const int o = offset[i];
    return WorldShape{vx.data() + o, vy.data() + o, s.vertex_count, s.edge_count, s.radius, s.inv_edge2};
  }
  // Particle i's box, grown by margin / 2 beyond its sweep radius: two boxes overlap whenever the
  // shapes are within `margin` of each other. Bit for bit the box computeGeometryOf returns.
  Aabb boxOf(const World& w, int i, double margin) const {
    const int o = offset[i], end = offset[i + 1];
    const double r = shape_info[w.particles.shape[i]].radius + 0.5 * margin;
    if (end - o == 2) return rodBox(vx[o], vy[o], vx[o + 1], vy[o + 1], r);
    Aabb box{vx[o], vy[o], vx[o], vy[o]};
    for (int k = o + 1; k < end; ++k) {
      box.x0 = std::min(box.x0, vx[k]); box.y0 = std::min(box.y0, vy[k]);
      box.x1 = std::max(box.x1, vx[k]); box.y1 = std::max(box.y1, vy[k]);
    }
    return Aabb{box.x0 - r, box.y0 - r, box.x1 + r, box.y1 + r};
  }
  static Aabb rodBox(double x0, double y0, double x1, double y1, double r) {
    return Aabb{std::min(x0, x1) - r, std::min(y0, y1) - r, std::max(x0, x1) + r, std::max(y0, y1) + r};
  }
};

// Broadphase cell edge: `in_diameters` sweep diameters if > 0, else 0.7 of the longest mobile
// particle (measured: for d = 5 rods, 3.5 w cells need 27 % fewer instructions in the
// broadphase than 1 w cells; walls are not counted, they are clipped to the grid).
double broadphaseCellSize(const World& w, double in_diameters);
// The largest sweep diameter among the mobile particles' shapes (1 when there are none).
double broadphaseSweepDiameter(const World& w);

// Transforms body vertices of particles [begin, end) to world frame.
void computeGeometry(const World& w, WorldGeometry& g, int begin, int end);

// computeGeometry for one particle (the predict pass calls it per owned rod); returns its box
// grown by margin / 2 (WorldGeometry::boxOf). 2-vertex shapes, nearly every particle, read the
// flat shape table; others go through the general loop.
Aabb computeGeometryOfPolygon(const World& w, WorldGeometry& g, double margin, int i);
inline Aabb computeGeometryOf(const World& w, WorldGeometry& g, double margin, int i) {
  const ParticleStore& p = w.particles;
  const WorldGeometry::ShapeInfo& s = g.shape_info[p.shape[i]];
  if (s.vertex_count != 2) return computeGeometryOfPolygon(w, g, margin, i);
  const double c = std::cos(p.th[0][i]), sn = std::sin(p.th[0][i]);
  const double cx = p.x[0][i], cy = p.y[0][i];
  const int o = g.offset[i];
  const double r = s.radius + 0.5 * margin;
  const double x0 = cx + c * s.body[0] - sn * s.body[1], y0 = cy + sn * s.body[0] + c * s.body[1];
  const double x1 = cx + c * s.body[2] - sn * s.body[3], y1 = cy + sn * s.body[2] + c * s.body[3];
  g.vx[o] = x0;
  g.vy[o] = y0;
  g.vx[o + 1] = x1;
  g.vy[o + 1] = y1;
  return WorldGeometry::rodBox(x0, y0, x1, y1, r);
}

// Four particles' boxes, one lane each.
struct BoxLanes {
  lanes::D4 x0, y0, x1, y1;
};

// computeGeometryOf for four rods (2-vertex shapes) i[0..3] at once: the same vertices and boxes,
// bit for bit (the cosines and sines are still libm's, one call each). Four consecutive rods of
// one shape in a geometry of rods only (a band's usual block: `in_a_row`) are read and written with
// whole-vector loads and stores.
inline BoxLanes computeRodGeometryOfFour(const World& w, WorldGeometry& g, double margin, const std::int32_t* i,
                                         bool in_a_row = false) {
  using lanes::D4;
  const ParticleStore& p = w.particles;
  D4 c, sn, bx0, by0, bx1, by1, r, cx, cy;
  if (in_a_row) {
    const int i0 = i[0];
    const WorldGeometry::ShapeInfo& s = g.shape_info[p.shape[i0]];
    const D4 th = lanes::load(p.th[0].data() + i0);
    for (int k = 0; k < 4; ++k) {
      c[k] = std::cos(th[k]);
      sn[k] = std::sin(th[k]);
    }
    bx0 = lanes::splat(s.body[0]);
    by0 = lanes::splat(s.body[1]);
    bx1 = lanes::splat(s.body[2]);
    by1 = lanes::splat(s.body[3]);
    r = lanes::splat(s.radius + 0.5 * margin);
    cx = lanes::load(p.x[0].data() + i0);
    cy = lanes::load(p.y[0].data() + i0);
  } else {
    for (int k = 0; k < 4; ++k) {
      const WorldGeometry::ShapeInfo& s = g.shape_info[p.shape[i[k]]];
      c[k] = std::cos(p.th[0][i[k]]);
      sn[k] = std::sin(p.th[0][i[k]]);
      bx0[k] = s.body[0];
      by0[k] = s.body[1];
      bx1[k] = s.body[2];
      by1[k] = s.body[3];
      r[k] = s.radius + 0.5 * margin;
      cx[k] = p.x[0][i[k]];
      cy[k] = p.y[0][i[k]];
    }
  }
  const D4 x0 = cx + c * bx0 - sn * by0, y0 = cy + sn * bx0 + c * by0;
  const D4 x1 = cx + c * bx1 - sn * by1, y1 = cy + sn * bx1 + c * by1;
  if (in_a_row) {  // vertices 2 i and 2 i + 1 of rods i0..i0 + 3: eight doubles in a row
    double* vx = g.vx.data() + 2 * i[0];
    double* vy = g.vy.data() + 2 * i[0];
    lanes::store(vx, lanes::interleaveLow(x0, x1));
    lanes::store(vx + 4, lanes::interleaveHigh(x0, x1));
    lanes::store(vy, lanes::interleaveLow(y0, y1));
    lanes::store(vy + 4, lanes::interleaveHigh(y0, y1));
  } else {
    for (int k = 0; k < 4; ++k) {
      const int o = g.offset[i[k]];
      g.vx[o] = x0[k];
      g.vy[o] = y0[k];
      g.vx[o + 1] = x1[k];
      g.vy[o + 1] = y1[k];
    }
  }
  // WorldGeometry::rodBox: std::min(a, b) is (b < a) ? b : a, std::max(a, b) is (a < b) ? b : a.
  using lanes::select;
  return BoxLanes{select(x1 < x0, x1, x0) - r, select(y1 < y0, y1, y0) - r, select(x0 < x1, x1, x0) + r,
                  select(y0 < y1, y1, y0) + r};
}

// True when rods i[0..3] are consecutive particles of one shape in a geometry of rods only
// (vertex offsets 2 i): computeRodGeometryOfFour's whole-vector case. i is ascending.
inline bool rodsInARow(const World& w, const WorldGeometry& g, const std::int32_t* i) {
  const std::uint32_t* shape = w.particles.shape.data();
  return g.rods_only && i[3] - i[0] == 3 && shape[i[0]] == shape[i[1]] && shape[i[1]] == shape[i[2]] &&
         shape[i[2]] == shape[i[3]];
}

struct NarrowphaseStats {
  std::uint64_t contacts = 0;
  std::uint64_t core_crossings = 0;  // rod pairs whose core segments intersect (overlap >= w)
  double max_overlap = 0.0;
};

// Appends the feature contacts of pairs [begin, end) (id pairs, sorted) in key order. A kept pair
// list may hold pairs now out of reach: they give no contacts (rod-rod pairs by their four
// distances; pairs of other shapes are skipped first when their boxes, boxOf with margin `range`,
// do not overlap).
void narrowphase(const World& w, const WorldGeometry& g, const std::uint64_t* pairs,
                 std::size_t begin, std::size_t end, double range, std::vector<Contact>& out,
                 NarrowphaseStats& stats);

// narrowphase() into the last step's contact list, rewritten in place by a ContactRewriter: every
// contact whose key was in the old list keeps its spring (xi, as the last force pass left it),
// new keys start without one. `queue` is the rewriter's scratch. Returns true when every key
// matched at its old index and the count is unchanged: then lists indexed by contact still hold.
// Record: Contact or ContactState.
template <class Record>
bool narrowphaseInPlace(const World& w, const WorldGeometry& g, const std::uint64_t* pairs,
                        std::size_t begin, std::size_t end, double range, std::vector<Record>& contacts,
                        std::vector<SpringRecord>& queue, NarrowphaseStats& stats);

// Removes from `pairs` (id pairs, sorted; the order is kept) the rod-rod pairs whose cores are
// farther apart than their sweep radii plus `margin` along the normal or the direction of one
// core (coresSeparated). With margin = detection range + sqrt(2) skin, such a pair cannot touch
// before some vertex has moved skin / 2 along x or y (when the Verlet skin finds pairs again): a
// move of m per axis shifts a point by at most sqrt(2) m across any line. Tilted rods have boxes that overlap many neighbours they do
// not touch; this keeps them out of the kept pairs that the narrowphase tests every step. (The
// graph stepper applies the same test, rodPairSeparated, as the pairs are found.)
void dropSeparatedRodPairs(const World& w, const WorldGeometry& g, std::vector<std::uint64_t>& pairs,
                           double margin);

// dropSeparatedRodPairs' test for one pair (id_a << 32 | id_b; ids are indices): true when both
// are rods whose cores are separated by more than their radii plus margin.
inline bool rodPairSeparated(const World& w, const WorldGeometry& g, std::uint64_t pair, double margin) {
  const ParticleStore& p = w.particles;
  const int a = static_cast<int>(pair >> 32), b = static_cast<int>(static_cast<std::uint32_t>(pair));
  const WorldGeometry::ShapeInfo& sa = g.shape_info[p.shape[a]];
  const WorldGeometry::ShapeInfo& sb = g.shape_info[p.shape[b]];
  if (!(sa.edge_length > 0.0 && sb.edge_length > 0.0)) return false;
  // A hair more, so that rounding in the cross products can never drop a pair that touches.
  const double safety = 1e-9;
  const int oa = g.offset[a], ob = g.offset[b];
  const Vec2 a0(g.vx[oa], g.vy[oa]), ea(g.vx[oa + 1] - g.vx[oa], g.vy[oa + 1] - g.vy[oa]);
  const Vec2 b0(g.vx[ob], g.vy[ob]), eb(g.vx[ob + 1] - g.vx[ob], g.vy[ob + 1] - g.vy[ob]);
  const double reach = sa.radius + sb.radius + margin;
  return coresSeparated(a0, ea, sa.edge_length, b0, eb, sb.edge_length, reach + safety * (1.0 + reach));
}

// Copies tangential springs from the previous step's contacts (sorted by key) into the new ones
// (sorted by key) by a merge over both lists: no searches. Keys that vanished are dropped.
void carrySprings(const std::vector<Contact>& previous, Contact* next, std::size_t count);

// Particle i's position, velocity and angular velocity, from the scaled Gear values.
inline laws::BodyMotion bodyMotion(const ParticleStore& p, int i, double inv_dt) {
  return laws::BodyMotion{Vec2(p.x[0][i], p.y[0][i]), Vec2(p.x[1][i], p.y[1][i]) * inv_dt, p.th[1][i] * inv_dt};
}

// Evaluates the contact law on contacts [begin, end), contact k's force into forces[k] (a Contact
// list passes itself as both). With kCohesion the cohesive attraction is added in the same lanes,
// with applyCohesion's operations after the law's, so the forces are bit for bit those of
// evaluateForces then applyCohesion (the serial stepper's order).
template <bool kCohesion = false, class Law, class Record, class ForceRecord>
void evaluateForces(const World& w, const Law& law, Record* contacts, ForceRecord* forces, std::size_t begin,
                    std::size_t end) {
  const ParticleStore& p = w.particles;
  const double dt = w.params.dt;
  const double inv_dt = 1.0 / dt;
  const laws::ConstantCohesion cohesion{w.params.cohesion_force, w.params.cohesion_range, dt};
  std::size_t k = begin;
  for (; k + 4 <= end; k += 4)
    laws::applyToFourContacts<kCohesion>(law, cohesion, p, inv_dt, dt, contacts + k, forces + k);
  for (; k < end; ++k) {
    ContactState& c = contacts[k];
    const int a = c.a, b = c.b;
    const laws::BodyMotion ma = bodyMotion(p, a, inv_dt), mb = bodyMotion(p, b, inv_dt);
    const double m_eff = 1.0 / (p.inv_mass[a] + p.inv_mass[b]);
    law.apply(c, forces[k], ma, mb, m_eff, dt);
    if constexpr (kCohesion) laws::addCohesion(c, forces[k], cohesion, ma, mb);
  }
}
template <class Law>
void evaluateForces(const World& w, const Law& law, Contact* contacts, std::size_t begin, std::size_t end) {
  evaluateForces(w, law, contacts, contacts, begin, end);
}

// Adds the cohesive attraction to the forces of contacts [begin, end) (scenes with Bo > 0 only).
template <class Record, class ForceRecord>
void applyCohesion(const World& w, const Record* contacts, ForceRecord* forces, std::size_t begin, std::size_t end) {
  const ParticleStore& p = w.particles;
  const double dt = w.params.dt;
  const double inv_dt = 1.0 / dt;
  const laws::ConstantCohesion law{w.params.cohesion_force, w.params.cohesion_range, dt};
  for (std::size_t k = begin; k < end; ++k) {
    const ContactState& c = contacts[k];
    const int a = c.a, b = c.b;
    const laws::BodyMotion ma = bodyMotion(p, a, inv_dt), mb = bodyMotion(p, b, inv_dt);
    laws::addCohesion(c, forces[k], law, ma, mb);
  }
}
inline void applyCohesion(const World& w, Contact* contacts, std::size_t begin, std::size_t end) {
  applyCohesion(w, contacts, contacts, begin, end);
}

// Sums contact forces into the particles' accumulators in contact-key order (deterministic).
void gatherForces(ParticleStore& p, const Contact* contacts, std::size_t count);

// The scatter that gatherForces and forceAndGather share: zero the accumulators, then add each
// contact's force to a and its opposite to b, in list order.
inline void clearForceSums(ParticleStore& p) {
  std::fill(p.fx.begin(), p.fx.end(), 0.0);
  std::fill(p.fy.begin(), p.fy.end(), 0.0);
  std::fill(p.tau.begin(), p.tau.end(), 0.0);
  std::fill(p.contact_count.begin(), p.contact_count.end(), 0);
}
inline void addContactForce(ParticleStore& p, int a, int b, const ContactForce& f) {
  p.contact_count[a] += p.contact_count[a] < 65535;  // saturating, without a branch
  p.contact_count[b] += p.contact_count[b] < 65535;
  p.fx[a] += f.fx;
  p.fy[a] += f.fy;
  p.tau[a] += f.tau_a;
  p.fx[b] -= f.fx;
  p.fy[b] -= f.fy;
  p.tau[b] += f.tau_b;
}

// forceAndGather's loop, with or without keeping the forces (a test per contact less).
template <bool kCohesion, bool kKeep, class Law>
void forceAndGatherLoop(World& w, const Law& law, ContactState* contacts, std::size_t count, ContactForce* kept) {
  ParticleStore& p = w.particles;
  const double dt = w.params.dt;
  const double inv_dt = 1.0 / dt;
  const laws::ConstantCohesion cohesion{w.params.cohesion_force, w.params.cohesion_range, dt};
  clearForceSums(p);
  std::size_t k = 0;
  for (; k + 4 <= count; k += 4) {  // four laws side by side, then their sums in list order
    const laws::ForceLanes f = laws::applyToFourContacts<kCohesion>(law, cohesion, p, inv_dt, dt, contacts + k);
    for (int j = 0; j < 4; ++j) {
      const ContactForce fj{f.fx[j], f.fy[j], f.tau_a[j], f.tau_b[j]};
      if constexpr (kKeep) kept[k + j] = fj;
      addContactForce(p, contacts[k + j].a, contacts[k + j].b, fj);
    }
  }
  for (; k < count; ++k) {
    ContactState& c = contacts[k];
    const int a = c.a, b = c.b;
    const laws::BodyMotion ma = bodyMotion(p, a, inv_dt), mb = bodyMotion(p, b, inv_dt);
    const double m_eff = 1.0 / (p.inv_mass[a] + p.inv_mass[b]);
    ContactForce f;
    law.apply(c, f, ma, mb, m_eff, dt);
    if constexpr (kCohesion) laws::addCohesion(c, f, cohesion, ma, mb);
    if constexpr (kKeep) kept[k] = f;
    addContactForce(p, a, b, f);
  }
}

// One pass for a whole key-ordered contact list (the one-band graph step): each contact's law,
// then its cohesion (kCohesion), then its sum into the particles, with the operations of
// evaluateForces, applyCohesion and gatherForces in their order, so the particles' forces are
// bit for bit theirs. No force is stored unless `kept` (output) is given: contact k's goes to
// kept[k].
template <bool kCohesion, class Law>
void forceAndGather(World& w, const Law& law, ContactState* contacts, std::size_t count, ContactForce* kept) {
  if (kept)
    forceAndGatherLoop<kCohesion, true>(w, law, contacts, count, kept);
  else
    forceAndGatherLoop<kCohesion, false>(w, law, contacts, count, kept);
}

}  // namespace rods
