#pragma once
// The paper's deposition protocol as a run: build the box from a scene, feed rods slowly at the
// top, relax until the kinetic energy has fallen the requested number of decades (or the time
// cap), writing the HDF5 run file, its XDMF index and a picture of the final packing.
#include <cstdint>
#include <functional>
#include <stdexcept>
#include <string>
#include <vector>

#include "checkpoint.hpp"
#include "run_file.hpp"
#include "scene_config.hpp"
#include "scene_spec.hpp"
#include "world.hpp"

namespace rods {

struct DepositionOptions {
  std::string out_dir = "out";
  int threads = -1;          // < 0: the scene's run.threads
  bool quiet = false;        // no progress lines
  bool allow_unsafe_dt = false;  // run even if integration.dt exceeds the safe time step
  bool overwrite = false;    // deposit: delete a run the output folder holds (else refuse)
  CheckpointHooks checkpoint_hooks;  // tests only (apps/test_hooks.hpp)
  std::function<void()> run_file_flush_hook;  // tests only (RunFile::setFlushHook)
};

// A run stopped by a guard (non-finite state, too deep an overlap, energy rising without input);
// the message is the diagnostic, with the checkpoint of the last good state.
struct RunUnstable : std::runtime_error {
  using std::runtime_error::runtime_error;
};

struct DepositionResult {
  std::string stop_reason;
  bool already_finished = false;  // resume of a finished run that its settings keep finished: nothing done
  int signal = 0;              // SIGINT or SIGTERM when interrupted (0: ran to its stop)
  std::string checkpoint_file; // the last checkpoint written (resume from it)
  std::uint64_t steps = 0;
  double sim_time = 0, wall_seconds = 0;
  int inserted = 0;
  double kinetic_energy_per_particle = 0;
  double area_fraction = 0;  // of the bulk, see docs/output.md
  std::string run_file, xdmf_file, picture_file;
  Settlement settlement;  // of the final state (when it ran to its stop)
  double feed_rate = 0;     // rods inserted per simulated second over the feed (the band may limit it)
  double feed_rate_requested = 0;  // feed.rate
  int count = 0;                   // particles.count
  double feed_seconds = 0;  // simulated time of the feed (to the last insertion, or to the end)
  // The Verlet skin (in w) and the steps of this process that found their candidate pairs.
  double skin = 0;
  std::uint64_t steps_run = 0, pair_findings = 0;
};

// Runs a deposition; throws ConfigError for a bad output folder, one that holds a run (unless
// options.overwrite), one that another process holds (FolderBusy), or an unsafe time step
// (unless allowed) before any work, RunUnstable when a guard stops it. Checkpoints go
// to OUT/checkpoints (periodically, on SIGINT/SIGTERM, at the end); a signal stops the run
// cleanly with result.signal set.
DepositionResult runDeposition(const SceneConfig& scene, const DepositionOptions& options);

// Continues a run from a run folder (its newest good checkpoint; bad ones are reported and
// skipped) or from one checkpoint file, appending to the run's file. `sets` may change output,
// stop and checkpoint settings and run.threads; a physics key throws ConfigError listing what
// differs, and so does a stop.max_steps below the step reached. A finished run whose stop rule
// still holds under the new settings is left as it is (result.already_finished). Holds the run
// folder's lock (FolderBusy if another process has it). options.out_dir is ignored.
DepositionResult resumeDeposition(const std::string& run_dir_or_checkpoint,
                                  const std::vector<std::string>& sets, const DepositionOptions& options);

// Area fraction of the bulk as `rods analyze` measures it (analysis::bulkRegion, clipped rod
// areas: core/analysis/density_profile.hpp), on this state rather than the time-averaged one.
double bulkAreaFraction(const World& w, double box_width);

}  // namespace rods
