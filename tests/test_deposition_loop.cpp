// The deposition loop (core/protocol) without files: a recording observer checks which
// notifications come, how many, in what order, and how each way of ending is reported; the stop
// rule on hand-made progress. Links the core libraries only (no HDF5, no threads).
#include <catch2/catch.hpp>

#include <string>
#include <vector>

#include "deposition_loop.hpp"
#include "serial_loop_stepper.hpp"
#include "shape.hpp"
#include "stop_rule.hpp"

using namespace rods;
using rods::test::SerialLoopStepper;

namespace {

// Every notification as "name@step", and the outcome.
struct Recorder final : DepositionObserver {
  const World* world = nullptr;
  std::vector<std::string> events;
  LoopOutcome outcome;
  int rows = 0, snapshots = 0, good = 0, checkpoints = 0, finishes = 0;

  void note(const std::string& name) { events.push_back(name + "@" + std::to_string(world->step)); }
  void started(const World&, const ContactList&, const RunProgress&, bool) override { note("started"); }
  void seriesRow(const SeriesRow&) override { ++rows, note("series"); }
  void snapshotDue(const World&) override { ++snapshots, note("snapshot"); }
  void goodState(const World&, const ContactList&, const RunProgress&, bool) override { ++good, note("good"); }
  void checkpointDue(const World&, const ContactList&, const RunProgress&) override { ++checkpoints, note("checkpoint"); }
  void finished(const World&, const ContactList&, const RunProgress&, const LoopOutcome& end) override {
    ++finishes;
    outcome = end;
    note("finished");
  }
  long indexOf(const std::string& event) const {
    for (std::size_t i = 0; i < events.size(); ++i)
      if (events[i] == event) return static_cast<long>(i);
    return -1;
  }
};

// Ten rods of d = 3 fed at 2000 rods/s into a 30-wide box, released 1.6 w above the floor.
struct SmallRun {
  World world;
  Feeder feeder;
  RunProgress progress;
  DepositionLoop::Settings settings;

  SmallRun() : feeder(feedSpec(), 0) {
    world.params.dt = 5e-6;
    addBox(world, 30, 100);
    world.addShape(makeRod(3));
    feeder = Feeder(feedSpec(), static_cast<std::uint32_t>(world.shapes.size() - 1));
    settings.stop.count = 10;
    settings.stop.series_every = 100;
    settings.stop.feed_stall_time = 10;
    settings.feed_rate = 2000;
    settings.landing_deadline = 1;
    settings.snapshot_every = 500;
    settings.checkpoint_every_steps = 1000;
  }
  static FeedSpec feedSpec() {
    FeedSpec f;
    f.count = 10;
    f.aspect_ratio = 3;
    f.box_width = 30;
    f.box_height = 100;
    f.mode = FeedMode::FixedHeight;
    f.insert_height = 1.6;
    f.rate = 2000;
    return f;
  }
  LoopOutcome run(Recorder& recorder, const std::function<int()>& interrupt = {}) {
    SerialLoopStepper stepper(world);
    return runWith(stepper, recorder, interrupt);
  }
  LoopOutcome runWith(LoopStepper& stepper, Recorder& recorder, const std::function<int()>& interrupt = {}) {
    DepositionLoop loop(settings, world, feeder, progress, stepper);
    recorder.world = &world;
    loop.addObserver(recorder);
    if (interrupt) loop.setInterruptCheck(interrupt);
    return loop.run(true);
  }
};

// A stepper that, like the graph stepper on one thread in a deposition, keeps the contacts'
// forces only after the steps announced to it; the notifications that carry contacts check that
// they come after such a step.
struct AnnouncedForcesStepper final : LoopStepper {
  explicit AnnouncedForcesStepper(World& w) : world(w), serial(w) {}
  World& world;
  SerialLoopStepper serial;
  bool announced = false, kept = true;
  std::vector<std::uint64_t> kept_steps;
  void step() override {
    serial.step();
    kept = announced;
    announced = false;
    if (kept) kept_steps.push_back(world.step);
  }
  void particlesChanged() override { serial.particlesChanged(); }
  const ContactList& contacts() const override { return serial.contacts(); }
  const StepStats& lastStats() const override { return serial.lastStats(); }
  void recordForcesOfNextStep() override { announced = true; }
  bool contactForcesKept() const override { return kept; }
};

struct KeptForcesChecker final : DepositionObserver {
  const AnnouncedForcesStepper* stepper = nullptr;
  int stored = 0, without_forces = 0;
  void check() { ++stored, without_forces += stepper->kept ? 0 : 1; }
  void started(const World&, const ContactList&, const RunProgress&, bool) override { check(); }
  void goodState(const World&, const ContactList&, const RunProgress&, bool) override { check(); }
  void checkpointDue(const World&, const ContactList&, const RunProgress&) override { check(); }
  void finished(const World&, const ContactList&, const RunProgress&, const LoopOutcome&) override { check(); }
};

}  // namespace

TEST_CASE("the loop asks for the contact forces of every step whose contacts it passes on", "[loop]") {
  SmallRun run;
  run.settings.stop.max_steps = 3000;
  run.settings.checkpoint_every_steps = 750;  // not a multiple of the series rows
  AnnouncedForcesStepper stepper(run.world);
  Recorder r;
  r.world = &run.world;
  KeptForcesChecker checker;
  checker.stepper = &stepper;
  {
    DepositionLoop loop(run.settings, run.world, run.feeder, run.progress, stepper);
    loop.addObserver(r);
    loop.addObserver(checker);
    CHECK(loop.run(true).step == 3000);
  }
  CHECK(r.checkpoints == 3);  // 750, 1500, 2250
  CHECK(checker.stored == 1 + 30 + 3 + 1);
  CHECK(checker.without_forces == 0);
  // Series rows (30, the last the step limit), checkpoints by count off the rows (750, 2250),
  // every 256th step (11, none a row) and nothing else: the other steps keep no forces.
  CHECK(stepper.kept_steps.size() == 30 + 2 + 11);
  CHECK(stepper.kept_steps.back() == 3000);

  SECTION("an interruption after a step without them takes one more step, which keeps them") {
    SmallRun again;
    AnnouncedForcesStepper s2(again.world);
    Recorder r2;
    KeptForcesChecker c2;
    c2.stepper = &s2;
    int asked = 0;
    DepositionLoop loop(again.settings, again.world, again.feeder, again.progress, s2);
    r2.world = &again.world;
    loop.addObserver(r2);
    loop.addObserver(c2);
    loop.setInterruptCheck([&] { return ++asked == 251 ? 15 : 0; });  // asked once, before step 251
    const LoopOutcome end = loop.run(true);
    CHECK(end.kind == LoopOutcome::Kind::Interrupted);
    CHECK(end.signal == 15);
    CHECK(again.world.step == 251);
    CHECK(asked == 251);  // the signal is kept, not asked for again
    CHECK(c2.without_forces == 0);
    CHECK(r2.events.back() == "finished@251");
  }
}

TEST_CASE("the loop tells its observers each cadence, in order, and the step limit that stopped it", "[loop]") {
  SmallRun run;
  run.settings.stop.max_steps = 3000;
  Recorder r;
  const LoopOutcome end = run.run(r);
  CHECK(end.kind == LoopOutcome::Kind::Stopped);
  CHECK(end.reason == "step limit stop.max_steps = 3000 reached");
  CHECK(end.step == 3000);
  CHECK(run.world.step == 3000);
  CHECK(r.rows == 30);       // steps 100, 200, ..., 3000
  CHECK(r.good == 30);       // every row passed the guards
  CHECK(r.snapshots == 6);   // steps 500, ..., 3000
  CHECK(r.checkpoints == 2); // steps 1000 and 2000; at 3000 the run stops (its checkpoint is the final one)
  CHECK(r.finishes == 1);
  REQUIRE(!r.events.empty());
  CHECK(r.events.front() == "started@0");
  CHECK(r.events.back() == "finished@3000");
  // Within a step: the row, then the snapshot, then the good state, then the checkpoint.
  CHECK(r.indexOf("series@1000") + 1 == r.indexOf("snapshot@1000"));
  CHECK(r.indexOf("snapshot@1000") + 1 == r.indexOf("good@1000"));
  CHECK(r.indexOf("good@1000") + 1 == r.indexOf("checkpoint@1000"));
  CHECK(run.feeder.inserted() > 0);
  CHECK(run.progress.feeder_inserted == run.feeder.inserted());
  CHECK(end.settlement.ke_orders == run.settings.stop.ke_orders);
}

TEST_CASE("an interruption ends the loop at once and is reported with its signal", "[loop]") {
  SmallRun run;
  Recorder r;
  int asked = 0;
  const LoopOutcome end = run.run(r, [&] { return ++asked > 250 ? 15 : 0; });
  CHECK(end.kind == LoopOutcome::Kind::Interrupted);
  CHECK(end.signal == 15);
  CHECK(end.reason.empty());
  CHECK(run.world.step == 250);
  CHECK(r.rows == 2);
  CHECK(r.finishes == 1);
  CHECK(r.events.back() == "finished@250");
}

TEST_CASE("a tripped guard is reported as unstable with its diagnostic", "[loop]") {
  SmallRun run;
  run.settings.max_overlap = 1e-9;  // the first contact is too deep
  run.settings.stop.max_steps = 200000;
  Recorder r;
  const LoopOutcome end = run.run(r);
  CHECK(end.kind == LoopOutcome::Kind::Unstable);
  CHECK(end.reason.find("above stop.max_overlap = 1e-09") != std::string::npos);
  CHECK(end.step > 0);
  CHECK(end.step < 200000);
  CHECK(end.step == run.world.step);
  CHECK(r.finishes == 1);
  CHECK(r.events.back() == "finished@" + std::to_string(end.step));
}

TEST_CASE("a continuation at its stop takes no step", "[loop]") {
  SmallRun run;
  run.settings.stop.max_steps = 3000;
  Recorder first;
  run.run(first);
  Recorder again;
  const LoopOutcome end = run.run(again);
  CHECK(end.kind == LoopOutcome::Kind::Stopped);
  CHECK(end.reason == "step limit stop.max_steps = 3000 reached");
  CHECK(run.world.step == 3000);
  CHECK(again.events == std::vector<std::string>{"started@3000", "finished@3000"});
}

TEST_CASE("the stop rule: the KE decades, the relaxation cap, the stalled feed, judged at series rows", "[loop]") {
  StopRule rule;
  rule.count = 10;
  rule.ke_orders = 4;
  rule.max_relax_time = 5;
  rule.feed_stall_time = 2;
  rule.series_every = 100;
  World w;
  RunProgress pr;
  w.step = 1000;
  w.time = 3;
  pr.last_insertion_time = 2;
  CHECK(rule.reasonAt(pr, w).empty());  // feeding, the last insertion 1 s ago: goes on
  pr.last_insertion_time = 0.5;
  CHECK(rule.reasonAt(pr, w).rfind("feed blocked: no rod could be inserted for 2.50 s", 0) == 0);
  w.step = 1001;
  CHECK(rule.reasonAt(pr, w).empty());  // not a series row
  w.step = 1000;
  pr.feed_end_time = 1;
  pr.landed_time = 2;
  pr.ke_ref = 1;
  pr.ke = 2e-4;
  CHECK(rule.reasonAt(pr, w).empty());  // 3.7 of 4 decades, 1 s of 5
  pr.ke = 5e-5;
  CHECK(rule.reasonAt(pr, w) == "kinetic energy fell 4 decades below its peak after the last rod landed");
  pr.ke = 2e-4;
  w.time = 7;
  CHECK(rule.reasonAt(pr, w).rfind("relaxation time cap of 5 s after the last rod landed reached", 0) == 0);
  CHECK(keDecades(pr) == Approx(3.69897));
}
