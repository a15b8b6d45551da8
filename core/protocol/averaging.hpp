#pragma once
// The time-averaged packing of a run's final state, for stresses that mean something when the
// packing still rings.
//
// Why: the dashpots act on m_eff times the relative velocity at each contact, which is damping
// proportional to the contact stiffness, so a mode of frequency omega decays at
// gamma_N m omega^2 / (2 k). Soft modes (a rod rocking on two close contacts, a cluster on a
// hinge) decay ~ (omega_contact / omega)^2 more slowly than a head-on contact: for seconds, not
// milliseconds (tests/test_energy.cpp). At Bo = 1e4 their force swings are hundreds of m g, far
// above the weight-driven stresses the paper measures. Their time average over many periods is
// the network's equilibrium (the oscillation is linear about it), so the analysis can use it.
// The averaging is a protocol beside the deposition loop: it knows no files or threads; the
// stepper and the stop check are given (apps/averaged_packing.hpp gives the graph stepper).
#include <cstdint>
#include <functional>
#include <memory>

#include "loop_stepper.hpp"
#include "analysis/packing.hpp"
#include "world.hpp"

namespace rods {

// The first window of the automatic averaging: ~10 periods of the slow rocking modes seen in d = 2
// piles (45-70 Hz), 40000 steps at dt = 5e-6. On a 200-rod Bo = 1e4 pile the median force
// imbalance per rod fell from 4.9 m g (instantaneous) to 1.1, 0.035, 0.004 and 0.0009 m g for
// windows of 0.05, 0.1, 0.2 and 0.4 s. Longer rods rock more slowly (a hinge's frequency falls
// roughly as d^{-3/2}), so the automatic mode doubles the window until the imbalance is small.
inline constexpr double kDefaultAveragingSeconds = 0.2;
inline constexpr double kAveragingTolerance = 0.05;  // median |sum F + m g| / m g
inline constexpr double kMaxAveragingWindow = 1.6;   // seconds: at most 0.2 + 0.4 + ... + 1.6 = 3 s
// The longest window one may ask for (20 million steps at dt = 5e-6: hours for a paper pile).
inline constexpr double kMaxRequestedAveragingSeconds = 100.0;

struct AveragingReport {
  double seconds = 0;               // the window actually averaged
  std::uint64_t steps = 0;
  double ke_start = 0, ke_end = 0;  // KE/rod at the window's ends
  // |sum of averaged forces on a rod + its weight| / (m g): 0 for a network at rest.
  double residual_median = 0, residual_p90 = 0;
  double residual_start_median = 0;  // the same for the instantaneous state averaging started from
  int contacts = 0;                 // feature contacts that carried force in the window
  // Median distance of the averaged rod centres from where the run ended (w): ~0 for a packing
  // that only rings, larger when it was still settling (then the averages describe a later state).
  double displacement_median = 0;
  int windows = 1;                  // windows tried (automatic mode)
  double total_seconds = 0;         // simulated in all windows
};

// A stepper for the state it is given (one per window: made after the window's start state is read).
using AveragingStepper = std::function<std::unique_ptr<LoopStepper>(World& w, ContactList history)>;
// Asked every 256 steps with the step and the window's steps; throws to abandon the average.
using AveragingStopCheck = std::function<void(std::uint64_t step, std::uint64_t steps)>;

// Continues the state (w and its contacts with their springs: the run's final state) for
// `seconds` with the same physics and returns the packing made of Hann-weighted time averages: rod positions and angles,
// contact points and contact forces (a contact absent at a step counts as zero force there). Rods
// are in the run file's order (mobile particles by dense index at the start), walls are -1.
// Deterministic: the same state gives the same averages. The state is advanced to the window's end.
analysis::Packing averagedPacking(World& w, ContactList& contacts, double seconds,
                                  const AveragingStepper& make_stepper, const AveragingStopCheck& stop_check,
                                  AveragingReport& report);

// Called after each window of the automatic mode with its number (1, 2, ...) and its report:
// progress for long averages (a 0.8 s window of 3000 rods takes minutes).
using WindowDone = std::function<void(int window, const AveragingReport& report)>;

// Automatic mode: windows of `first_seconds`, then twice as long each time, continuing the state,
// until the averaged network's median force imbalance is at most `tolerance` m g or the window
// reached `max_window` seconds; returns the last window's packing (report.windows, total_seconds).
analysis::Packing balancedAveragedPacking(World& w, ContactList& contacts, double first_seconds, double max_window,
                                          double tolerance, const AveragingStepper& make_stepper,
                                          const AveragingStopCheck& stop_check,
                                          AveragingReport& report, const WindowDone& on_window = {});

}  // namespace rods
