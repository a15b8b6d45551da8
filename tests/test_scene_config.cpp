// Scene files: defaults, round trip, and a clear error for every kind of bad input.
#include <catch2/catch.hpp>

#include "scene_config.hpp"

using namespace rods;
using Catch::Contains;

namespace {
SceneConfig parse(const std::string& text) { return SceneConfig::fromString(text, "scene.toml"); }
}  // namespace

TEST_CASE("the annotated defaults parse back to the defaults", "[config]") {
  const SceneConfig defaults;
  const SceneConfig parsed = parse(annotatedDefaults());
  CHECK(parsed.values() == defaults.values());
  CHECK(parse(defaults.toToml()).values() == defaults.values());
  CHECK(defaults.integer("particles.count") == 6000);
  CHECK(defaults.real("integration.dt") == 5e-6);
  CHECK(defaults.real("model.k_n") == 1e3);
  CHECK(defaults.text("feed.mode") == "drop");
}

TEST_CASE("values are read with their types; integers are accepted for numbers", "[config]") {
  const SceneConfig c = parse("[particles]\ncount = 12\naspect_ratio = 3\n[model]\nbond_number = 1e4\n");
  CHECK(c.integer("particles.count") == 12);
  CHECK(c.real("particles.aspect_ratio") == 3.0);
  CHECK(c.real("model.bond_number") == 1e4);
}

TEST_CASE("bad scene files are rejected naming the key, the value and what is allowed", "[config]") {
  CHECK_THROWS_WITH(parse("[particles]\ncout = 10\n"),
                    Contains("unknown key 'particles.cout'") && Contains("did you mean 'particles.count'"));
  CHECK_THROWS_WITH(parse("[feed]\nrat = 10\n"), Contains("did you mean 'feed.rate'"));
  CHECK_THROWS_WITH(parse("[particle]\ncount = 10\n"), Contains("did you mean 'particles.count'"));
  CHECK_THROWS_WITH(parse("count = 10\n"), Contains("inside a [section]"));
  CHECK_THROWS_WITH(parse("[particles]\ncount = \"many\"\n"),
                    Contains("particles.count") && Contains("expected integer"));
  CHECK_THROWS_WITH(parse("[particles]\ncount = 2.5\n"), Contains("expected integer"));
  CHECK_THROWS_WITH(parse("[feed]\nrate = -3\n"), Contains("feed.rate = -3") && Contains("must be > 0"));
  CHECK_THROWS_WITH(parse("[feed]\nrate = inf\n"), Contains("feed.rate") && Contains("finite"));
  CHECK_THROWS_WITH(parse("[model]\nfriction = nan\n"), Contains("model.friction") && Contains("finite"));
  CHECK_THROWS_WITH(parse("[particles]\naspect_ratio = 0.5\n"),
                    Contains("particles.aspect_ratio = 0.5") && Contains(">= 1"));
  CHECK_THROWS_WITH(parse("[particles]\ncount = 0\n"), Contains("particles.count = 0") && Contains(">= 1"));
  CHECK_THROWS_WITH(parse("[box]\nwidth = 4\n[particles]\naspect_ratio = 5\n"),
                    Contains("box.width = 4") && Contains("too narrow for a rod"));
  CHECK_THROWS_WITH(parse("[integration]\nintegrator = \"rk4\"\n"),
                    Contains("integration.integrator = \"rk4\"") && Contains("gear, verlet"));
  CHECK_THROWS_WITH(parse("[particles\ncount = 1\n"), Contains("scene.toml:1") && Contains("syntax"));
  CHECK_THROWS_WITH(SceneConfig::fromFile("/nonexistent/scene.toml"), Contains("/nonexistent/scene.toml"));
}

TEST_CASE("--set overrides with TOML values, bare words as strings, and the same checks", "[config]") {
  SceneConfig c;
  c.set("particles.count=42");
  c.set("feed.mode=fixed");
  c.set("model.bond_number = 1e3");
  CHECK(c.integer("particles.count") == 42);
  CHECK(c.text("feed.mode") == "fixed");
  CHECK(c.real("model.bond_number") == 1e3);
  CHECK_THROWS_WITH(c.set("feed.mode=sideways"), Contains("allowed values are drop, fixed"));
  CHECK_THROWS_WITH(c.set("particles.cont=3"), Contains("did you mean 'particles.count'"));
  CHECK_THROWS_WITH(c.set("no-equals-sign"), Contains("section.key=value"));
  CHECK_THROWS_WITH(c.set("box.width=1"), Contains("too narrow for a rod"));
}

