// The campaign's plan: what each run folder holds, hence what is done with it.
#include <filesystem>

#include "campaign.hpp"
#include "checkpoint.hpp"
#include "hdf5_file.hpp"
#include "run_file.hpp"
#include "run_schema.hpp"
#include "scene_config.hpp"

namespace rods {

namespace rs = run_schema;
namespace fs = std::filesystem;

const char* toString(RunState s) {
  switch (s) {
    case RunState::New: return "new";
    case RunState::Resume: return "resume";
    case RunState::Analyze: return "analyze";
    default: return "done";
  }
}

namespace {

// A folder reused for another scene would be skipped or resumed silently: refuse it.
void checkSameScene(const std::string& run_file, const SceneConfig& planned, const std::string& name) {
  std::string stored;
  try {
    stored = h5::File(run_file, h5::File::ReadOnly).attributeText(rs::kRoot, rs::kSceneToml);
  } catch (const std::exception&) {
    return;  // unreadable: resume repairs or replaces it
  }
  const std::vector<std::string> diff = fixedKeyDifferences(SceneConfig::fromString(stored, run_file), planned);
  if (diff.empty()) return;
  std::string list;
  for (const std::string& d : diff) list += "\n  " + d;
  throw ConfigError(run_file + " holds another scene than the campaign's run " + name + " (stored -> campaign):" +
                    list + "\nremove that run folder or choose another campaign.out");
}

}  // namespace

namespace {

// One grid point's run: its folder's state and the commands that carry it on.
PlannedRun planRun(const CampaignSpec& c, double d, double bo, std::int64_t seed, const std::string& rods,
                   bool reanalyze) {
  const std::string threads = std::to_string(c.threads_per_run);
  PlannedRun r;
  r.name = runName(d, bo, seed);
  r.dir = (fs::path(c.out) / r.name).string();
  r.aspect_ratio = d;
  r.bond_number = bo;
  r.seed = seed;
  const std::string run_file = r.dir + "/run.h5";
  const SceneConfig scene = runScene(c, d, bo, seed);
  if (fs::exists(run_file)) checkSameScene(run_file, scene, r.name);
  if (runFileHasGroup(run_file, rs::kFinal))
    r.state = runFileHasGroup(run_file, rs::kAnalysis) ? RunState::Done : RunState::Analyze;
  else
    r.state = CheckpointFolder(r.dir).newestFirst().empty() ? RunState::New : RunState::Resume;

  if (r.state == RunState::New) {
    r.simulate = {rods, "deposit"};
    for (const std::string& a : gridSets(d, bo, seed)) r.simulate.insert(r.simulate.end(), {"--set", a});
    for (const std::string& a : c.scene_sets) r.simulate.insert(r.simulate.end(), {"--set", a});
    // Nothing usable is there (at most a run file killed before its first checkpoint).
    r.simulate.insert(r.simulate.end(), {"--out", r.dir, "--threads", threads, "--quiet", "--overwrite"});
  } else if (r.state == RunState::Resume) {
    // The campaign's output, stop and checkpoint keys apply to the rest of the run too.
    r.simulate = {rods, "resume", r.dir};
    for (const std::string& a : c.scene_sets)
      if (changeableOnResume(a.substr(0, a.find('=')))) r.simulate.insert(r.simulate.end(), {"--set", a});
    r.simulate.insert(r.simulate.end(), {"--threads", threads, "--quiet"});
  }
  std::string average = c.average.argument();
  if (reanalyze && r.state == RunState::Done) {
    r.state = RunState::Analyze;
    if (!c.average.none() && runFileHasGroup(run_file, rs::kAveragedPacking)) average = "stored";
  }
  if (r.state != RunState::Done) r.analyze = {rods, "analyze", run_file, "--average", average, "--threads", threads};
  return r;
}

}  // namespace

std::vector<PlannedRun> planCampaign(const CampaignSpec& c, const std::string& rods, bool reanalyze) {
  std::vector<PlannedRun> plan;
  for (double d : c.aspect_ratios)
    for (double bo : c.bond_numbers)
      for (std::int64_t seed : c.seeds) plan.push_back(planRun(c, d, bo, seed, rods, reanalyze));
  return plan;
}

std::vector<std::string> runNames(const CampaignSpec& c) {
  std::vector<std::string> names;
  for (double d : c.aspect_ratios)
    for (double bo : c.bond_numbers)
      for (std::int64_t seed : c.seeds) names.push_back(runName(d, bo, seed));
  return names;
}

PlannedRun planOneRun(const CampaignSpec& c, const std::string& name, const std::string& rods) {
  for (double d : c.aspect_ratios)
    for (double bo : c.bond_numbers)
      for (std::int64_t seed : c.seeds)
        if (runName(d, bo, seed) == name) return planRun(c, d, bo, seed, rods, false);
  const std::vector<std::string> names = runNames(c);
  std::string list;
  for (std::size_t i = 0; i < names.size() && i < 6; ++i) list += (i ? ", " : "") + names[i];
  if (names.size() > 6) list += ", ... (" + std::to_string(names.size()) + " in all)";
  throw ConfigError("--run " + name + ": campaign " + c.name + " (" + c.source + ") has no such run; its runs are " +
                    list);
}

}  // namespace rods
