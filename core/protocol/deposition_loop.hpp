#pragma once
// The paper's deposition protocol as a loop (docs/output.md, "The protocol"): feed rods at the
// top, step, guard the state, keep the cadences of series rows, snapshots, checkpoints and
// progress, and stop by the stop rule. It knows nothing of files or terminals: observers
// (deposition_observer.hpp) are told what happens and write, keep or print it.
#include <chrono>
#include <cstdint>
#include <functional>
#include <vector>

#include "deposition_observer.hpp"
#include "feeder.hpp"
#include "loop_stepper.hpp"
#include "run_progress.hpp"
#include "stop_rule.hpp"
#include "world.hpp"

namespace rods {

class DepositionLoop {
 public:
  struct Settings {
    StopRule stop;
    double feed_rate = 200;              // feed.rate asked for (rods per simulated second)
    double landing_deadline = 1;         // s after the last insertion: the relaxation clock starts anyway
    double max_overlap = 0.05;           // stop.max_overlap (w): the overlap guard
    std::uint64_t snapshot_every = 1;    // steps between snapshots (series rows: stop.series_every)
    std::uint64_t checkpoint_every_steps = 0;  // 0: none by count
    double checkpoint_every_seconds = 0;       // wall seconds; 0: none by time
    double progress_every_seconds = 0;         // wall seconds; 0: no progress
  };

  // The loop steps `world` with `stepper` (made for that world) and feeds it with `feeder`;
  // `progress` is the run's, updated as it goes (what a checkpoint stores).
  DepositionLoop(const Settings& settings, World& world, Feeder& feeder, RunProgress& progress, LoopStepper& stepper);
  // Observers are told in the order they were added.
  void addObserver(DepositionObserver& observer) { observers_.push_back(&observer); }
  // Asked before every step; a non-zero answer (a signal number) interrupts the run.
  void setInterruptCheck(std::function<int()> check) { interrupted_ = std::move(check); }
  // Runs to the stop rule, an interruption or a guard; a continuation already at its stop takes
  // no step. `fresh`: a new run (observers write its first snapshot).
  LoopOutcome run(bool fresh);

  std::uint64_t stepsRun() const { return world_.step - steps_at_start_; }
  // Wall seconds of all sessions so far (the progress's, plus this run's).
  double wallSeconds() const;
  // Rods inserted per simulated second so far, or over the whole feed once it is done.
  double achievedRate() const;

 private:
  template <class Call>
  void tell(Call call) {
    for (DepositionObserver* o : observers_) call(*o);
  }
  // The progress as of now: what a checkpoint of the state records.
  const RunProgress& currentProgress();
  void feed();
  // Measures the series row's quantities, runs the energy guard, tells the row and judges the
  // stop rule; returns the guard's diagnostic (empty: passed).
  std::string seriesRow(std::string& stop);
  LoopStatus status();
  LoopOutcome unstable(const std::string& why);
  // The steps after which the loop passes the contacts to its observers, which store their
  // forces (series rows, checkpoints, the step limit, every 256th step for the checkpoints by
  // time; an interruption asks for one more step): the stepper keeps the contact forces of those
  // steps only.
  bool contactsWantedAfter(std::uint64_t step) const;

  Settings s_;
  World& world_;
  Feeder& feeder_;
  RunProgress& pr_;
  LoopStepper& stepper_;
  std::vector<DepositionObserver*> observers_;
  std::function<int()> interrupted_;

  using Clock = std::chrono::steady_clock;
  Clock::time_point t0_ = Clock::now(), time_at_last_series_ = t0_;
  double wall_before_ = 0, time_before_ = 0;
  std::uint64_t steps_at_start_ = 0, steps_at_last_series_ = 0;
  double steps_per_s_ = 0;
  double rate_check_time_ = 0;  // the feed rate is judged after a tenth of the requested feed time
  bool rate_warned_ = false;    // once per process: the band keeps limiting it
};

}  // namespace rods
