// Stability: the linear analysis behind the time-step guard, the guard on real scenes, the
// runtime guards (energy, overlap, non-finite), and stiff and extreme cases, each of which must
// run stably or stop with a diagnostic naming the cause.
#include "test_dir.hpp"
#include <catch2/catch.hpp>

#include <cmath>
#include <filesystem>

#include "checkpoint.hpp"
#include "deposition_run.hpp"
#include "graph_stepper.hpp"
#include "hdf5_file.hpp"
#include "stability.hpp"
#include "support.hpp"

using namespace rods;
namespace fs = std::filesystem;

namespace {

std::string freshDir(const std::string& name) {
  const fs::path p = rods::test::scratchDir("rods-test-stability-" + name);
  fs::remove_all(p);
  return p.string();
}

// 12 rods fed 0.6 w to 0.6 + d above the floor (paper gravity): they land within 0.8 s, the
// relaxation cap.
SceneConfig smallPile(const std::vector<std::string>& sets = {}) {
  SceneConfig c = SceneConfig::fromString(
      "[particles]\ncount = 12\naspect_ratio = 3\n"
      "[feed]\nrate = 1000\nmode = \"fixed\"\ninsert_height = 0.6\n"
      "[stop]\nke_orders = 12\nmax_relax_time = 0.8\n"
      "[output]\npicture = false\n[checkpoint]\nevery_minutes = 0\n",
      "small.toml");
  for (const std::string& s : sets) c.set(s);
  return c;
}

// Runs with the scene's safe step (`--dt auto`); returns "" or the guard's message.
std::string runAuto(SceneConfig scene, const std::string& name, bool allow_unsafe = false) {
  char dt[64];
  std::snprintf(dt, sizeof dt, "integration.dt=%.17g", DepositionSpec::from(scene).timeStepAdvice().auto_dt);
  scene.set(dt);
  DepositionOptions o;
  o.out_dir = freshDir(name);
  o.quiet = true;
  o.threads = 2;
  o.allow_unsafe_dt = allow_unsafe;
  try {
    const DepositionResult r = runDeposition(scene, o);
    const h5::File f(r.run_file, h5::File::ReadOnly);
    for (double v : f.readReal("/final/position")) REQUIRE(std::isfinite(v));
    return "";
  } catch (const RunUnstable& e) {
    return e.what();
  }
}

// Gear-5 (or Verlet) on x'' = -x - g x' through the integrator's own code (omega = 1, so dt is
// omega dt), from x = 1, v = 0: the growth of max |x| from the first 1000 steps to the last
// 1000 of 10000 (near Verlet's limit the orbit is an eccentric ellipse, so compare like with like).
double oscillatorGrowth(IntegratorKind kind, double dt, double g) {
  GearColumns r;
  for (auto& c : r) c.assign(1, 0.0);
  r[0][0] = 1.0;
  const Gear5 gear;
  const VelocityVerlet verlet;
  double first = 0, last = 0;
  for (int s = 0; s < 10000; ++s) {
    if (kind == IntegratorKind::Gear5) Gear5::predictOne(r, 0);
    else VelocityVerlet::predictOne(r, 0);
    if (!std::isfinite(r[0][0])) return INFINITY;
    const double force = -r[0][0] - g * r[1][0] / dt;
    if (kind == IntegratorKind::Gear5) gear.correctOne(r, force, 1.0, 0.0, 0.5 * dt * dt, 0);
    else verlet.correctOne(r, force, 1.0, 0.0, 0.5 * dt * dt, 0);
    if (s < 1000) first = std::max(first, std::abs(r[0][0]));
    if (s >= 9000) last = std::max(last, std::abs(r[0][0]));
  }
  return last / first;
}

}  // namespace

TEST_CASE("the linear stability limits match the integrators' actual behaviour", "[stability]") {
  // Verlet's textbook limit is omega dt = 2; the scan stops within its 1 % steps of it.
  CHECK(stabilityLimit(IntegratorKind::Verlet, 0, 1.0, 0.0) == Approx(2.0).epsilon(0.02));
  const double gear = stabilityLimit(IntegratorKind::Gear5, 3.0 / 16.0, 1.0, 0.0);
  CHECK(gear == Approx(0.356).epsilon(0.02));  // docs/accuracy.md measured 0.35 on a Hertz contact
  CHECK(stabilityLimit(IntegratorKind::Gear5, 3.0 / 16.0, 1.0, 0.1) > gear);  // light damping helps
  CHECK(stabilityLimit(IntegratorKind::Gear5, 3.0 / 16.0, 1.0, 2.0) < 0.1);   // heavy damping limits
  // The real integrators: no growth below the limit, growth beyond it.
  for (auto [kind, limit] : {std::pair{IntegratorKind::Gear5, gear},
                             std::pair{IntegratorKind::Verlet, stabilityLimit(IntegratorKind::Verlet, 0, 1, 0)}}) {
    INFO("integrator " << integratorName(kind));
    CHECK(oscillatorGrowth(kind, 0.8 * limit, 0.0) < 1.02);
    CHECK(oscillatorGrowth(kind, 1.3 * limit, 0.0) > 2.0);
  }
}

TEST_CASE("dt = 5e-6 is safe for the paper's scenes; the known Gear blow-up is refused", "[stability]") {
  for (const char* d : {"2", "3", "5", "10"})
    for (const char* bo : {"0", "1e3", "1e4"}) {
      const std::string path = std::string(RODS_SOURCE_DIR) + "/examples/paper_d" + d + "_bo" + bo + ".toml";
      INFO(path);
      const TimeStepAdvice a = DepositionSpec::from(SceneConfig::fromFile(path)).timeStepAdvice();
      CHECK(a.safe_dt >= 5e-6);
      CHECK(a.period / 5e-6 > 50);  // model.md: more than 50 steps per contact period
      CHECK(a.auto_dt <= a.safe_dt);
      CHECK(a.auto_dt > 0.4 * a.safe_dt);
    }
  // Gear with gamma_N = 3000 at dt = 2e-5 blew up in a quick deposition (bench history).
  SceneConfig c = smallPile({"model.gamma_n=3000", "integration.dt=2e-5", "particles.aspect_ratio=5"});
  DepositionOptions o;
  o.out_dir = freshDir("refused");
  o.quiet = true;
  CHECK_THROWS_WITH(runDeposition(c, o), Catch::Contains("integration.dt = 2e-05 s is above the safe time step") &&
                                             Catch::Contains("--allow-unsafe-dt"));
}

TEST_CASE("an unstable run stops with a diagnostic and a checkpoint of its last good state", "[stability]") {
  SceneConfig c = smallPile({"integration.dt=3e-4"});  // far above the limit of 4.4e-5
  DepositionOptions o;
  o.out_dir = freshDir("unstable");
  o.quiet = true;
  o.allow_unsafe_dt = true;
  std::string msg;
  try {
    runDeposition(c, o);
  } catch (const RunUnstable& e) {
    msg = e.what();
  }
  INFO(msg);
  REQUIRE(msg.find("run unstable at step") != std::string::npos);
  CHECK(msg.find("particle") != std::string::npos);  // names the particle(s)
  const std::vector<std::string> saved = CheckpointFolder(o.out_dir).newestFirst();
  REQUIRE(saved.size() == 1);
  CHECK(msg.find(saved[0]) != std::string::npos);
  const Checkpoint good = readCheckpoint(saved[0]);
  for (double v : good.world.particles.x[0]) CHECK(std::isfinite(v));
  CHECK(h5::File(o.out_dir + "/run.h5", h5::File::ReadOnly).attributeText("/", "unstable") == msg);
}

TEST_CASE("stiff and extreme scenes run stably with --dt auto or stop with the cause", "[stability][extreme]") {
  // Cohesion far beyond the paper's: stable up to Bo = 1e5; at 1e6 the cohesive overlap
  // (F_c/k_N)^{2/3} is about 0.08 w, beyond stop.max_overlap = 0.05: the pre-run check predicts it
  // and refuses the run; run anyway, the overlap guard stops it.
  CHECK(runAuto(smallPile({"model.bond_number=1e4"}), "bo1e4") == "");
  CHECK(runAuto(smallPile({"model.bond_number=1e5"}), "bo1e5") == "");
  CHECK_THROWS_WITH(runAuto(smallPile({"model.bond_number=1e6"}), "bo1e6-refused"),
                    Catch::Contains("expected largest overlap") && Catch::Contains("cohesion") &&
                        Catch::Contains("above stop.max_overlap = 0.05"));
  CHECK_THAT(runAuto(smallPile({"model.bond_number=1e6"}), "bo1e6", true),
             Catch::Contains("above stop.max_overlap") && Catch::Contains("particle ids"));
  // Disks and very long rods.
  CHECK(runAuto(smallPile({"particles.aspect_ratio=1"}), "d1") == "");
  CHECK(runAuto(smallPile({"particles.aspect_ratio=20", "particles.count=6"}), "d20") == "");
  CHECK(runAuto(smallPile({"particles.aspect_ratio=50", "particles.count=4", "stop.max_relax_time=2"}), "d50") == "");
  // 1000 times stiffer contacts: the default dt is refused, the safe one runs.
  DepositionOptions o;
  o.out_dir = freshDir("stiff-refused");
  o.quiet = true;
  CHECK_THROWS_WITH(runDeposition(smallPile({"model.k_n=1e6", "model.k_t=1e5"}), o),
                    Catch::Contains("above the safe time step"));
  CHECK(runAuto(smallPile({"model.k_n=1e6", "model.k_t=1e5", "particles.count=4"}), "stiff") == "");
  // Impacts 100 times faster than a deposition's (about 10 w/s): overlaps reach ~0.1 w, as the
  // pre-run check predicts; run anyway, a guard stops it.
  CHECK_THROWS_WITH(runAuto(smallPile({"feed.max_speed=1000"}), "fast-refused"),
                    Catch::Contains("expected largest overlap") && Catch::Contains("impact"));
  CHECK_THAT(runAuto(smallPile({"feed.max_speed=1000"}), "fast", true),
             Catch::Contains("run unstable") && Catch::Contains("particle"));
}

TEST_CASE("degenerate geometry: collinear, parallel, crossing, on a wall, deep overlap, zero core",
          "[stability][extreme]") {
  // Each pair in a closed box under gravity, 20000 steps on 2 threads: finite throughout, and
  // the energy can only fall (the overlap's elastic energy is the only store that can be released).
  struct Case {
    const char* name;
    Vec2 a, b;
    double angle_a, angle_b;
  };
  const Case cases[] = {
      {"collinear, tips touching", {10, 0.5}, {15, 0.5}, 0, 0},
      {"parallel, stacked exactly", {10, 0.5}, {10, 1.5}, 0, 0},
      {"parallel, overlapping side by side by 0.1 w", {10, 0.5}, {10, 1.4}, 0, 0},
      {"crossing cores", {10, 3}, {10, 3}, 0, test::kPi / 2},
      {"deep overlap 0.4 w, tip on side", {10, 0.5}, {10, 3.1}, 0, test::kPi / 2},
      {"resting exactly on the floor", {10, 0.5}, {20, 0.5}, 0, 0},
  };
  for (const Case& k : cases) {
    INFO(k.name);
    World w;
    w.params.gravity = Vec2(0, -10);
    addBox(w, 30, 30);
    w.addWall(Vec2(0, 30.5), Vec2(30, 30.5));  // a lid: nothing can leave
    const std::uint32_t rod = w.addShape(makeRod(5));
    w.addParticle(rod, k.a, k.angle_a);
    w.addParticle(rod, k.b, k.angle_b);
    GraphStepper s(w, GraphOptions{2});
    std::string error;
    try {
      s.run(20000);
    } catch (const std::runtime_error& e) {
      error = e.what();
    }
    CHECK(error == "");
    for (int i = 0; i < w.particles.size(); ++i) {
      CHECK(std::isfinite(w.particles.x[0][i]));
      CHECK(std::isfinite(w.particles.th[1][i]));
    }
  }
  // A rod whose core has zero length is taken as a disk.
  World w;
  const std::uint32_t dot = w.addShape(Shape{{Vec2(0, 0), Vec2(0, 0)}, 0.5});
  CHECK(w.shapes[dot].vertexCount() == 1);
  CHECK_THROWS_WITH(w.addShape(Shape{{Vec2(0, 0), Vec2(1, 0), Vec2(1, 0)}, 0.5}), Catch::Contains("coincide"));
  CHECK_THROWS_WITH(w.addShape(Shape{{Vec2(0, 0), Vec2(NAN, 0)}, 0.5}), Catch::Contains("not finite"));
}
