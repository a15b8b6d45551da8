// The flow-graph stepper against the serial reference: bit-identical for any thread count and
// band layout, pruned per scene, and robust at the edges of its tiling.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <map>
#include <set>

#include "feeder.hpp"
#include "graph_stepper.hpp"
#include "packed_bed.hpp"
#include "random.hpp"
#include "state_hash.hpp"
#include "support.hpp"

using namespace rods;

namespace {

// A dense packed bed kicked with random velocities: collisions from the first step.
World kickedPile(int count, double bo, double mu, double speed = 2.0) {
  PackedBedSpec spec;
  spec.count = count;
  spec.aspect_ratio = 3;
  spec.bond_number = bo;
  ModelParams p;
  p.mu = mu;
  World w = makePackedBed(spec, p);
  Random rng(11);
  for (int i = w.particles.first_mobile; i < w.particles.size(); ++i) {
    w.particles.x[1][i] = rng.uniform(-speed, speed) * w.params.dt;
    w.particles.y[1][i] = rng.uniform(-speed, speed) * w.params.dt;
    w.particles.th[1][i] = rng.uniform(-3, 3) * w.params.dt;
  }
  return w;
}

std::uint64_t serialHash(World w, int steps) {
  SerialStepper s(w);
  s.run(steps);
  return stateHash(w, s.contacts());
}

std::uint64_t graphHash(World w, int steps, GraphOptions o) {
  GraphStepper g(w, o);
  g.run(steps);
  return stateHash(w, g.contacts());
}

// A cohesive box fed 40 rods of d = 3 at one rod every 50 steps; w gets the box and the rod shape.
Feeder fedBox(World& w) {
  w.params.cohesion_force = 1e-4;
  addBox(w, 60, 200);
  FeedSpec f;
  f.count = 40;
  f.aspect_ratio = 3;
  f.box_width = 60;
  f.box_height = 200;
  f.rate = 4000;  // one rod every 50 steps
  f.max_speed = 3;
  return Feeder(f, w.addShape(makeRod(3)));
}

// Steps a fed box `steps` times on a graph stepper with options o (the feed's first rods are in
// before the stepper is built), telling it of every insertion; after_step(g) follows each step.
// Returns the final state's hash.
template <class AfterStep>
std::uint64_t stepFedBox(World& world, Feeder& fd, const GraphOptions& o, int steps, AfterStep&& after_step) {
  fd.feed(world, 0);
  GraphStepper g(world, o);
  for (int k = 0; k < steps; ++k) {
    if (fd.feed(world, world.time) > 0) g.particlesChanged();
    g.step();
    after_step(g);
  }
  return stateHash(world, g.contacts());
}

std::set<std::string> stages(const GraphStepper& g) {
  std::set<std::string> s;
  for (const std::string& n : g.nodeNames()) s.insert(n.substr(0, n.find('/')));
  return s;
}

}  // namespace

TEST_CASE("graph stepper equals the serial stepper bit for bit, for 1, 2, 3, 4 and 8 threads",
          "[graph][determinism]") {
  const World pile = kickedPile(600, 1e3, 0.5);
  const int steps = 2000;
  const std::uint64_t reference = serialHash(pile, steps);
  GraphOptions many_bands;
  many_bands.threads = 2;
  many_bands.bands_per_thread = 4;  // the test must exercise cross-band contacts
  {
    World probe = pile;
    GraphStepper g(probe, many_bands);
    INFO("bands: " << g.bandCount());
    CHECK(g.bandCount() >= 4);
  }
  for (int threads : {1, 2, 3, 4, 8}) {
    GraphOptions o = many_bands;
    o.threads = threads;
    INFO("threads " << threads);
    CHECK(graphHash(pile, steps, o) == reference);
  }
  SECTION("and for any band layout") {
    GraphOptions o;
    o.threads = 2;
    o.bands_per_thread = 1;
    CHECK(graphHash(pile, steps, o) == reference);
    o.bands_per_thread = 64;
    o.cell_size = 2.5;
    CHECK(graphHash(pile, steps, o) == reference);
  }
  SECTION("and on one band (one thread): the gather scatters, the narrowphase carries every spring") {
    GraphOptions o;
    o.threads = 1;
    o.bands_per_thread = 1;
    World probe = pile;
    GraphStepper g(probe, o);
    REQUIRE(g.bandCount() == 1);
    CHECK(graphHash(pile, steps, o) == reference);
  }
  SECTION("and for the frictionless, cohesionless pile with the Verlet integrator") {
    World w = kickedPile(600, 0, 0);
    w.integrator = IntegratorKind::Verlet;
    CHECK(graphHash(w, 1000, GraphOptions{3}) == serialHash(w, 1000));
  }
}

TEST_CASE("a stepper built on a state and its contacts (a resume) carries their springs",
          "[graph][determinism][resume]") {
  // The springs come from the saved contacts: on one band the first step's narrowphase finds none
  // in its empty list, so the layout's index of them must serve it.
  World w = kickedPile(600, 1e3, 0.5);
  SerialStepper first(w);
  first.run(500);
  const ContactList saved = first.contacts();
  std::size_t loaded = 0;
  for (const Contact& c : saved) loaded += c.xi_x != 0.0 || c.xi_y != 0.0;
  REQUIRE(loaded > 100);  // the test needs springs to carry
  World serial_world = w;
  SerialStepper serial(serial_world, {}, saved);
  serial.run(300);
  const std::uint64_t reference = stateHash(serial_world, serial.contacts());
  for (const int bands : {1, 4}) {
    GraphOptions o;
    o.threads = 1;
    o.bands_per_thread = bands;
    World g_world = w;
    GraphStepper g(g_world, o, saved);
    INFO("bands " << g.bandCount());
    REQUIRE((g.bandCount() == 1) == (bands == 1));
    g.run(300);
    CHECK(stateHash(g_world, g.contacts()) == reference);
  }
}

TEST_CASE("candidate pairs kept across steps (the Verlet skin) change nothing, whatever the skin",
          "[graph][determinism][skin]") {
  // A kicked cohesive frictional pile: rods move fast (2 w/s), so the pairs are found again often.
  const World pile = kickedPile(600, 1e3, 0.5);
  const int steps = 2000;
  const std::uint64_t reference = serialHash(pile, steps);
  for (const double skin : {0.0, 0.02, 0.1, 0.5, 3.0}) {
    for (const int threads : {1, 2, 3, 0}) {  // 0: one thread, one band
      GraphOptions o;
      o.threads = std::max(1, threads);
      o.bands_per_thread = threads == 0 ? 1 : 3;
      o.skin = skin;
      World w = pile;
      GraphStepper g(w, o);
      if (threads == 0) REQUIRE(g.bandCount() == 1);
      g.run(steps);
      INFO("skin " << skin << " w, threads " << threads << ", pair findings " << g.pairFindings());
      CHECK(stateHash(w, g.contacts()) == reference);
      if (skin == 0.0) CHECK(g.pairFindings() == std::uint64_t(steps));
      else CHECK(g.pairFindings() < std::uint64_t(steps));
      if (skin >= 0.5) CHECK(g.pairFindings() < std::uint64_t(steps) / 5);
    }
  }
}

TEST_CASE("the skin's pairs are found again when rods are fed in", "[graph][skin][feed]") {
  World w;
  Feeder feeder = fedBox(w);
  World plain = w;
  Feeder plain_feeder = feeder;
  // Returns the pair findings and the final state's hash.
  const auto run = [](World& world, Feeder& fd, double skin) {
    GraphOptions o;
    o.threads = 2;
    o.skin = skin;
    std::uint64_t findings = 0;
    const std::uint64_t hash = stepFedBox(world, fd, o, 4000, [&](const GraphStepper& g) { findings = g.pairFindings(); });
    return std::make_pair(findings, hash);
  };
  const auto [with_skin, hash_with_skin] = run(w, feeder, 1.0);
  const auto [findings_plain, hash_plain] = run(plain, plain_feeder, 0.0);
  CHECK(w.particles.mobileCount() == 40);
  CHECK(findings_plain == 4000);
  CHECK(hash_with_skin == hash_plain);
  CHECK(with_skin < 4000);
}

TEST_CASE("the graph leaves out what the scene does not need", "[graph][pruning]") {
  auto names = [](double bo, double mu, bool analysis) {
    World w = kickedPile(100, bo, mu);
    GraphOptions o;
    o.threads = 2;
    o.analysis = analysis;
    GraphStepper g(w, o);
    return stages(g);
  };
  // Two bands: the broadphases wait for every bin (`binned`) and the gathers for every force
  // (`forced`), so that any broadphase or gather node can take any band.
  const std::set<std::string> base{"predict", "predicted", "bin", "binned", "broadphase", "narrowphase",
                                   "force", "forced", "gather", "correct"};
  auto with = [&](std::initializer_list<const char*> extra) {
    std::set<std::string> s = base;
    for (const char* e : extra) s.insert(e);
    return s;
  };
  // Cohesion is evaluated in the force node's lanes (no node of its own): the same nodes with it.
  CHECK(names(0, 0, false) == base);
  CHECK(names(1e3, 0, false) == base);
  CHECK(names(0, 0.5, false) == with({"springs"}));
  CHECK(names(1e3, 0.5, true) == with({"springs", "analysis"}));
  CHECK(names(0, 0, true) == with({"analysis"}));
}

TEST_CASE("in-situ analysis reports kinetic energy, contacts and coordination", "[graph]") {
  const double bo = GENERATE(0.0, 1e3);
  World w = kickedPile(200, bo, 0.5);
  GraphOptions o;
  o.analysis = true;
  o.threads = 2;
  GraphStepper g(w, o);
  g.run(200);
  const ContactList& contacts = g.contacts();
  const InSituAnalysis& an = g.lastAnalysis();
  CHECK(an.kinetic_energy == Approx(w.kineticEnergy()).epsilon(1e-12));
  CHECK(an.contacts == g.lastStats().contacts);
  // Brute force from the world's contact list: rotational energy, in-range contacts, pairs.
  const ParticleStore& p = w.particles;
  double e_rot = 0;
  for (int i = p.first_mobile; i < p.size(); ++i) {
    const double om = p.angularVelocity(i, w.params.dt);
    e_rot += 0.5 * om * om / p.inv_inertia[i];
  }
  std::set<std::pair<std::uint32_t, std::uint32_t>> rods, walls;
  std::uint64_t in = 0;
  for (const Contact& c : contacts) {
    if (c.delta < -w.params.contactRange()) continue;
    ++in;
    const auto key = std::make_pair(p.id[c.a], p.id[c.b]);
    (p.isFixed(c.a) || p.isFixed(c.b) ? walls : rods).insert(key);
  }
  INFO("Bo " << bo << ": " << in << " contacts in range, " << contacts.size() << " detected");
  CHECK(an.kinetic_rotational == Approx(e_rot).epsilon(1e-12));
  CHECK(an.contacts == in);
  CHECK(an.rod_pairs == rods.size());
  CHECK(an.wall_pairs == walls.size());
  CHECK(rods.size() > 100);
  CHECK(an.coordination(p.mobileCount()) == Approx(double(2 * rods.size() + walls.size()) / p.mobileCount()));
  if (bo > 0) CHECK(contacts.size() > in);  // pairs detected just beyond d_c are not counted
}

TEST_CASE("tiling edge cases match the serial stepper", "[graph][edges]") {
  ModelParams p;
  p.mu = 0.5;
  p.cohesion_force = 1e-4;
  const std::uint32_t rod_d = 5;
  SECTION("empty tiles, and all particles in one tile") {
    World w;
    w.params = p;
    addBox(w, 100, 400);
    const std::uint32_t rod = w.addShape(makeRod(rod_d));
    // Two small clusters far apart: most bands in between are empty.
    for (int k = 0; k < 10; ++k) w.addParticle(rod, Vec2(10 + 5.5 * k, 0.6), 0.0);
    for (int k = 0; k < 10; ++k) w.addParticle(rod, Vec2(10 + 5.5 * k, 300.0), 0.0, Vec2(0, -3));
    CHECK(graphHash(w, 1500, GraphOptions{2}) == serialHash(w, 1500));
    World one;
    one.params = p;
    addBox(one, 100, 400);
    const std::uint32_t r1 = one.addShape(makeRod(rod_d));
    for (int k = 0; k < 10; ++k) one.addParticle(r1, Vec2(10 + 5.2 * k, 0.55), 0.02 * k);
    GraphOptions single;
    single.threads = 1;
    single.bands_per_thread = 1;
    GraphStepper probe(one, single);
    CHECK(probe.bandCount() == 1);
    CHECK(graphHash(one, 1500, single) == serialHash(one, 1500));
  }
  SECTION("particles exactly on band borders and crossing them") {
    World w;
    w.params = p;
    w.params.gravity = Vec2(0, 0);
    const std::uint32_t rod = w.addShape(makeRod(rod_d));
    // A vertical stack of touching vertical rods crossing many band borders, squeezed together.
    for (int k = 0; k < 12; ++k)
      w.addParticle(rod, Vec2(0, 5.0 * k), test::kPi / 2, Vec2(0, k % 2 ? -1.0 : 1.0));
    GraphOptions o;
    o.threads = 2;
    o.bands_per_thread = 32;
    GraphStepper g(w, o);
    REQUIRE(g.bandCount() > 3);
    CHECK(graphHash(w, 2000, o) == serialHash(w, 2000));
  }
  SECTION("a particle moving across several tiles in one step") {
    World w;
    w.params = p;
    w.params.gravity = Vec2(0, 0);
    const std::uint32_t rod = w.addShape(makeRod(2));
    for (int k = 0; k < 40; ++k) w.addParticle(rod, Vec2(0.0, 3.0 * k), 0.0);
    // 40 widths per step downwards: over several bands of ~4 rows each, through the others.
    w.addParticle(rod, Vec2(5.0, 110.0), 0.0, Vec2(0, -40.0 / w.params.dt));
    GraphOptions o;
    o.threads = 2;
    o.bands_per_thread = 16;
    CHECK(graphHash(w, 3, o) == serialHash(w, 3));
  }
  SECTION("a particle leaving the box is a clear error") {
    World w;
    w.params = p;
    addBox(w, 50, 100);
    const std::uint32_t rod = w.addShape(makeRod(rod_d));
    w.addParticle(rod, Vec2(25, 10), 0.0);
    w.addParticle(rod, Vec2(48, 20), test::kPi / 2, Vec2(1e6, 0));  // through the right wall
    GraphStepper g(w, GraphOptions{2});
    CHECK_THROWS_WITH(g.run(10), Catch::Contains("particle id 4 left the box"));
  }
}

TEST_CASE("short cohesive frictional pile with analysis, for the ThreadSanitizer run",
          "[graph][tsan]") {
  const World pile = kickedPile(200, 1e3, 0.5);
  const std::uint64_t reference = serialHash(pile, 150);
  for (int threads : {1, 2, 4}) {
    GraphOptions o;
    o.threads = threads;
    o.analysis = true;
    o.bands_per_thread = 4;
    INFO("threads " << threads);
    CHECK(graphHash(pile, 150, o) == reference);
  }
}

TEST_CASE("particles added during the run (the feed) keep graph and serial identical",
          "[graph][feed]") {
  auto run = [](bool graph, int threads) {
    World w;
    Feeder feeder = fedBox(w);
    feeder.feed(w, 0);
    std::unique_ptr<SerialStepper> s;
    std::unique_ptr<GraphStepper> g;
    if (graph) g = std::make_unique<GraphStepper>(w, GraphOptions{threads});  // 1: one band
    else s = std::make_unique<SerialStepper>(w);
    for (int k = 0; k < 3000; ++k) {
      if (feeder.feed(w, w.time) > 0) {
        if (g) g->particlesChanged();
        else s->particlesChanged();
      }
      if (g) g->step();
      else s->step();
    }
    REQUIRE(w.particles.mobileCount() == 40);
    return stateHash(w, g ? g->contacts() : s->contacts());
  };
  const std::uint64_t serial = run(false, 0);
  CHECK(run(true, 2) == serial);
  CHECK(run(true, 1) == serial);
}

TEST_CASE("a minimum of particles per band: one band while the feed is small, more as it grows, the same bits",
          "[graph][feed]") {
  World w;
  Feeder feeder = fedBox(w);
  World plain = w;
  Feeder plain_feeder = feeder;
  const auto run = [](World& world, Feeder& fd, int per_band, std::vector<int>& band_counts) {
    GraphOptions o;
    o.threads = 3;
    o.min_particles_per_band = per_band;
    return stepFedBox(world, fd, o, 3000, [&](const GraphStepper& g) {
      if (band_counts.empty() || band_counts.back() != g.bandCount()) band_counts.push_back(g.bandCount());
    });
  };
  std::vector<int> grown, fixed;
  const std::uint64_t with_minimum = run(w, feeder, 10, grown);  // 40 rods: 1, then 2, then 3 bands
  const std::uint64_t without = run(plain, plain_feeder, 0, fixed);
  REQUIRE(w.particles.mobileCount() == 40);
  CHECK(grown.front() == 1);
  CHECK(grown.back() == 3);
  CHECK(std::is_sorted(grown.begin(), grown.end()));
  CHECK(fixed.front() > 1);
  CHECK(with_minimum == without);
}

TEST_CASE("memory by part: the parts sum to memoryBytes and hold what the state needs", "[graph]") {
  World w = kickedPile(300, 1e3, 0.5);
  GraphOptions o;
  o.threads = 2;
  o.bands_per_thread = 2;
  GraphStepper g(w, o);
  g.run(50);
  const ContactList& contacts = g.contacts();  // merged: the state's copy is now held too
  REQUIRE(!contacts.empty());
  std::size_t sum = 0;
  std::map<std::string, std::size_t> part;
  for (const auto& [name, bytes] : g.memoryParts()) {
    sum += bytes;
    part[name] = bytes;
  }
  CHECK(sum == g.memoryBytes());
  CHECK(part.size() == 9);
  // The bands' contacts (states and, on several bands, forces) and the merged copy.
  CHECK(part["contacts"] >= contacts.size() * (sizeof(Contact) + sizeof(ContactState) + sizeof(ContactForce)));
  // Gear's 6 columns of x, y and theta per particle, and the forces.
  CHECK(part["particles"] >= std::size_t(w.particles.size()) * (18 + 3) * sizeof(double));
  CHECK(part["springs"] > 0);  // the springs by owner, from the last step that found pairs
}

TEST_CASE("one band keeps the contact forces only for the steps asked, and steps the same bits",
          "[graph][forces]") {
  const World pile = kickedPile(300, 1e3, 0.5);  // cohesive and frictional: every force pass
  World wa = pile, wl = pile;
  GraphOptions always;
  always.threads = 1;
  GraphOptions lean = always;
  lean.forces_on_request = true;
  GraphStepper a(wa, always), l(wl, lean);
  REQUIRE(l.bandCount() == 1);
  // One band: the force node does the cohesion and the gather as well.
  CHECK(stages(l) == std::set<std::string>{"predict", "predicted", "bin", "broadphase", "narrowphase", "springs",
                                           "force", "correct"});
  auto same_bits = [](double x, double y) { return std::memcmp(&x, &y, sizeof x) == 0; };
  int kept_steps = 0, compared = 0;
  for (int k = 1; k <= 300; ++k) {
    const bool ask = k % 60 == 0;
    if (ask) l.recordForcesOfNextStep();
    a.step();
    l.step();
    REQUIRE(l.forcesKept() == ask);
    CHECK(a.forcesKept());
    if (k % 20 != 0 && !ask) continue;
    const ContactList& ca = a.contacts();
    const ContactList& cl = l.contacts();
    REQUIRE(ca.size() == cl.size());
    REQUIRE(!ca.empty());
    int mismatches = 0;
    for (std::size_t i = 0; i < ca.size(); ++i) {
      const Contact &x = ca[i], &y = cl[i];
      const bool state = x.key == y.key && x.a == y.a && x.b == y.b && same_bits(x.nx, y.nx) &&
                         same_bits(x.ny, y.ny) && same_bits(x.px, y.px) && same_bits(x.py, y.py) &&
                         same_bits(x.delta, y.delta) && same_bits(x.xi_x, y.xi_x) && same_bits(x.xi_y, y.xi_y);
      const bool forces = ask ? same_bits(x.fx, y.fx) && same_bits(x.fy, y.fy) && same_bits(x.tau_a, y.tau_a) &&
                                    same_bits(x.tau_b, y.tau_b)
                              : std::isnan(y.fx) && std::isnan(y.fy) && std::isnan(y.tau_a) && std::isnan(y.tau_b);
      mismatches += state && forces ? 0 : 1;
    }
    CHECK(mismatches == 0);
    ++compared;
    kept_steps += ask ? 1 : 0;
  }
  CHECK(kept_steps == 5);
  CHECK(compared == 15);
  CHECK(stateHash(wl, l.contacts()) == stateHash(wa, a.contacts()));
  CHECK(stateHash(wl, l.contacts()) == serialHash(pile, 300));
  // Without kept forces the one band holds 72 bytes a contact, not 104.
  l.step();
  std::map<std::string, std::size_t> la, ll;
  for (const auto& [name, bytes] : a.memoryParts()) la[name] = bytes;
  for (const auto& [name, bytes] : l.memoryParts()) ll[name] = bytes;
  CHECK(ll["contacts"] < la["contacts"]);
}
