#pragma once
// What the deposition loop tells the world outside it: the run file, the checkpoint folder and
// the progress printer (apps/) are observers; so is a test's recorder. Every callback has an
// empty default. An observer may throw to end the run (a full disk); the loop does not catch.
#include <cstdint>
#include <string>

#include "run_progress.hpp"
#include "series_row.hpp"
#include "settlement.hpp"
#include "world.hpp"

namespace rods {

// The state of a run for a progress line.
struct LoopStatus {
  enum class Phase { Feeding, Landing, Relaxing } phase = Phase::Feeding;
  int inserted = 0, count = 0;
  int rods_in_flight = 0;        // feeding and landing only
  double time = 0;
  double steps_per_second = 0;   // over the last series interval
  double sim_rate = 0;           // simulated seconds per wall second in this process
  double feed_rate = 0, feed_rate_requested = 0;  // rods per simulated second
  double since_last_insertion = 0, landing_deadline = 0;
  double ke = 0, ke_decades = 0, ke_orders = 0, max_overlap = 0;
};

// How the loop ended.
struct LoopOutcome {
  enum class Kind {
    Stopped,      // by the stop rule: reason says which
    Interrupted,  // by a signal (signal)
    Unstable      // by a guard: reason is the diagnostic, at step/time
  } kind = Kind::Stopped;
  std::string reason;
  int signal = 0;
  std::uint64_t step = 0;
  double time = 0;
  Settlement settlement;   // of the final state (Stopped only)
  double feed_rate = 0;    // rods inserted per simulated second over the feed
};

class DepositionObserver {
 public:
  virtual ~DepositionObserver() = default;
  // Before the first step (there may be none: a continuation at its stop). `fresh`: a new run.
  // The state is the World and its contacts (the stepper's, key-ordered).
  virtual void started(const World&, const ContactList&, const RunProgress&, bool /*fresh*/) {}
  virtual void seriesRow(const SeriesRow&) {}
  virtual void snapshotDue(const World&) {}
  // A series row's state passed the guards; `stopping`: the run ends at this step.
  virtual void goodState(const World&, const ContactList&, const RunProgress&, bool /*stopping*/) {}
  // The step or wall-time cadence of checkpoints.
  virtual void checkpointDue(const World&, const ContactList&, const RunProgress&) {}
  virtual void progress(const LoopStatus&) {}
  // Once per process: the feed runs below 90 % of the rate asked for.
  virtual void feedBehind(double /*achieved*/, double /*requested*/, double /*time*/) {}
  // The end, whatever ended it; the state is not one to keep when the outcome is Unstable.
  virtual void finished(const World&, const ContactList&, const RunProgress&, const LoopOutcome&) {}
};

}  // namespace rods
