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
