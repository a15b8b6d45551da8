#include "graph_stepper.hpp"

#include <tbb/flow_graph.h>
#include <tbb/global_control.h>
#include <tbb/info.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstddef>
#include <limits>
#include <memory>
#include <sstream>
#include <stdexcept>
#include <utility>

#include "array_slack.hpp"
#include "step_kernels.hpp"

// ThreadSanitizer cannot see the synchronisation inside the (uninstrumented) TBB library. Under
// TSan every node therefore acquires its predecessors' tokens before its body and releases its
// own after it: TSan then checks our data accesses against exactly the graph's edges, so a
// missing edge shows up as a race. Compiles to nothing otherwise.
#if defined(__SANITIZE_THREAD__)
#define RODS_TSAN 1
#elif defined(__has_feature)
#if __has_feature(thread_sanitizer)
#define RODS_TSAN 1
#endif
#endif
#ifdef RODS_TSAN
#include <sanitizer/tsan_interface.h>
#define RODS_NO_TSAN __attribute__((no_sanitize("thread")))
#else
#define RODS_NO_TSAN
#endif

namespace rods {

namespace {

using Node = tbb::flow::continue_node<tbb::flow::continue_msg>;
// A node run at once by the thread that completes its last predecessor, without a task of its
// own (oneTBB's lightweight policy): the joins, and each band chain's nodes after the one that
// claimed the band, so the chain stays on that thread. The nodes that must run beside each
// other (predict, bin, broadphase, gather) stay ordinary: a node's lightweight successors would
// run one after another on its thread. (Measured with the copy that bin() no longer makes:
// 0.99-1.00x in bench_step, bench/README.md; kept because a chain then stays on its thread by
// construction, not by the scheduler's choice.)
using Inline = tbb::flow::continue_node<tbb::flow::continue_msg, tbb::flow::lightweight>;
using laws::CundallStrack;
using laws::NoFriction;

// Everything one band owns. Particles are owned by the band of their box's lower edge.
struct Band {
  int row0 = 0, row1 = 0;
  std::vector<std::int32_t> owned;       // particles owned at the start of the step (ascending)
  std::vector<std::int32_t> owned_next;  // particles owned after predict (ascending)
  std::vector<std::int32_t> far_movers;  // moved by more than one band (assignNextBands)
  std::vector<std::int32_t> members;     // walls + owned_next of this band and the one below
  CellPairFinder finder;
  std::vector<std::uint64_t> pairs;
  std::vector<ContactState> contacts;  // key-sorted: pairs are sorted, features come in key order
  // The force pass's force of each contact: every step with several bands (the gather reads it),
  // with one band only on the steps that keep them for output (forces_kept).
  std::vector<ContactForce> forces;
  NarrowphaseStats stats;
  // Incidence of the band's contacts, in key order: per owned particle ("own") and per particle
  // of the band below ("low"); entries are contact index * 2 + (particle is b).
  std::vector<std::int32_t> own_start, own_ref, low_start, low_ref;
  std::vector<std::int32_t> endpoint_code;  // scratch of narrow(): list and slot per endpoint
  std::vector<SpringRecord> rewrite_queue;  // scratch of narrow(): old contacts written over before read
  // The narrowphase rewrites `contacts` in place and carries the springs of the keys it finds
  // again. While the pairs are kept and it finds exactly the last step's keys (most steps of a
  // slow deposition), the incidence lists still hold too: no rebuild, no lookup.
  bool same_contacts = false;
  std::int32_t bad_particle = -1;  // non-finite or outside the box after predict
  double max_move = 0;             // largest vertex displacement of an owned particle since the pairs were found
  bool left_domain = false;        // a box outside the layout's domain: lay out again
  double kinetic_energy = 0, kinetic_rotational = 0;  // analysis node
  std::uint64_t contacts_in_range = 0, rod_pairs = 0, wall_pairs = 0;
};

}  // namespace

struct GraphStepper::Impl {
  World& w;
  // The state's contacts in key order, merged from the bands on demand (contacts()): current
  // while `merged_current`, which a step ends. A rebuild takes its springs from here.
  ContactList merged;
  bool merged_current = true;
  // contacts() was asked for: keep the copy's memory for the next call. Otherwise the copy a
  // layout read (the history, or the bands' contacts before a new layout) is freed by the step.
  bool merged_asked = false;
  // This step's contact forces are kept for contacts(): always, unless opt.forces_on_request
  // and one band, where only the steps after recordForcesOfNextStep() keep them.
  bool forces_kept = true;
  bool keep_next = false;
  GraphOptions opt;
  SceneFeatures features;
  BandLayout layout;
  double cell = 1.0;
  double max_box_height = 1.0;
  bool has_box = false;
  Aabb box_limits{0, 0, 0, 0};
  Aabb domain{0, 0, 0, 0};
  WorldGeometry geometry;
  std::vector<Band> bands;
  std::vector<std::int32_t> walls;
  std::vector<std::int32_t> band_of, slot_of;  // several bands: each particle's band and slot in it
  // The Verlet skin: candidate pairs are found with boxes grown by skin / 2 on each side and kept
  // (with the ownership of particles by bands) until some vertex has moved skin / 2 since.
  double skin = 0.0;
  bool pairs_current = false;          // the bands' pairs hold for the particles as they are
  bool find_pairs = true;              // this step's decision, taken once every predict is done
  std::uint64_t pair_findings = 0;
  std::vector<std::int32_t> next_band;  // each particle's band after predict, on steps that find pairs
  std::vector<double> ref_x, ref_y, ref_th;  // each particle's pose when its pairs were found
  std::vector<double> vertex_reach;     // per shape: the farthest vertex from the centre
  // The springs by owner particle (its mobile end), for the steps that find pairs: contacts may
  // then move from one band's list to another's. Taken from the bands' contacts before their
  // narrowphase, or after a layout from `merged` (then `springs_from_merged`). With one band
  // the in-place narrowphase finds every spring by its merge (its list holds every contact), so
  // only a layout fills them.
  std::vector<std::int32_t> spring_begin, spring_count;
  std::vector<SpringRecord> owned_springs;
  bool springs_from_merged = false;
  bool springs_indexed = false;  // this step's springs() passes read owned_springs
  // One band (one thread): its list is the whole contact list in key order, so the gather is the
  // serial scatter and the narrowphase's merge carries every spring.
  bool oneBand() const { return bands.size() == 1; }
  std::unique_ptr<tbb::global_control> allow_oversubscription;  // threads > cores (tests)
  tbb::task_arena arena;
  std::unique_ptr<tbb::flow::graph> graph;
  std::unique_ptr<tbb::flow::broadcast_node<tbb::flow::continue_msg>> start;
  struct NodeRef {
    std::unique_ptr<tbb::flow::graph_node> owner;
    tbb::flow::sender<tbb::flow::continue_msg>* out;
    tbb::flow::receiver<tbb::flow::continue_msg>* in;
  };
  std::vector<NodeRef> nodes;
  std::vector<std::string> names;
  std::vector<std::vector<int>> preds;    // node index -> predecessor node indices (-1: start)
  std::unique_ptr<char[]> tokens;         // one address per node (TSan annotations only)
  char start_token = 0;
  int laid_out_for = -1;
  int thread_count = 1;  // the arena's slots
  int laid_out_band_target = 0;  // targetBands() when laid out
  int targetBands() const {
    const int most = std::max(1, opt.bands_per_thread * thread_count);
    if (opt.min_particles_per_band <= 0) return most;
    return std::clamp(w.particles.mobileCount() / opt.min_particles_per_band, 1, most);
  }
  bool relayout_wanted = false;
  // The particles a band owns in this step, after predict: owned_next when the pairs were found
  // again (bin() sorted them into bands anew), otherwise those it owned before.
  const std::vector<std::int32_t>& ownedNow(const Band& band) const {
    return find_pairs ? band.owned_next : band.owned;
  }
  // Cache affinity: a band's data stays on one core. The predict nodes, the broadphase nodes
  // (behind the `binned` join with several bands; with their narrowphase, springs and force) and
  // the gather nodes (behind the `forced` join; with their correct and analysis; with one band
  // the correct nodes) are interchangeable: each claims one band, preferring its thread's own bands (arena slot s owns bands s, s + T,
  // s + 2T, ... of T threads), so that a band's whole step runs on one core, step after step.
  // The ownership is fixed: a thread that takes another's band (it was free first) does not
  // make it its own. Which thread does a band's work does not change its results.
  struct BandClaims {
    std::unique_ptr<std::atomic<bool>[]> taken;  // per band, this step
    std::size_t bands = 0;
    void reset(std::size_t band_count) {
      bands = band_count;
      taken = std::make_unique<std::atomic<bool>[]>(bands);
      clear();
    }
    void clear() {  // before every step
      for (std::size_t b = 0; b < bands; ++b) taken[b].store(false, std::memory_order_relaxed);
    }
  };
  BandClaims predict_claims, contact_claims, gather_claims;
  std::vector<int> contact_band;   // broadphase node k's band this step (narrowphase/k, springs/k, force/k)
  std::vector<int> finish_band;    // gather node k's band this step (correct/k, analysis/k); one band: correct/k's
  int claimBand(BandClaims& claims);

  Impl(World& world, const GraphOptions& o, int threads) : w(world), opt(o) {
    if (threads > tbb::info::default_concurrency())
      allow_oversubscription = std::make_unique<tbb::global_control>(
          tbb::global_control::max_allowed_parallelism, static_cast<std::size_t>(threads));
    arena.initialize(threads);
    thread_count = std::max(1, threads);
  }

  // ---- layout and ownership -------------------------------------------------------------
  void rebuild();
  bool appendParticles();
  void sizeSkinBuffers();
  void decidePairFinding();
  Aabb grow(const Aabb& b) const {
    const double g = 0.5 * skin;
    return Aabb{b.x0 - g, b.y0 - g, b.x1 + g, b.y1 + g};
  }
  bool inDomain(const Aabb& box) const {
    return box.y1 <= domain.y1 && box.y0 >= domain.y0 && box.x0 >= domain.x0 && box.x1 <= domain.x1;
  }
  // Predict's check of particle i and its box: not finite, or its centre outside the walls' box.
  bool badAfterPredict(std::int32_t i, const Aabb& box) const {
    const ParticleStore& p = w.particles;
    const double cx = p.x[0][i], cy = p.y[0][i];
    // Inside the (finite) domain means finite too: the four isfinite tests only for the rest.
    const bool finite = inDomain(box) || (std::isfinite(box.x0) && std::isfinite(box.y0) &&
                                          std::isfinite(box.x1) && std::isfinite(box.y1));
    return !finite || (has_box && (cx < box_limits.x0 || cx > box_limits.x1 || cy < box_limits.y0));
  }
  void assignNextBands();
  void importSprings();
  template <class ForEachContact>
  void bucketSprings(ForEachContact&& each);
  void mergeContacts();
  template <class Integrator, class Tangential, bool kCohesion>
  void buildGraph(const Integrator& integrator);
  void buildGraphForScene();

  // ---- stages ------------------------------------------------------------------------------
  template <class Integrator>
  void predict(int b);
  void bin(int b);
  void broadphase(int b);
  void narrow(int b);
  void springs(int b);
  template <class Tangential, bool kCohesion>
  void force(int b, const laws::ContactLaw<Tangential>& law);
  void gather(int b);
  template <class Integrator>
  void correct(int b, const Integrator& integrator);
  void analysis(int b);

  std::vector<std::function<void()>> bodies;

  // Runs node `self` (under TSan: after acquiring the start and its predecessors' tokens).
  void runNode(int self) {
#ifdef RODS_TSAN
    __tsan_acquire(&start_token);  // the graph was built before the step started
    for (int p : preds[self]) __tsan_acquire(p < 0 ? &start_token : &tokens[p]);
#endif
    bodies[self]();
#ifdef RODS_TSAN
    __tsan_release(&tokens[self]);
#endif
  }
  template <class NodeType = Node>
  int add(const std::string& name, std::function<void()> body) {
    const int self = static_cast<int>(nodes.size());
    names.push_back(name);
    preds.emplace_back();
    bodies.push_back(std::move(body));
    // The wrapper is not instrumented: it only forwards to runNode, which orders itself.
    auto node = std::make_unique<NodeType>(
        *graph, [this, self](const tbb::flow::continue_msg&) RODS_NO_TSAN { runNode(self); });
    NodeType* raw = node.get();
    nodes.push_back(NodeRef{std::move(node), raw, raw});
    return self;
  }
  void edge(int from, int to) {
    tbb::flow::make_edge(*nodes[from].out, *nodes[to].in);
    preds[to].push_back(from);
  }
  void edgeFromStart(int to) {
    tbb::flow::make_edge(*start, *nodes[to].in);
    preds[to].push_back(-1);
  }
};

// ---------------------------------------------------------------------------------------------
// Layout

void GraphStepper::Impl::rebuild() {
  ParticleStore& p = w.particles;
  const int n = p.size();
  const double range = w.params.detectionRange();
  geometry.layout(w);
  computeGeometry(w, geometry, 0, n);
  auto box = [&](int i) { return geometry.boxOf(w, i, range); };
  walls.clear();
  for (int i = 0; i < p.first_mobile; ++i) walls.push_back(i);

  max_box_height = 0.0;
  for (int i = p.first_mobile; i < n; ++i)
    max_box_height = std::max(max_box_height, 2.0 * w.shapes[p.shape[i]].boundingRadius() + range);
  cell = broadphaseCellSize(w, opt.cell_size);
  skin = opt.skin * broadphaseSweepDiameter(w);
  const double band_reach = max_box_height + skin;  // the tallest grown box

  // The box, if walls bound the scene: particles must stay inside its x-range and above its floor.
  has_box = !walls.empty();
  if (has_box) {
    box_limits = box(0);
    for (int i : walls) {
      const Aabb b = box(i);
      box_limits = Aabb{std::min(box_limits.x0, b.x0), std::min(box_limits.y0, b.y0),
                        std::max(box_limits.x1, b.x1), std::max(box_limits.y1, b.y1)};
    }
  }
  // The domain covers the mobile particles with room to move; the walls are clipped to it.
  Aabb m{0, 0, 1, 1};
  if (p.mobileCount() > 0) {
    m = box(p.first_mobile);
    for (int i = p.first_mobile + 1; i < n; ++i) {
      const Aabb b = box(i);
      m = Aabb{std::min(m.x0, b.x0), std::min(m.y0, b.y0), std::max(m.x1, b.x1), std::max(m.y1, b.y1)};
    }
  }
  const double pad = 2.0 * band_reach + 2.0 * cell;
  domain = Aabb{m.x0 - pad, m.y0 - pad, m.x1 + pad, m.y1 + pad};
  if (has_box) {  // nothing moves outside the walls: no need to cover more than the box
    domain.x0 = std::max(domain.x0, box_limits.x0);
    domain.x1 = std::min(domain.x1, box_limits.x1);
    domain.y0 = std::max(domain.y0, box_limits.y0);
  }
  std::vector<double> box_y0;
  box_y0.reserve(p.mobileCount());
  for (int i = p.first_mobile; i < n; ++i) box_y0.push_back(grow(box(i)).y0);
  laid_out_band_target = targetBands();
  layout = BandLayout::make(domain, cell, band_reach, laid_out_band_target, box_y0);

  bands.assign(layout.bandCount(), Band{});
  if (oneBand()) {  // only the incidence lists of several bands look particles up
    std::vector<std::int32_t>().swap(band_of);
    std::vector<std::int32_t>().swap(slot_of);
  } else {
    band_of.assign(n, -1);
    slot_of.assign(n, -1);
  }
  for (int b = 0; b < layout.bandCount(); ++b) {
    bands[b].row0 = layout.row0(b);
    bands[b].row1 = layout.row1(b);
  }
  for (int i = p.first_mobile; i < n; ++i) {
    bands[layout.bandOfY(grow(box(i)).y0)].owned.push_back(i);
  }
  sizeSkinBuffers();
  importSprings();
  laid_out_for = n;
  relayout_wanted = false;
  buildGraphForScene();
}

// Particles appended since the last layout (the feed) join the band of their position without
// rebuilding the graph, as long as they fit the layout: mobile, of a shape already laid out, and
// inside the domain. Returns false when a full rebuild is needed.
bool GraphStepper::Impl::appendParticles() {
  ParticleStore& p = w.particles;
  const int n_old = laid_out_for, n = p.size();
  if (n_old < 0 || n <= n_old || static_cast<int>(geometry.shape_info.size()) != static_cast<int>(w.shapes.size()))
    return false;
  if (targetBands() != laid_out_band_target) return false;  // grown into more bands
  for (int i = n_old; i < n; ++i)
    if (p.isFixed(i) || 2.0 * w.shapes[p.shape[i]].boundingRadius() + w.params.detectionRange() > max_box_height)
      return false;
  geometry.layout(w);
  computeGeometry(w, geometry, n_old, n);
  const double range = w.params.detectionRange();
  for (int i = n_old; i < n; ++i) {
    const Aabb b = geometry.boxOf(w, i, range);
    if (b.y0 < domain.y0 || b.y1 > domain.y1 || b.x0 < domain.x0 || b.x1 > domain.x1) return false;
  }
  if (!oneBand()) {
    band_of.resize(n, -1);
    slot_of.resize(n, -1);
  }
  if (springs_from_merged) {  // otherwise the next step that reads them indexes them anew
    spring_begin.resize(n, 0);
    spring_count.resize(n, 0);
  }
  for (int i = n_old; i < n; ++i) {
    bands[layout.bandOfY(grow(geometry.boxOf(w, i, range)).y0)].owned.push_back(i);  // the newest index: the list stays ascending
  }
  sizeSkinBuffers();
  laid_out_for = n;
  return true;
}

// New particles or a new layout: the pairs are found again at the next step.
void GraphStepper::Impl::sizeSkinBuffers() {
  const ParticleStore& p = w.particles;
  const int n = p.size();
  next_band.resize(n, -1);
  for (int b = 0; b < static_cast<int>(bands.size()); ++b)
    for (const std::int32_t i : bands[b].owned) next_band[i] = b;
  ref_x.resize(n, 0.0);
  ref_y.resize(n, 0.0);
  ref_th.resize(n, 0.0);
  vertex_reach.resize(w.shapes.size());
  for (std::size_t k = 0; k < w.shapes.size(); ++k)
    vertex_reach[k] = w.shapes[k].boundingRadius() - w.shapes[k].radius;
  pairs_current = false;
  if (!oneBand()) {  // the bands stream through parts of these arrays on several cores
    w.particles.keepSlackAfterArrays();
    for (std::vector<double>* v : {&geometry.vx, &geometry.vy, &ref_x, &ref_y, &ref_th}) keepSlackAfter(*v);
    for (std::vector<std::int32_t>* v : {&geometry.offset, &next_band, &band_of, &slot_of}) keepSlackAfter(*v);
  }
}

// Once every predict is done: a vertex that moved skin / 2 may have left its grown box, so the
// pairs are found again (a global decision: the same steps for any thread count and layout).
void GraphStepper::Impl::decidePairFinding() {
  double moved = 0.0;
  for (const Band& b : bands) moved = std::max(moved, b.max_move);
  // A hair below skin / 2, so that rounding in the boxes cannot matter.
  find_pairs = !pairs_current || !(moved < 0.5 * skin * (1.0 - 1e-9));
  if (find_pairs) ++pair_findings;
  if (find_pairs && !oneBand()) assignNextBands();
  pairs_current = true;
  // The bands still hold the last step's contacts, with the springs its force pass left.
  springs_indexed = find_pairs && features.friction && (springs_from_merged || !oneBand());
  if (springs_indexed && !springs_from_merged)
    bucketSprings([&](auto&& f) {
      for (const Band& band : bands)
        for (const ContactState& c : band.contacts) f(c);
    });
  springs_from_merged = false;
  if (!springs_indexed && oneBand()) {  // only a new layout fills them again
    std::vector<std::int32_t>().swap(spring_begin);
    std::vector<std::int32_t>().swap(spring_count);
    std::vector<SpringRecord>().swap(owned_springs);
  }
}

// A step that finds pairs again, with more than one band: each particle's band is the one whose
// rows hold the lower edge of its grown box (predict's box, boxOf with the detection range), and
// those that moved by more than one band are listed for bin(). A particle that predict found bad
// stays in its band (the step reports it). Serial: it runs about once in a hundred steps or less.
void GraphStepper::Impl::assignNextBands() {
  const double range = w.params.detectionRange();
  for (int b = 0; b < static_cast<int>(bands.size()); ++b) {
    Band& band = bands[b];
    band.far_movers.clear();
    for (const std::int32_t i : band.owned) {
      const Aabb box = geometry.boxOf(w, i, range);
      const int nb = badAfterPredict(i, box) ? b : layout.bandOfY(grow(box).y0);
      next_band[i] = nb;
      if (nb < b - 1 || nb > b + 1) band.far_movers.push_back(i);
    }
  }
}

void GraphStepper::Impl::importSprings() {
  bucketSprings([&](auto&& f) {
    for (const ContactState& c : merged) f(c);
  });
  springs_from_merged = true;
}

// Buckets the springs of the contacts that each(f) visits by their owner, keeping their order.
template <class ForEachContact>
void GraphStepper::Impl::bucketSprings(ForEachContact&& each) {
  const ParticleStore& p = w.particles;
  const int n = p.size();
  spring_begin.assign(n, 0);
  spring_count.assign(n, 0);
  owned_springs.clear();
  if (!features.friction) return;
  auto owner = [&](const ContactState& c) { return c.a >= p.first_mobile ? c.a : c.b; };
  each([&](const ContactState& c) { ++spring_count[owner(c)]; });
  int sum = 0;
  for (int i = 0; i < n; ++i) {
    spring_begin[i] = sum;
    sum += spring_count[i];
  }
  owned_springs.resize(sum);
  std::vector<int>& fill = spring_count;  // cursors from each list's start, restored below
  for (int i = 0; i < n; ++i) fill[i] = spring_begin[i];
  each([&](const ContactState& c) { owned_springs[fill[owner(c)]++] = {c.key, c.xi_x, c.xi_y}; });
  for (int i = 0; i < n; ++i) spring_count[i] = fill[i] - spring_begin[i];
}

void GraphStepper::Impl::mergeContacts() {
  if (merged_current) return;
  std::size_t total = 0;
  for (const Band& b : bands) total += b.contacts.size();
  merged.clear();
  merged.reserve(total);
  // Without kept forces (a step that did not keep them, or a layout before any step) the
  // forces read NaN: only the geometry and the springs are the state's.
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const ContactForce unknown{nan, nan, nan, nan};
  for (const Band& b : bands) {
    const bool with_forces = b.forces.size() == b.contacts.size() && forces_kept;
    for (std::size_t k = 0; k < b.contacts.size(); ++k)
      merged.emplace_back(b.contacts[k], with_forces ? b.forces[k] : unknown);
  }
  std::sort(merged.begin(), merged.end(), [](const Contact& x, const Contact& y) { return x.key < y.key; });
  merged_current = true;
}

// ---------------------------------------------------------------------------------------------
// Stages

namespace {

// Calls f(begin, end) for each run of consecutive indices in sorted[s0, s1): the integrator's
// range forms then work on contiguous memory (a band's particles are mostly consecutive).
template <class F>
void forEachIndexRun(const std::vector<std::int32_t>& sorted, std::size_t s0, std::size_t s1, F&& f) {
  if (s1 > s0 && std::size_t(sorted[s1 - 1] - sorted[s0]) == s1 - 1 - s0) {
    f(sorted[s0], sorted[s1 - 1] + 1);  // ascending without gaps: one run (one band's usual case)
    return;
  }
  std::size_t s = s0;
  while (s < s1) {
    std::size_t e = s + 1;
    while (e < s1 && sorted[e] == sorted[e - 1] + 1) ++e;
    f(sorted[s], sorted[e - 1] + 1);
    s = e;
  }
}

}  // namespace

template <class Integrator>
void GraphStepper::Impl::predict(int b) {
  Band& band = bands[b];
  ParticleStore& p = w.particles;
  const double range = w.params.detectionRange();
  band.bad_particle = -1;
  band.left_domain = false;
  double max_move = 0.0;
  // In chunks that stay in cache between the integrator's pass and the per-particle pass.
  constexpr std::size_t kChunk = 256;
  for (std::size_t s0 = 0; s0 < band.owned.size(); s0 += kChunk) {
    const std::size_t s1 = std::min(band.owned.size(), s0 + kChunk);
    forEachIndexRun(band.owned, s0, s1, [&](int begin, int end) {
      predictRange<Integrator>(p.x, begin, end);
      predictRange<Integrator>(p.y, begin, end);
      predictRange<Integrator>(p.th, begin, end);
    });
    // After the geometry: the checks that stop the step. (The next band of each particle is
    // assigned only on the steps that find pairs, assignNextBands.)
    auto place = [&](std::int32_t i, const Aabb& box) {
      if (badAfterPredict(i, box)) {
        if (band.bad_particle < 0) band.bad_particle = i;
        return;
      }
      // Outside the domain the cells clamp (still correct) but the bands lose their balance.
      band.left_domain |= !inDomain(box);
    };
    std::size_t s = s0;
    if (geometry.rods_only) {  // four rods at a time, the same operations per lane
      using lanes::D4;
      using lanes::select;
      D4 most = lanes::splat(0.0);
      for (; s + 4 <= s1; s += 4) {
        const std::int32_t* i = band.owned.data() + s;
        const bool in_a_row = rodsInARow(w, geometry, i);
        const BoxLanes box = computeRodGeometryOfFour(w, geometry, range, i, in_a_row);
        D4 cx, cy, th, ref_cx, ref_cy, ref_angle, reach;
        if (in_a_row) {
          const int i0 = i[0];
          cx = lanes::load(p.x[0].data() + i0);
          cy = lanes::load(p.y[0].data() + i0);
          th = lanes::load(p.th[0].data() + i0);
          ref_cx = lanes::load(ref_x.data() + i0);
          ref_cy = lanes::load(ref_y.data() + i0);
          ref_angle = lanes::load(ref_th.data() + i0);
          reach = lanes::splat(vertex_reach[p.shape[i0]]);
        } else {
          for (int k = 0; k < 4; ++k) {
            cx[k] = p.x[0][i[k]];
            cy[k] = p.y[0][i[k]];
            th[k] = p.th[0][i[k]];
            ref_cx[k] = ref_x[i[k]];
            ref_cy[k] = ref_y[i[k]];
            ref_angle[k] = ref_th[i[k]];
            reach[k] = vertex_reach[p.shape[i[k]]];
          }
        }
        // The scalar loop's move: std::max(|dx|, |dy|) + reach |dtheta|, std::max(a, b) as (a < b) ? b : a.
        const D4 dx = lanes::abs(cx - ref_cx), dy = lanes::abs(cy - ref_cy);
        const D4 move = select(dx < dy, dy, dx) + reach * lanes::abs(th - ref_angle);
        most = select(most < move, move, most);  // std::max(most, move)
        const lanes::M4 in_domain = (box.y1 <= lanes::splat(domain.y1)) & (box.y0 >= lanes::splat(domain.y0)) &
                                    (box.x0 >= lanes::splat(domain.x0)) & (box.x1 <= lanes::splat(domain.x1));
        lanes::M4 to_check = ~in_domain;
        if (has_box)
          to_check |= (cx < lanes::splat(box_limits.x0)) | (cx > lanes::splat(box_limits.x1)) |
                      (cy < lanes::splat(box_limits.y0));
        if (!lanes::any(to_check)) continue;  // the usual case: nothing to record
        for (int k = 0; k < 4; ++k) place(i[k], Aabb{box.x0[k], box.y0[k], box.x1[k], box.y1[k]});
      }
      for (int k = 0; k < 4; ++k) max_move = std::max(max_move, most[k]);  // max is exact in any order
    }
    for (; s < s1; ++s) {
      const std::int32_t i = band.owned[s];
      const Aabb box = computeGeometryOf(w, geometry, range, i);
      const double cx = p.x[0][i], cy = p.y[0][i];
      // How far any vertex can have moved in x or y since the pairs were found.
      const double move = std::max(std::abs(cx - ref_x[i]), std::abs(cy - ref_y[i])) +
                          vertex_reach[p.shape[i]] * std::abs(p.th[0][i] - ref_th[i]);
      max_move = std::max(max_move, move);
      place(i, box);
    }
  }
  band.max_move = std::isfinite(max_move) ? max_move : INFINITY;
}

int GraphStepper::Impl::claimBand(BandClaims& claims) {
  const int bands_n = static_cast<int>(bands.size());
  auto take = [&](int b) {
    return !claims.taken[b].load(std::memory_order_relaxed) && !claims.taken[b].exchange(true);
  };
  const int slot = tbb::this_task_arena::current_thread_index();
  if (slot >= 0 && slot < thread_count)
    for (int b = slot; b < bands_n; b += thread_count)
      if (take(b)) return b;
  // As many claiming nodes as bands, each taking one: a band is always left for this node.
  for (int b = 0; b < bands_n; ++b)
    if (take(b)) return b;
  throw std::logic_error("graph stepper: more claiming nodes than bands");
}

void GraphStepper::Impl::bin(int b) {
  Band& band = bands[b];
  if (!find_pairs) return;  // the pairs are kept, and with them who owns what (ownedNow)
  band.owned_next.clear();
  // Each source list is ascending: merge them as they are appended (sorting only the rare jumpers).
  for (int nb = std::max(0, b - 1); nb <= std::min(layout.bandCount() - 1, b + 1); ++nb) {
    const std::size_t mid = band.owned_next.size();
    for (const std::int32_t i : bands[nb].owned)
      if (next_band[i] == b) band.owned_next.push_back(i);
    std::inplace_merge(band.owned_next.begin(), band.owned_next.begin() + static_cast<std::ptrdiff_t>(mid),
                       band.owned_next.end());
  }
  const std::size_t mid = band.owned_next.size();
  for (const Band& other : bands)  // rare: particles that jumped over a whole band
    for (const std::int32_t i : other.far_movers)
      if (next_band[i] == b) band.owned_next.push_back(i);
  if (band.owned_next.size() > mid) {
    std::sort(band.owned_next.begin() + static_cast<std::ptrdiff_t>(mid), band.owned_next.end());
    std::inplace_merge(band.owned_next.begin(), band.owned_next.begin() + static_cast<std::ptrdiff_t>(mid),
                       band.owned_next.end());
  }
  const ParticleStore& p = w.particles;
  for (std::size_t s = 0; s < band.owned_next.size(); ++s) {
    const std::int32_t i = band.owned_next[s];
    if (!oneBand()) {
      slot_of[i] = static_cast<int>(s);
      band_of[i] = b;
    }
    ref_x[i] = p.x[0][i];
    ref_y[i] = p.y[0][i];
    ref_th[i] = p.th[0][i];
  }
}

void GraphStepper::Impl::broadphase(int b) {
  if (!find_pairs) return;
  Band& band = bands[b];
  band.members.assign(walls.begin(), walls.end());
  const std::vector<std::int32_t>& own = band.owned_next;
  if (b > 0) {
    const std::vector<std::int32_t>& low = bands[b - 1].owned_next;
    const std::size_t base = band.members.size();
    band.members.resize(base + low.size() + own.size());
    std::merge(low.begin(), low.end(), own.begin(), own.end(), band.members.begin() + base);
  } else {
    band.members.insert(band.members.end(), own.begin(), own.end());
  }
  band.pairs.clear();
  // Rod pairs too far apart to touch before the next finding are left out as they are found
  // (dropSeparatedRodPairs' test), so the list holds only what the narrowphase will test.
  const double margin = w.params.detectionRange() + std::sqrt(2.0) * skin;
  const double range = w.params.detectionRange();
  auto box = [&](int i) { return geometry.boxOf(w, i, range); };
  band.finder.findPairsIf(layout.grid, band.row0, band.row1, box, 0.5 * skin, band.members.data(),
                          band.members.size(), w.particles.id.data(), w.particles.first_mobile, band.pairs,
                          [&](std::uint64_t pair) { return !rodPairSeparated(w, geometry, pair, margin); });
}

void GraphStepper::Impl::narrow(int b) {
  Band& band = bands[b];
  const int first_mobile = w.particles.first_mobile;
  band.stats = NarrowphaseStats{};
  const bool same_keys = narrowphaseInPlace(w, geometry, band.pairs.data(), 0, band.pairs.size(),
                                            w.params.detectionRange(), band.contacts, band.rewrite_queue,
                                            band.stats);
  // Ownership (the slots below) changes only when pairs are found; then the lists are built anew.
  band.same_contacts = same_keys && !find_pairs;
  // One band (one thread): the gather scatters in list order, which is key order; no lists.
  if (band.same_contacts || oneBand()) return;
  // Incidence lists by counting sort; contacts are visited in key order, so every particle's
  // list is key-ordered.
  const std::size_t n_own = ownedNow(band).size();
  const std::size_t n_low = b > 0 ? ownedNow(bands[b - 1]).size() : 0;
  band.own_start.assign(n_own + 1, 0);
  band.low_start.assign(n_low + 1, 0);
  // One pass looks up each endpoint's list and slot (random reads) and keeps the code; the fill
  // pass then reads the codes in order. Code: slot * 2 + (owned by the band below), -1 for walls.
  band.endpoint_code.resize(2 * band.contacts.size());
  for (std::size_t k = 0; k < band.contacts.size(); ++k) {
    const ContactState& c = band.contacts[k];
    for (int side = 0; side < 2; ++side) {
      const std::int32_t i = side == 0 ? c.a : c.b;
      std::int32_t code = -1;
      if (i >= first_mobile) {
        const bool low = band_of[i] != b;
        code = 2 * slot_of[i] + (low ? 1 : 0);
        ++(low ? band.low_start : band.own_start)[slot_of[i] + 1];
      }
      band.endpoint_code[2 * k + side] = code;
    }
  }
  for (std::size_t s = 0; s < n_own; ++s) band.own_start[s + 1] += band.own_start[s];
  for (std::size_t s = 0; s < n_low; ++s) band.low_start[s + 1] += band.low_start[s];
  band.own_ref.resize(band.own_start.back());
  band.low_ref.resize(band.low_start.back());
  std::vector<std::int32_t>& own_fill = band.own_start;  // reused as cursors, restored below
  std::vector<std::int32_t>& low_fill = band.low_start;
  const std::size_t refs = band.endpoint_code.size();
  for (std::size_t e = 0; e < refs; ++e) {
    const std::int32_t code = band.endpoint_code[e];
    if (code < 0) continue;
    const std::int32_t ref = static_cast<std::int32_t>(e);  // contact index * 2 + side
    if (code & 1) band.low_ref[low_fill[code >> 1]++] = ref;
    else band.own_ref[own_fill[code >> 1]++] = ref;
  }
  // The cursors now point at each list's end, which is the next list's start: shift back.
  for (std::size_t s = n_own; s > 0; --s) own_fill[s] = own_fill[s - 1];
  own_fill[0] = 0;
  for (std::size_t s = n_low; s > 0; --s) low_fill[s] = low_fill[s - 1];
  low_fill[0] = 0;
}

void GraphStepper::Impl::springs(int b) {
  Band& band = bands[b];
  // With the pairs kept, the narrowphase carried every spring: a pair, and its contacts, stay in
  // one band's list.
  if (band.same_contacts || !springs_indexed) return;
  const int first_mobile = w.particles.first_mobile;
  for (ContactState& c : band.contacts) {
    const std::int32_t owner = c.a >= first_mobile ? c.a : c.b;
    const SpringRecord* rec = owned_springs.data() + spring_begin[owner];
    for (int k = 0; k < spring_count[owner]; ++k)  // a particle's handful of contacts
      if (rec[k].key == c.key) {
        c.xi_x = rec[k].xi_x;
        c.xi_y = rec[k].xi_y;
        break;
      }
  }
}

template <class Tangential, bool kCohesion>
void GraphStepper::Impl::force(int b, const laws::ContactLaw<Tangential>& law) {
  Band& band = bands[b];
  const std::size_t n = band.contacts.size();
  if (forces_kept) {
    if (band.forces.capacity() < n) band.forces.reserve(n + n / 8 + 64);  // as the contact lists grow
    band.forces.resize(n);
  }
  if (oneBand()) {
    // The band's list is the whole list in key order: law, cohesion and the serial stepper's
    // scatter in one pass, which stores no force unless output keeps them.
    forceAndGather<kCohesion>(w, law, band.contacts.data(), n, forces_kept ? band.forces.data() : nullptr);
    return;
  }
  evaluateForces<kCohesion>(w, law, band.contacts.data(), band.forces.data(), 0, n);
}

void GraphStepper::Impl::gather(int b) {
  Band& band = bands[b];
  ParticleStore& p = w.particles;
  const Band* above = b + 1 < layout.bandCount() ? &bands[b + 1] : nullptr;
  const std::vector<std::int32_t>& own = ownedNow(band);
  for (std::size_t s = 0; s < own.size(); ++s) {
    const std::int32_t i = own[s];
    // Merge this band's and the upper band's key-ordered lists: the serial key order exactly.
    const std::int32_t* u = band.own_ref.data() + band.own_start[s];
    const std::int32_t* u_end = band.own_ref.data() + band.own_start[s + 1];
    const std::int32_t* v = above ? above->low_ref.data() + above->low_start[s] : nullptr;
    const std::int32_t* v_end = above ? above->low_ref.data() + above->low_start[s + 1] : nullptr;
    double fx = 0.0, fy = 0.0, tau = 0.0;
    // Without a branch on which end the particle is (it mispredicts): b adds -f, which is exactly
    // subtracting f, and takes tau_b, stored right after tau_a. (A ?: or a two-element copy of the
    // torques compiled to 7-30 % more instructions in the gather.)
    static_assert(offsetof(ContactForce, tau_b) == offsetof(ContactForce, tau_a) + sizeof(double));
    auto add = [&](const ContactForce& c, std::int32_t ref) {
      const int end = ref & 1;
      const double sign = end == 0 ? 1.0 : -1.0;
      fx += sign * c.fx;
      fy += sign * c.fy;
      tau += (&c.tau_a)[end];
    };
    const std::size_t touching = (u_end - u) + (v_end - v);
    while (v != v_end) {
      if (u != u_end && band.contacts[*u >> 1].key < above->contacts[*v >> 1].key) {
        add(band.forces[*u >> 1], *u);
        ++u;
      } else {
        add(above->forces[*v >> 1], *v);
        ++v;
      }
    }
    for (; u != u_end; ++u) add(band.forces[*u >> 1], *u);  // most particles: no contact above
    p.fx[i] = fx;
    p.fy[i] = fy;
    p.tau[i] = tau;
    p.contact_count[i] = static_cast<std::uint16_t>(std::min<std::size_t>(touching, 65535));
  }
}

template <class Integrator>
void GraphStepper::Impl::correct(int b, const Integrator& integrator) {
  ParticleStore& p = w.particles;
  const double dt = w.params.dt;
  const Vec2 g = w.params.gravity;
  const std::vector<std::int32_t>& own = ownedNow(bands[b]);
  forEachIndexRun(own, 0, own.size(), [&](int begin, int end) {
    correctRange(integrator, p.x, p.fx.data(), p.inv_mass.data(), g.x(), dt, begin, end);
    correctRange(integrator, p.y, p.fy.data(), p.inv_mass.data(), g.y(), dt, begin, end);
    correctRange(integrator, p.th, p.tau.data(), p.inv_inertia.data(), 0.0, dt, begin, end);
  });
}

void GraphStepper::Impl::analysis(int b) {
  const ParticleStore& p = w.particles;
  const double dt = w.params.dt;
  Band& band = bands[b];
  double e = 0, e_rot = 0;
  for (const std::int32_t i : ownedNow(band)) {
    e += p.kineticEnergy(i, dt);
    const double om = p.th[1][i] / dt;
    e_rot += 0.5 * om * om / p.inv_inertia[i];
  }
  band.kinetic_energy = e;
  band.kinetic_rotational = e_rot;
  // A pair's features are found together, so they sit next to each other in this band's
  // key-sorted list: count neighbours once per pair.
  const double in_range = -w.params.contactRange();
  std::uint64_t in = 0, rod_pairs = 0, wall_pairs = 0;
  std::int32_t last_a = -1, last_b = -1;
  for (const ContactState& c : band.contacts) {
    if (c.delta < in_range) continue;
    ++in;
    if (c.a == last_a && c.b == last_b) continue;
    last_a = c.a;
    last_b = c.b;
    if (p.isFixed(c.a) || p.isFixed(c.b)) ++wall_pairs;
    else ++rod_pairs;
  }
  band.contacts_in_range = in;
  band.rod_pairs = rod_pairs;
  band.wall_pairs = wall_pairs;
}

// ---------------------------------------------------------------------------------------------
// Graph

template <class Integrator, class Tangential, bool kCohesion>
void GraphStepper::Impl::buildGraph(const Integrator& integrator) {
  const laws::ContactLaw<Tangential> law = laws::makeLaw<Tangential>(w.params);
  const int B = layout.bandCount();
  // Nodes first, then the graph they belong to.
  nodes.clear();
  start.reset();
  graph.reset();
  names.clear();
  preds.clear();
  bodies.clear();
  graph = std::make_unique<tbb::flow::graph>();
  start = std::make_unique<tbb::flow::broadcast_node<tbb::flow::continue_msg>>(*graph);
  std::vector<int> pred(B), binn(B), bp(B), np(B), frc(B), gat(B), cor(B);
  auto tag = [](const char* stage, int b) { return std::string(stage) + "/" + std::to_string(b); };
  predict_claims.reset(static_cast<std::size_t>(B));
  gather_claims.reset(static_cast<std::size_t>(B));
  contact_claims.reset(static_cast<std::size_t>(B));
  contact_band.assign(static_cast<std::size_t>(B), 0);
  finish_band.assign(static_cast<std::size_t>(B), 0);
  for (int k = 0; k < B; ++k)  // node k predicts the band it claims
    pred[k] = add(tag("predict", k), [this] { predict<Integrator>(claimBand(predict_claims)); });
  // Every predict done: particles may cross bands, and the pairs may need finding.
  const int predicted = add<Inline>("predicted", [this] { decidePairFinding(); });
  for (int b = 0; b < B; ++b) binn[b] = add(tag("bin", b), [this, b] { bin(b); });
  // Several bands: every bin done, broadphase node k claims a band, and narrowphase/k, springs/k
  // and force/k take the same band.
  const int binned = oneBand() ? -1 : add<Inline>("binned", [] {});
  for (int k = 0; k < B; ++k)
    bp[k] = add(tag("broadphase", k), [this, k] {
      contact_band[k] = claimBand(contact_claims);
      broadphase(contact_band[k]);
    });
  for (int k = 0; k < B; ++k) np[k] = add<Inline>(tag("narrowphase", k), [this, k] { narrow(contact_band[k]); });
  for (int k = 0; k < B; ++k) {
    int prev = np[k];
    if constexpr (Tangential::enabled) {
      const int s = add<Inline>(tag("springs", k), [this, k] { springs(contact_band[k]); });
      edge(prev, s);
      prev = s;
    }
    // The force node does the cohesion too (in the law's lanes), and with one band the gather.
    frc[k] = add<Inline>(tag("force", k), [this, k, law] { force<Tangential, kCohesion>(contact_band[k], law); });
    edge(prev, frc[k]);
  }
  // Several bands: every force done, gather node k claims a band (its particles' contacts are in
  // that band's list and the one above); correct/k and analysis/k take the same band.
  int forced = -1;
  if (!oneBand()) {
    forced = add<Inline>("forced", [] {});
    for (int k = 0; k < B; ++k)
      gat[k] = add(tag("gather", k), [this, k] {
        finish_band[k] = claimBand(gather_claims);
        gather(finish_band[k]);
      });
  }
  for (int k = 0; k < B; ++k)
    cor[k] = add<Inline>(tag("correct", k), [this, k, integrator] { correct(finish_band[k], integrator); });
  for (int b = 0; b < B; ++b) {
    edgeFromStart(pred[b]);
    edge(pred[b], predicted);
    edge(predicted, binn[b]);
    if (oneBand()) {
      edge(binn[b], bp[b]);
    } else {  // a band's broadphase reads its own and the band below's bins
      edge(binn[b], binned);
      edge(binned, bp[b]);
    }
    edge(bp[b], np[b]);
    if (oneBand()) {
      edge(frc[b], cor[b]);
      continue;
    }
    edge(frc[b], forced);  // a band's gather reads its own and the upper band's forces
    edge(forced, gat[b]);
    edge(gat[b], cor[b]);
  }
  if (opt.analysis)
    for (int k = 0; k < B; ++k)
      edge(cor[k], add<Inline>(tag("analysis", k), [this, k] { analysis(finish_band[k]); }));
  tokens = std::make_unique<char[]>(nodes.size());
}

void GraphStepper::Impl::buildGraphForScene() {
  const bool f = features.friction, c = features.cohesion;
  auto build = [&](const auto& integ) {
    using I = std::decay_t<decltype(integ)>;
    if (f && c) buildGraph<I, CundallStrack, true>(integ);
    else if (f) buildGraph<I, CundallStrack, false>(integ);
    else if (c) buildGraph<I, NoFriction, true>(integ);
    else buildGraph<I, NoFriction, false>(integ);
  };
  arena.execute([&] {
    if (w.integrator == IntegratorKind::Gear5) {
      Gear5 gear{};
      gear.coef.c[0] = w.gear_c0;
      build(gear);
    } else {
      build(VelocityVerlet{});
    }
  });
}

// ---------------------------------------------------------------------------------------------

GraphStepper::GraphStepper(World& world, GraphOptions options, ContactList history) {
  if (!(world.params.dt > 0.0)) throw std::invalid_argument("dt must be > 0");
  if (options.threads < 0) throw std::invalid_argument("threads must be >= 0 (0: all cores)");
  threads_ = options.threads > 0 ? options.threads : tbb::info::default_concurrency();
  impl_ = std::make_unique<Impl>(world, options, threads_);
  impl_->merged = std::move(history);
  impl_->features = SceneFeatures::of(world);
  impl_->rebuild();
}

GraphStepper::~GraphStepper() = default;

void GraphStepper::particlesChanged() {
  if (impl_->appendParticles()) return;
  impl_->mergeContacts();
  impl_->rebuild();
}

void GraphStepper::recordForcesOfNextStep() { impl_->keep_next = true; }

bool GraphStepper::forcesKept() const { return impl_->forces_kept; }

const ContactList& GraphStepper::contacts() const {
  impl_->merged_asked = true;
  impl_->mergeContacts();
  return impl_->merged;
}

namespace {
template <class T>
std::size_t bytes(const std::vector<T>& v) {
  return v.capacity() * sizeof(T);
}
}  // namespace

std::vector<std::pair<std::string, std::size_t>> GraphStepper::memoryParts() const {
  const Impl& m = *impl_;
  const ParticleStore& p = m.w.particles;
  std::size_t particles = bytes(p.id) + bytes(p.shape) + bytes(p.inv_mass) + bytes(p.inv_inertia) +
                          bytes(p.mass) + bytes(p.fx) + bytes(p.fy) + bytes(p.tau) + bytes(p.contact_count);
  for (int k = 0; k < kGearOrder; ++k) particles += bytes(p.x[k]) + bytes(p.y[k]) + bytes(p.th[k]);
  const std::size_t geometry = bytes(m.geometry.offset) + bytes(m.geometry.vx) + bytes(m.geometry.vy);
  const std::size_t skin = bytes(m.next_band) + bytes(m.ref_x) + bytes(m.ref_y) + bytes(m.ref_th);
  std::size_t ownership = bytes(m.band_of) + bytes(m.slot_of);
  std::size_t springs = bytes(m.spring_begin) + bytes(m.spring_count) + bytes(m.owned_springs);
  std::size_t contacts = bytes(m.merged), pairs = 0, incidence = 0, finder = 0;
  for (const Band& b : m.bands) {
    ownership += bytes(b.owned) + bytes(b.owned_next) + bytes(b.far_movers) + bytes(b.members);
    pairs += bytes(b.pairs);
    contacts += bytes(b.contacts) + bytes(b.forces);
    incidence += bytes(b.own_start) + bytes(b.own_ref) + bytes(b.low_start) + bytes(b.low_ref) +
                 bytes(b.endpoint_code);
    springs += bytes(b.rewrite_queue);
    finder += b.finder.memoryBytes();
  }
  return {{"particles", particles}, {"geometry", geometry}, {"skin", skin},
          {"ownership", ownership}, {"pairs", pairs}, {"finder", finder},
          {"contacts", contacts}, {"incidence", incidence}, {"springs", springs}};
}

std::size_t GraphStepper::memoryBytes() const {
  std::size_t total = 0;
  for (const auto& part : memoryParts()) total += part.second;
  return total;
}

int GraphStepper::bandCount() const { return impl_->layout.bandCount(); }

std::uint64_t GraphStepper::pairFindings() const { return impl_->pair_findings; }

std::vector<std::string> GraphStepper::nodeNames() const { return impl_->names; }

void GraphStepper::step() {
  Impl& m = *impl_;
  World& w = m.w;
  if (m.laid_out_for != w.particles.size()) particlesChanged();
  m.merged_current = false;  // the bands now hold the contacts (also when the step throws)
  if (!m.merged_asked) ContactList().swap(m.merged);
  m.forces_kept = !m.opt.forces_on_request || !m.oneBand() || m.keep_next;
  m.keep_next = false;
  if (!m.forces_kept) std::vector<ContactForce>().swap(m.bands[0].forces);
  for (Impl::BandClaims* c : {&m.predict_claims, &m.contact_claims, &m.gather_claims}) c->clear();
  m.arena.execute([&] {
#ifdef RODS_TSAN
    __tsan_release(&m.start_token);
#endif
    m.start->try_put(tbb::flow::continue_msg());
    m.graph->wait_for_all();
#ifdef RODS_TSAN
    for (std::size_t k = 0; k < m.nodes.size(); ++k) __tsan_acquire(&m.tokens[k]);
#endif
  });
  // Serial epilogue in band order: deterministic reductions and checks.
  StepStats st;
  InSituAnalysis an;
  std::int32_t bad = -1;
  for (Band& b : m.bands) {
    st.candidate_pairs += b.pairs.size();
    st.contacts += b.stats.contacts;
    st.core_crossings += b.stats.core_crossings;
    st.max_overlap = std::max(st.max_overlap, b.stats.max_overlap);
    if (bad < 0 && b.bad_particle >= 0) bad = b.bad_particle;
    an.kinetic_energy += b.kinetic_energy;
    an.kinetic_rotational += b.kinetic_rotational;
    an.contacts += b.contacts_in_range;
    an.rod_pairs += b.rod_pairs;
    an.wall_pairs += b.wall_pairs;
    if (m.find_pairs) b.owned.swap(b.owned_next);  // otherwise who owns what did not change
    m.relayout_wanted |= b.left_domain;
  }
  // Bands drift out of balance as the deposit grows: lay out again when one holds twice its share.
  if (!m.relayout_wanted && m.bands.size() > 1) {
    std::size_t largest = 0;
    for (const Band& b : m.bands) largest = std::max(largest, b.owned.size());
    if (largest > 2 * static_cast<std::size_t>(w.particles.mobileCount()) / m.bands.size() + 64)
      m.relayout_wanted = true;
  }
  stats_ = st;
  analysis_ = an;
  ++w.step;
  w.time = static_cast<double>(w.step) * w.params.dt;
  if (bad >= 0) {
    std::ostringstream msg;
    msg << "particle id " << w.particles.id[bad] << " left the box or became non-finite at step "
        << w.step << ": position (" << w.particles.x[0][bad] << ", " << w.particles.y[0][bad]
        << "), box x in [" << m.box_limits.x0 << ", " << m.box_limits.x1 << "], floor y = "
        << m.box_limits.y0;
    throw std::runtime_error(msg.str());
  }
  if (m.relayout_wanted) particlesChanged();
}

}  // namespace rods
