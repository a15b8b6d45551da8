// The typed scene (io/scene_spec): the derived box, what it builds (world, feeder, loop settings)
// and a clear error, naming key, value and limit, for a box positions cannot resolve.
#include <catch2/catch.hpp>

#include "scene_spec.hpp"
#include "shape.hpp"

using namespace rods;
using Catch::Contains;

namespace {
SceneConfig scene(const std::string& text) { return SceneConfig::fromString(text, "scene.toml"); }
}  // namespace

TEST_CASE("a scene's spec derives the box, the world, the feeder and the loop's cadences once", "[config]") {
  const DepositionSpec spec = DepositionSpec::from(scene("[particles]\ncount = 300\naspect_ratio = 5\n"
                                                         "[model]\nbond_number = 1e3\n"));
  CHECK(spec.box_width == 100);  // 20 d
  CHECK_FALSE(spec.box_height_given);
  const double area = areaMoments(makeRod(5)).area;
  // Drop mode: a deposit as loose as 0.15, plus the drop height and four rod lengths.
  CHECK(spec.box_height == Approx(300 * area / (100 * 0.15) + (2.0 + 4.0) * 5));
  CHECK(spec.params.cohesion_force == Approx(1e3 * 1e-6 * area * 10));
  const World w = spec.world();
  CHECK(w.shapes.back().aspectRatio() == 5);
  CHECK(w.params.cohesion_force == spec.params.cohesion_force);
  CHECK(spec.feeder(w).spec().box_height == spec.box_height);
  const DepositionLoop::Settings s = spec.loopSettings();
  CHECK(s.stop.series_every == 2000);   // 0.01 s at dt = 5e-6
  CHECK(s.snapshot_every == 100000);    // 0.5 s
  CHECK(s.stop.feed_stall_time == Approx(spec.landingDeadline()));  // stop.feed_stall_time = 0
  CHECK(s.checkpoint_every_seconds == 600);
  CHECK(spec.timeStepAdvice().safe_dt > 5e-6);
}

TEST_CASE("a box beyond what positions resolve is refused naming the key", "[config]") {
  CHECK_THROWS_WITH(DepositionSpec::from(scene("[box]\nwidth = 2e6\n")),
                    Contains("box.width = 2e+06") && Contains("more than the 1e+06 w positions resolve"));
  CHECK_THROWS_WITH(DepositionSpec::from(scene("[box]\nheight = 2e6\n")),
                    Contains("box.height = 2e+06: more than the 1e+06 w"));
  CHECK_THROWS_WITH(DepositionSpec::from(scene("[particles]\ncount = 16000000\naspect_ratio = 10\n")),
                    Contains("the box height derived from particles.count = 16000000") && Contains("set box.height"));
  CHECK_THROWS_WITH(DepositionSpec::from(scene("[feed]\nmode = \"fixed\"\ninsert_height = 5000\n")),
                    Contains("feed.insert_height = 5000 is above the box") && Contains("(derived; set box.height)"));
}

// Each key set to a value unlike its default and unlike the others' must land in its own field.
TEST_CASE("every scene key is read into its own field of the spec", "[config]") {
  const DepositionSpec spec = DepositionSpec::from(scene(
      "[particles]\ncount = 321\naspect_ratio = 4.5\n"
      "[model]\nbond_number = 7\nfriction = 0.31\nk_n = 1100\nk_t = 110\ngamma_n = 290\ngamma_t = 95\n"
      "cohesion_range = 2e-4\ndensity = 3e-6\ngravity = 9.5\n"
      "[integration]\ndt = 4e-6\nintegrator = \"verlet\"\n"
      "[box]\nwidth = 61\nheight = 700\n"
      "[feed]\nmode = \"fixed\"\ndrop_height = 2.5\ninsert_height = 650\nrate = 150\nmax_speed = 0.4\nmax_spin = 1.5\n"
      "[stop]\nke_orders = 3.5\nmax_relax_time = 4.5\nfeed_stall_time = 6.5\nmax_overlap = 0.04\nmax_steps = 123456\n"
      "[checkpoint]\nevery_minutes = 7.5\nevery_steps = 4321\nkeep = 4\n"
      "[output]\nsnapshot_interval = 0.25\nseries_interval = 0.02\nprogress_interval = 3.5\npicture = false\n"
      "in_situ = true\n"
      "[run]\nseed = 99\nthreads = 3\n"));
  CHECK(spec.count == 321);
  CHECK(spec.aspect_ratio == 4.5);
  CHECK(spec.bond_number == 7);
  CHECK(spec.gravity == 9.5);
  const ModelParams& p = spec.params;
  CHECK(p.gravity.x() == 0);
  CHECK(p.gravity.y() == -9.5);
  CHECK(p.mu == 0.31);
  CHECK(p.k_n == 1100);
  CHECK(p.k_t == 110);
  CHECK(p.gamma_n == 290);
  CHECK(p.gamma_t == 95);
  CHECK(p.cohesion_range == 2e-4);
  CHECK(p.density == 3e-6);
  CHECK(p.dt == 4e-6);
  CHECK(p.cohesion_force == Approx(7 * 3e-6 * areaMoments(makeRod(4.5)).area * 9.5));
  CHECK(spec.integrator == IntegratorKind::Verlet);
  CHECK(spec.box_width == 61);
  CHECK(spec.box_height == 700);
  CHECK(spec.box_height_given);
  const FeedSpec& f = spec.feed;
  CHECK(f.count == 321);
  CHECK(f.aspect_ratio == 4.5);
  CHECK(f.box_width == 61);
  CHECK(f.box_height == 700);
  CHECK(f.mode == FeedMode::FixedHeight);
  CHECK(f.drop_height == 2.5);
  CHECK(f.insert_height == 650);
  CHECK(f.rate == 150);
  CHECK(f.max_speed == 0.4);
  CHECK(f.max_spin == 1.5);
  CHECK(f.seed == 99);
  CHECK(spec.stop.ke_orders == 3.5);
  CHECK(spec.stop.max_relax_time == 4.5);
  CHECK(spec.stop.feed_stall_time == 6.5);
  CHECK(spec.stop.max_overlap == 0.04);
  CHECK(spec.stop.max_steps == 123456);
  CHECK(spec.checkpoint.every_minutes == 7.5);
  CHECK(spec.checkpoint.every_steps == 4321);
  CHECK(spec.checkpoint.keep == 4);
  CHECK(spec.output.snapshot_interval == 0.25);
  CHECK(spec.output.series_interval == 0.02);
  CHECK(spec.output.progress_interval == 3.5);
  CHECK_FALSE(spec.output.picture);
  CHECK(spec.output.in_situ);
  CHECK(spec.threads == 3);
}
