// Campaign files: a clear error for every kind of bad input, and the plan (run folders, the
// commands of each run, what a folder's contents make of it). No simulation runs here.
#include "test_dir.hpp"
#include <catch2/catch.hpp>

#include <filesystem>
#include <fstream>

#include "campaign.hpp"
#include "scene_config.hpp"
#include "hdf5_file.hpp"

using namespace rods;
using Catch::Contains;
namespace fs = std::filesystem;

namespace {

const std::string kGood = R"(
[campaign]
name = "t"
out = "OUTDIR"
aspect_ratios = [2.0, 5]
bond_numbers = [0.0, 1e4]
seeds = [1, 2]
parallel_runs = 2
threads_per_run = 1
[scene]
"particles.count" = 300
feed.drop_height = 1.0
"feed.mode" = "drop"
)";

CampaignSpec parse(const std::string& text) { return parseCampaign(text, "c.toml"); }

// kGood with one line replaced (or added when `from` is empty).
std::string edit(const std::string& from, const std::string& to) {
  std::string s = kGood;
  if (from.empty()) return s + to + "\n";
  const std::size_t at = s.find(from);
  REQUIRE(at != std::string::npos);
  return s.replace(at, from.size(), to);
}

std::string errorOf(const std::string& text) {
  try {
    parse(text);
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "(no error)";
}

fs::path scratch(const std::string& name) {
  const fs::path p = rods::test::scratchDir("rods_test_campaign_" + name);
  fs::remove_all(p);
  return p;
}

}  // namespace

TEST_CASE("a campaign file is read with its grid and scene keys", "[campaign]") {
  const CampaignSpec c = parse(kGood);
  CHECK(c.name == "t");
  CHECK(c.out == "OUTDIR");
  CHECK(c.aspect_ratios == std::vector<double>{2.0, 5.0});
  CHECK(c.bond_numbers == std::vector<double>{0.0, 1e4});
  CHECK(c.seeds == std::vector<std::int64_t>{1, 2});
  CHECK(c.parallel_runs == 2);
  CHECK(c.threads_per_run == 1);
  CHECK(c.average.automatic);
  // Quoted dotted keys and subtables alike (in key order); floats stay floats.
  CHECK(c.scene_sets == std::vector<std::string>{"feed.drop_height=1.0", "feed.mode=\"drop\"", "particles.count=300"});
}

TEST_CASE("bad campaign files are refused naming the key, the value and what is allowed", "[campaign]") {
  CHECK_THAT(errorOf(edit("threads_per_run = 1", "thread_per_run = 1")),
             Contains("unknown key 'campaign.thread_per_run'") && Contains("threads_per_run"));
  CHECK_THAT(errorOf(kGood + "[extra]\nx = 1\n"), Contains("unknown key 'extra'"));
  CHECK_THAT(errorOf(edit("seeds = [1, 2]", "seeds = []")), Contains("campaign.seeds = []") && Contains("at least one"));
  CHECK_THAT(errorOf(edit("aspect_ratios = [2.0, 5]", "aspect_ratios = []")), Contains("campaign.aspect_ratios = []"));
  CHECK_THAT(errorOf(edit("bond_numbers = [0.0, 1e4]", "")), Contains("campaign.bond_numbers is missing"));
  CHECK_THAT(errorOf(edit("out = \"OUTDIR\"", "")), Contains("campaign.out is missing"));
  CHECK_THAT(errorOf(edit("parallel_runs = 2", "parallel_runs = 0")),
             Contains("campaign.parallel_runs = 0") && Contains("integer from 1"));
  CHECK_THAT(errorOf(edit("parallel_runs = 2", "parallel_runs = 1.5")), Contains("campaign.parallel_runs = 1.5"));
  CHECK_THAT(errorOf(edit("threads_per_run = 1", "threads_per_run = -1")), Contains("campaign.threads_per_run = -1"));
  CHECK_THAT(errorOf(edit("threads_per_run = 1", "threads_per_run = 1\naverage_seconds = -0.1")),
             Contains("campaign.average_seconds = -0.1") && Contains("0: none"));
  CHECK_THAT(errorOf(edit("threads_per_run = 1", "threads_per_run = 1\naverage_seconds = \"often\"")),
             Contains("campaign.average_seconds = 'often'") && Contains("\"auto\""));
  CHECK(parseCampaign(edit("threads_per_run = 1", "threads_per_run = 1\naverage_seconds = 0"), "t").average.argument() == "0.0");
  CHECK(parseCampaign(edit("threads_per_run = 1", "threads_per_run = 1\naverage_seconds = 0.5"), "t").average.argument() == "0.5");
  CHECK_THAT(errorOf(edit("seeds = [1, 2]", "seeds = [1, 1]")), Contains("campaign.seeds") && Contains("twice"));
  CHECK_THAT(errorOf(edit("seeds = [1, 2]", "seeds = [1.5]")), Contains("campaign.seeds") && Contains("1.5"));
  CHECK_THAT(errorOf(edit("aspect_ratios = [2.0, 5]", "aspect_ratios = [0.5]")),
             Contains("campaign.aspect_ratios") && Contains("particles.aspect_ratio = 0.5") && Contains(">= 1"));
  CHECK_THAT(errorOf(edit("bond_numbers = [0.0, 1e4]", "bond_numbers = [-1.0]")),
             Contains("campaign.bond_numbers") && Contains("model.bond_number = -1"));
  CHECK_THAT(errorOf(edit("aspect_ratios = [2.0, 5]", "aspect_ratios = \"2\"")),
             Contains("campaign.aspect_ratios = '2'") && Contains("list of numbers"));
  CHECK_THAT(errorOf("[campaign\n"), Contains("c.toml:1") && Contains("TOML syntax error"));
  CHECK_THAT(errorOf("[scene]\n\"particles.count\" = 3\n"), Contains("[campaign] table is missing"));
}

TEST_CASE("bad scene keys are refused as rods deposit would refuse them", "[campaign]") {
  CHECK_THAT(errorOf(edit("", "\"particles.cont\" = 3")),
             Contains("[scene]") && Contains("unknown key 'particles.cont'") && Contains("particles.count"));
  CHECK_THAT(errorOf(edit("\"particles.count\" = 300", "\"particles.count\" = 0")),
             Contains("[scene] particles.count = 0") && Contains(">= 1"));
  CHECK_THAT(errorOf(edit("\"particles.count\" = 300", "\"particles.count\" = 300.0")),
             Contains("particles.count") && Contains("expected integer"));
  CHECK_THAT(errorOf(edit("\"feed.mode\" = \"drop\"", "\"feed.mode\" = \"pour\"")),
             Contains("feed.mode") && Contains("drop, fixed"));
  CHECK_THAT(errorOf(edit("", "\"model.bond_number\" = 5.0")),
             Contains("model.bond_number") && Contains("campaign.bond_numbers"));
  CHECK_THAT(errorOf(edit("", "\"run.threads\" = 2")), Contains("campaign.threads_per_run"));
  CHECK_THAT(errorOf(edit("", "\"run.seed\" = 2")), Contains("campaign.seeds"));
  CHECK_THAT(errorOf(edit("", "\"particles.count\" = [1, 2]")), Contains("particles.count"));
  // A box narrower than the longest rod of the grid: the message names that run.
  CHECK_THAT(errorOf(edit("", "\"box.width\" = 4.0")), Contains("d = 5") && Contains("box.width"));
}

TEST_CASE("the plan lists every run folder with its commands", "[campaign]") {
  const fs::path out = scratch("plan");
  const CampaignSpec c = parse(edit("OUTDIR", out.string()));
  const std::vector<PlannedRun> plan = planCampaign(c, "/x/rods");
  REQUIRE(plan.size() == 8);
  std::vector<std::string> names;
  for (const PlannedRun& r : plan) names.push_back(r.name);
  CHECK(names == std::vector<std::string>{"d2_bo0_seed1", "d2_bo0_seed2", "d2_bo1e4_seed1", "d2_bo1e4_seed2",
                                          "d5_bo0_seed1", "d5_bo0_seed2", "d5_bo1e4_seed1", "d5_bo1e4_seed2"});
  const PlannedRun& r = plan[6];
  CHECK(r.dir == (out / "d5_bo1e4_seed1").string());
  CHECK(r.state == RunState::New);
  CHECK(r.simulate == std::vector<std::string>{
                          "/x/rods", "deposit", "--set", "particles.aspect_ratio=5.0", "--set",
                          "model.bond_number=10000.0", "--set", "run.seed=1", "--set", "feed.drop_height=1.0",
                          "--set", "feed.mode=\"drop\"", "--set", "particles.count=300", "--out", r.dir,
                          "--threads", "1", "--quiet", "--overwrite"});
  CHECK(r.analyze == std::vector<std::string>{"/x/rods", "analyze", r.dir + "/run.h5", "--average", "auto",
                                              "--threads", "1"});
  // The command line builds exactly the scene the campaign checked.
  SceneConfig s;
  for (std::size_t k = 2; k + 1 < r.simulate.size() && r.simulate[k] == "--set"; k += 2) s.set(r.simulate[k + 1]);
  CHECK(s.real("particles.aspect_ratio") == 5.0);
  CHECK(s.real("model.bond_number") == 1e4);
  CHECK(s.integer("run.seed") == 1);
  CHECK(s.integer("particles.count") == 300);
  CHECK(!fs::exists(out));  // planning creates nothing
}

TEST_CASE("a dry run prints the plan and creates nothing", "[campaign]") {
  const fs::path out = scratch("dry");
  const fs::path file = rods::test::scratchDir("rods_test_campaign_dry.toml");
  std::ofstream(file) << edit("OUTDIR", out.string());
  CampaignOptions o;
  o.dry_run = true;
  CHECK(runCampaign(file.string(), "/x/rods", o) == 0);
  CHECK(!fs::exists(out));
  CHECK_THROWS_AS(runCampaign(file.string() + ".missing", "/x/rods", o), ConfigError);
  fs::remove(file);
}

TEST_CASE("the plan follows what each run folder holds", "[campaign]") {
  const fs::path out = scratch("state");
  const CampaignSpec c = parse(edit("OUTDIR", out.string()));
  // d2_bo0_seed1: checkpoints only (interrupted) -> resume, with the campaign's changeable keys.
  fs::create_directories(out / "d2_bo0_seed1" / "checkpoints");
  std::ofstream(out / "d2_bo0_seed1" / "checkpoints" / "step_000000001000.h5") << "x";
  // d2_bo0_seed2: finished, not analysed; d2_bo1e4_seed1: finished and analysed. Each stores
  // the scene of its run, as rods deposit does.
  const auto fakeRun = [&](const std::string& name, double bo, std::int64_t seed, bool analysed) {
    fs::create_directories(out / name);
    h5::File f((out / name / "run.h5").string(), h5::File::Create);
    SceneConfig s;
    s.set("particles.aspect_ratio=2.0");
    s.set("model.bond_number=" + std::to_string(bo));
    s.set("run.seed=" + std::to_string(seed));
    for (const std::string& a : c.scene_sets) s.set(a);
    f.setAttribute("/", "scene_toml", s.toToml());
    f.createGroup("/final");
    if (analysed) f.createGroup("/analysis");
  };
  fakeRun("d2_bo0_seed2", 0.0, 2, false);
  fakeRun("d2_bo1e4_seed1", 1e4, 1, true);

  const std::vector<PlannedRun> plan = planCampaign(c, "/x/rods");
  CHECK(plan[0].state == RunState::Resume);
  CHECK(plan[0].simulate == std::vector<std::string>{"/x/rods", "resume", plan[0].dir, "--threads", "1", "--quiet"});
  CHECK(plan[1].state == RunState::Analyze);
  CHECK(plan[1].simulate.empty());
  CHECK(plan[1].analyze.size() == 7);
  CHECK(plan[2].state == RunState::Done);
  CHECK(plan[2].analyze.empty());
  CHECK(plan[3].state == RunState::New);

  // --reanalyze: the analysed run is analysed again, from its stored averaged packing once it
  // has one; the others are planned as before.
  {
    const std::vector<PlannedRun> again = planCampaign(c, "/x/rods", true);
    CHECK(again[2].state == RunState::Analyze);
    CHECK(again[2].analyze == std::vector<std::string>{"/x/rods", "analyze", again[2].dir + "/run.h5", "--average",
                                                       "auto", "--threads", "1"});
    CHECK(again[1].analyze == plan[1].analyze);
    CHECK(again[0].state == RunState::Resume);
    h5::File((out / "d2_bo1e4_seed1" / "run.h5").string(), h5::File::ReadWrite).createGroup("/averaged_packing");
    CHECK(planCampaign(c, "/x/rods", true)[2].analyze[4] == "stored");
    // With no averaging asked for, /final is analysed again as it is, not the stored average.
    CampaignSpec at_rest = c;
    at_rest.average = CampaignAveraging{false, 0.0};
    CHECK(planCampaign(at_rest, "/x/rods", true)[2].analyze[4] == "0.0");
    CHECK(planCampaign(c, "/x/rods")[2].state == RunState::Done);
  }

  // A folder holding a run of another scene is refused, not skipped.
  std::string text = edit("\"particles.count\" = 300", "\"particles.count\" = 500");
  const CampaignSpec bigger = parse(text.replace(text.find("OUTDIR"), 6, out.string()));
  CHECK_THROWS_WITH(planCampaign(bigger, "/x/rods"),
                    Contains("d2_bo0_seed2") && Contains("particles.count: 300 -> 500"));
  fs::remove_all(out);
}

#ifdef RODS_SOURCE_DIR
TEST_CASE("the shipped campaign files parse", "[campaign]") {
  const std::string src = RODS_SOURCE_DIR;
  CHECK(loadCampaign(src + "/examples/campaign_paper.toml").aspect_ratios.size() == 2);
  CHECK(loadCampaign(src + "/examples/campaign_paper_fine.toml").aspect_ratios.size() == 2);
  CHECK(loadCampaign(src + "/examples/campaign_paper_d10_seed3.toml").seeds.size() == 1);
  CHECK(loadCampaign(src + "/examples/campaign_reduced.toml").seeds.size() == 2);
  const CampaignSpec tiny = loadCampaign(src + "/tests/data/campaign_tiny.toml");
  CHECK(tiny.aspect_ratios.size() * tiny.bond_numbers.size() * tiny.seeds.size() == 2);
}
#endif
