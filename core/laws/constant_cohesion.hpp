#pragma once
// Constant attraction F_c while the gap is within d_c (model.md), with its on/off step resolved
// inside the time step.
//
// Why: at Bo = 1e4 the attraction is 1e4 m g, so switching it on or off at a sampled step
// boundary gives an impulse error of up to F_c dt, a velocity kick of Bo g dt = 0.5 w/s at
// dt = 5e-6 (d = 2), on every contact that forms or breaks. Sampled that way a single cohesive
// bounce gains or loses ~25 % of its energy at dt = 1.25e-6 and never converges.
//
// The force sampled at t_n stands for the interval [t_n - dt/2, t_n + dt/2]. Along the gap's
// linear path g + g' (t - t_n), the fraction of that interval spent within d_c is
//   phi = clamp(1/2 + (d_c - g) / (|g'| dt), 0, 1),
// and F_c phi gives the step's exact impulse. Away from the range edge phi is 0 or 1, so the
// model is unchanged; as dt -> 0 it tends to the step. Features slightly beyond d_c can have
// phi > 0, which is why cohesive scenes detect features up to ModelParams::detectionRange().
#include <algorithm>
#include <cmath>

namespace rods::laws {

struct ConstantCohesion {
  double f_c;
  double range;  // d_c
  double dt;

  // gap = -delta; gap_rate = d(gap)/dt = (v_a - v_b) . n at the contact point.
  double attraction(double gap, double gap_rate) const {
    const double sweep = std::abs(gap_rate) * dt;
    if (!(sweep > 0.0)) return gap <= range ? f_c : 0.0;
    return f_c * std::clamp(0.5 + (range - gap) / sweep, 0.0, 1.0);
  }
};

}  // namespace rods::laws
