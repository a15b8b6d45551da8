#pragma once
// A deposition scene as typed values, read once from the parameter table (scene_config.hpp): the
// box with its derived sides, the model, the feed, the stop rule, the cadences. The world, the
// feeder, the time-step advice and the loop's settings are derived from it, and nothing else
// reads the scene's keys again.
#include <cstdint>
#include <string>

#include "deposition_loop.hpp"
#include "feeder.hpp"
#include "integrator.hpp"
#include "params.hpp"
#include "scene_config.hpp"
#include "stability.hpp"
#include "world.hpp"

namespace rods {

// Box sides and heights beyond this many widths are refused: positions must resolve the moves of
// about 1e-5 w per step, and double precision at 1e6 w resolves 1e-10 w.
inline constexpr double kMaxBoxExtent = 1e6;

struct DepositionSpec {
  // Reads every key and checks what they imply together (the box they build, where rods enter);
  // throws ConfigError naming the key that caused a problem, its value and the limit.
  static DepositionSpec from(const SceneConfig& scene);

  int count = 0;               // particles.count
  double aspect_ratio = 0;     // particles.aspect_ratio (d)
  double gravity = 0;          // model.gravity (|g|)
  double bond_number = 0;      // model.bond_number
  ModelParams params;          // model.*, integration.dt; cohesion_force from Bo and the rod's mass
  IntegratorKind integrator = IntegratorKind::Gear5;
  double box_width = 0, box_height = 0;  // as built (derived where the scene gives 0)
  bool box_height_given = false;         // box.height was set (not derived)
  FeedSpec feed;               // feed.*, run.seed, with the box
  struct Stop {
    double ke_orders = 0, max_relax_time = 0, feed_stall_time = 0, max_overlap = 0;
    std::uint64_t max_steps = 0;  // 0: no limit
  } stop;
  struct Checkpoints {
    double every_minutes = 0;
    std::uint64_t every_steps = 0;
    int keep = 0;
  } checkpoint;
  struct Output {
    double snapshot_interval = 0, series_interval = 0, progress_interval = 0;
    bool picture = false, in_situ = false;
  } output;
  int threads = 0;             // run.threads (0: all cores)

  // The box walls, the rod shape and the model (no particles yet).
  World world() const;
  // The feed of this scene into `w` (a world from world(): the rod is its last shape).
  Feeder feeder(const World& w) const;
  // The time step the scene affords (core/stability.hpp) from its rods, feed and box.
  TimeStepAdvice timeStepAdvice() const;
  // The deposition loop's stop rule and cadences.
  DepositionLoop::Settings loopSettings() const;

  // Height above the floor where rods enter (drop mode: above the deposit, at most).
  double insertionHeightAboveFloor() const;
  // Seconds a rod takes to fall from the insertion height.
  double fallTime() const;
  // Seconds after the last insertion by which every rod should have landed: twice the fall from
  // the insertion height, plus 1 s. Past it the relaxation clock starts anyway.
  double landingDeadline() const;
  // Seconds without an insertion, while rods are due, after which the feed counts as blocked.
  double feedStallTime() const;
  // The stop rule in words, with its numbers (printed before a run).
  std::string stopRuleSummary() const;
  // For a large run (20000 rods or more, or over an hour at 1 M particle-steps/s): its steps,
  // particle-steps, hours, memory and run-file size, as a line to print before it starts (empty
  // for a small run).
  std::string largeRunEstimate() const;
};

}  // namespace rods
