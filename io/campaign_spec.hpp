#pragma once
// The campaign file (format in examples/campaign_reduced.toml), read once into a typed
// `CampaignSpec`: the grid (aspect ratio d x Bond number Bo x seed), how many runs at once, the
// averaging of each analysis and the scene keys every run shares. Each grid point's scene is
// built exactly as its `rods deposit --set ...` command line builds it.
#include <cstdint>
#include <string>
#include <vector>

#include "scene_config.hpp"

namespace rods {

// campaign.average_seconds: `rods analyze --average` of each finished run.
struct CampaignAveraging {
  bool automatic = true;  // "auto": windows doubling until the averaged network balances
  double seconds = 0;     // one window of this length when not automatic; 0: /final as it is
  bool none() const { return !automatic && seconds == 0; }
  std::string argument() const;  // the --average value: "auto" or the seconds ("0.5", "0.0")
};

struct CampaignSpec {
  std::string source;  // file name, for messages
  std::string name;
  std::string out;     // campaign folder (relative paths: to the current folder)
  std::vector<double> aspect_ratios, bond_numbers;
  std::vector<std::int64_t> seeds;
  int parallel_runs = 1;    // children at once
  int threads_per_run = 1;  // --threads of each child (0: all cores)
  CampaignAveraging average;
  std::vector<std::string> scene_sets;  // "section.key=value" (TOML value), applied to every run
};

// Throws ConfigError naming the file, the key, the value and what is allowed; every run's scene
// is checked as `rods deposit` would check it.
CampaignSpec parseCampaign(const std::string& toml_text, const std::string& source_name);
CampaignSpec loadCampaign(const std::string& path);

// A grid point: the --set values of its `rods deposit`, its scene (built exactly as that command
// line builds it) and its folder name d<d>_bo<Bo>_seed<s>.
std::vector<std::string> gridSets(double d, double bo, std::int64_t seed);
SceneConfig runScene(const CampaignSpec& c, double d, double bo, std::int64_t seed);
std::string runName(double d, double bo, std::int64_t seed);
// Short form of a grid value: 2, 2.5, 0, 500, 1e3, 2.5e4 (folder names, the summary).
std::string compactNumber(double x);

}  // namespace rods
