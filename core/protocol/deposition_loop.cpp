#include "deposition_loop.hpp"

#include <algorithm>
#include <stdexcept>

#include "deposition_guards.hpp"
#include "in_flight.hpp"

namespace rods {

DepositionLoop::DepositionLoop(const Settings& settings, World& world, Feeder& feeder, RunProgress& progress,
                               LoopStepper& stepper)
    : s_(settings), world_(world), feeder_(feeder), pr_(progress), stepper_(stepper) {
  rate_check_time_ = std::max(0.1, 0.1 * double(s_.stop.count) / s_.feed_rate);
}

double DepositionLoop::wallSeconds() const {
  return wall_before_ + std::chrono::duration<double>(Clock::now() - t0_).count();
}

double DepositionLoop::achievedRate() const {
  const double t = pr_.feed_end_time >= 0 ? pr_.feed_end_time : world_.time;
  return t > 0 ? double(feeder_.inserted()) / t : 0.0;
}

const RunProgress& DepositionLoop::currentProgress() {
  pr_.feeder_inserted = feeder_.inserted();
  pr_.feeder_random = feeder_.randomState();
  pr_.wall_seconds = wallSeconds();
  return pr_;
}

void DepositionLoop::feed() {
  World& w = world_;
  const int before = w.particles.size();
  if (!feeder_.done() && feeder_.feed(w, w.time) > 0) {
    pr_.last_insertion_time = w.time;
    for (int i = before; i < w.particles.size(); ++i) pr_.energy_in += mechanicalEnergy(w, i);
    stepper_.particlesChanged();
  }
}

bool DepositionLoop::contactsWantedAfter(std::uint64_t step) const {
  return step % s_.stop.series_every == 0 || (step & 255) == 0 ||
         (s_.checkpoint_every_steps > 0 && step % s_.checkpoint_every_steps == 0) ||
         (s_.stop.max_steps > 0 && step >= s_.stop.max_steps);
}

std::string DepositionLoop::seriesRow(std::string& stop) {
  World& w = world_;
  RunProgress& pr = pr_;
  const auto now = Clock::now();
  const double wall = std::chrono::duration<double>(now - time_at_last_series_).count();
  steps_per_s_ = wall > 0 ? double(w.step - steps_at_last_series_) / wall : 0;
  steps_at_last_series_ = w.step;
  time_at_last_series_ = now;
  const int n = w.particles.mobileCount();
  const StepStats& stats = stepper_.lastStats();
  pr.ke = n > 0 ? w.kineticEnergy() / n : 0;
  if (std::string why = energyProblem(w, pr, stats); !why.empty()) return why;
  SeriesRow row{w.time, double(feeder_.inserted()), pr.ke, double(stats.contacts), stats.max_overlap, steps_per_s_};
  if (const auto in_situ = stepper_.inSitu(n)) {
    row.coordination = in_situ->coordination;
    row.kinetic_rotational = in_situ->kinetic_rotational;
  }
  tell([&](DepositionObserver& o) { o.seriesRow(row); });
  if (!rate_warned_ && pr.feed_end_time < 0 && w.time >= rate_check_time_ && achievedRate() < 0.9 * s_.feed_rate) {
    rate_warned_ = true;
    tell([&](DepositionObserver& o) { o.feedBehind(achievedRate(), s_.feed_rate, w.time); });
  }
  stop = s_.stop.feedStall(pr, w, feeder_.inserted());
  if (pr.feed_end_time >= 0 && pr.landed_time < 0) {
    // The clock starts when the deposit has received the last rod (or at the deadline, for rods
    // that never come to touch anything).
    if (rodsInFlight(w, stepper_.contacts()) == 0 || w.time - pr.feed_end_time >= s_.landing_deadline)
      pr.landed_time = w.time;
  }
  if (pr.landed_time >= 0) {
    pr.ke_ref = std::max(pr.ke_ref, pr.ke);  // the peak since the last rod landed
    stop = s_.stop.relaxation(pr, w);       // the step limit is judged at every step
  }
  return {};
}

LoopStatus DepositionLoop::status() {
  const World& w = world_;
  LoopStatus st;
  st.phase = pr_.feed_end_time < 0 ? LoopStatus::Phase::Feeding
             : pr_.landed_time < 0 ? LoopStatus::Phase::Landing
                                   : LoopStatus::Phase::Relaxing;
  if (st.phase != LoopStatus::Phase::Relaxing) st.rods_in_flight = rodsInFlight(w, stepper_.contacts());
  st.inserted = feeder_.inserted();
  st.count = s_.stop.count;
  st.time = w.time;
  st.steps_per_second = steps_per_s_;
  const double wall = std::chrono::duration<double>(Clock::now() - t0_).count();
  st.sim_rate = (w.time - time_before_) / std::max(wall, 1e-9);
  st.feed_rate = achievedRate();
  st.feed_rate_requested = s_.feed_rate;
  st.since_last_insertion = w.time - pr_.feed_end_time;
  st.landing_deadline = s_.landing_deadline;
  st.ke = pr_.ke;
  st.ke_decades = keDecades(pr_);
  st.ke_orders = s_.stop.ke_orders;
  st.max_overlap = stepper_.lastStats().max_overlap;
  return st;
}

LoopOutcome DepositionLoop::unstable(const std::string& why) {
  LoopOutcome out;
  out.kind = LoopOutcome::Kind::Unstable;
  out.reason = why;
  out.step = world_.step;
  out.time = world_.time;
  RunProgress pr = pr_;
  pr.wall_seconds = wallSeconds();
  tell([&](DepositionObserver& o) { o.finished(world_, stepper_.contacts(), pr, out); });
  return out;
}

LoopOutcome DepositionLoop::run(bool fresh) {
  World& w = world_;
  t0_ = time_at_last_series_ = Clock::now();
  wall_before_ = pr_.wall_seconds;
  time_before_ = w.time;
  steps_at_start_ = steps_at_last_series_ = w.step;
  auto last_progress = t0_, last_checkpoint = t0_;
  const auto checkpoint = [&] {
    const RunProgress& pr = currentProgress();
    tell([&](DepositionObserver& o) { o.checkpointDue(w, stepper_.contacts(), pr); });
    last_checkpoint = Clock::now();
  };

  LoopOutcome out;
  // A continuation may already be at its stop (a checkpoint taken at the stop step, then a crash
  // before the final state was written; or a step limit it reached): no step is taken.
  std::string stop = s_.stop.reasonAt(pr_, w);
  {
    const RunProgress& pr = currentProgress();
    tell([&](DepositionObserver& o) { o.started(w, stepper_.contacts(), pr, fresh); });
  }
  int pending_signal = 0;  // an interruption that waits for a step that keeps its contacts' forces
  while (stop.empty()) {
    if (interrupted_ || pending_signal) {
      if (const int signal = pending_signal ? pending_signal : interrupted_()) {
        if (stepper_.contactForcesKept()) {  // the checkpoint stores them
          out.kind = LoopOutcome::Kind::Interrupted;
          out.signal = signal;
          break;
        }
        pending_signal = signal;  // one more step, which keeps them
      }
    }
    feed();
    if (pending_signal || contactsWantedAfter(w.step + 1)) stepper_.recordForcesOfNextStep();
    try {
      stepper_.step();
    } catch (const std::runtime_error& e) {
      return unstable(e.what());
    }
    if (pr_.feed_end_time < 0 && feeder_.done()) pr_.feed_end_time = w.time;
    if (stepper_.lastStats().max_overlap > s_.max_overlap) return unstable(deepestContact(w, stepper_, s_.max_overlap));

    const bool series = w.step % s_.stop.series_every == 0;
    if (series)
      if (const std::string why = seriesRow(stop); !why.empty()) return unstable(why);
    if (w.step % s_.snapshot_every == 0) tell([&](DepositionObserver& o) { o.snapshotDue(w); });
    if (series) {
      const RunProgress& pr = currentProgress();
      tell([&](DepositionObserver& o) { o.goodState(w, stepper_.contacts(), pr, !stop.empty()); });
    }
    if (stop.empty()) stop = s_.stop.stepLimit(w);
    if (s_.checkpoint_every_steps > 0 && w.step % s_.checkpoint_every_steps == 0 && stop.empty()) checkpoint();

    if ((w.step & 255) == 0) {
      const auto now = Clock::now();
      if (s_.checkpoint_every_seconds > 0 &&
          std::chrono::duration<double>(now - last_checkpoint).count() >= s_.checkpoint_every_seconds)
        checkpoint();
      if (s_.progress_every_seconds > 0 &&
          std::chrono::duration<double>(now - last_progress).count() >= s_.progress_every_seconds) {
        last_progress = now;
        const LoopStatus st = status();
        tell([&](DepositionObserver& o) { o.progress(st); });
      }
    }
  }
  if (out.kind == LoopOutcome::Kind::Stopped) {
    out.reason = stop;
    out.settlement = s_.stop.settlementOf(pr_, w, stepper_.contacts());
    out.feed_rate = achievedRate();
  }
  out.step = w.step;
  out.time = w.time;
  const RunProgress& pr = currentProgress();
  tell([&](DepositionObserver& o) { o.finished(w, stepper_.contacts(), pr, out); });
  return out;
}

}  // namespace rods
