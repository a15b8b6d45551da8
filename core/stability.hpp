#pragma once
// The time step a scene can afford. The stiffest contact mode is estimated from the largest
// expected overlap (an impact, the weight of the column, cohesion), the smallest effective mass
// a contact sees (two rods touching at their tips, rotation included), and the damping rates;
// the integrator's stability limit on that mode comes from a linear analysis of one step on
// x'' = -omega^2 x - g x' (the spectral radius of its update matrix).
#include <string>

#include "integrator.hpp"
#include "params.hpp"

namespace rods {

// Loads and inertia of the scene's particles (w = 1 units).
struct ContactScales {
  double mass = 0;            // of one particle
  double inertia = 0;         // about its centre
  double lever = 0;           // largest distance of a contact point from the centre
  double impact_speed = 0;    // fastest expected approach speed
  double column_force = 0;    // largest static force on one contact from the weight above
};

struct TimeStepAdvice {
  double overlap = 0;         // largest expected overlap (w)
  std::string overlap_cause;  // "impact", "weight of the column" or "cohesion + weight"
  double omega_normal = 0, damping_normal = 0;  // stiffest normal mode (1/s) and its damping rate
  double omega_tangential = 0, damping_tangential = 0;
  double period = 0;          // 2 pi / omega_normal
  double critical_dt = 0;     // stability limit of the integrator on these modes
  double safe_dt = 0;         // half of it
  double auto_dt = 0;         // safe_dt rounded down to 1, 2 or 5 x 10^k
  std::string summary() const;
};

// Largest |eigenvalue| of one step's update matrix for x'' = -omega^2 x - g x', given
// omega dt and g dt; above 1 the integrator amplifies the mode.
double amplification(IntegratorKind kind, double gear_c0, double omega_dt, double damping_dt);

// Largest dt (scanned upwards in 1 % steps) at which the mode grows by less than 1e-4 per period.
double stabilityLimit(IntegratorKind kind, double gear_c0, double omega, double damping_rate);

TimeStepAdvice adviseTimeStep(const ModelParams& p, IntegratorKind kind, double gear_c0, const ContactScales& s);

}  // namespace rods
