#pragma once
// Time integrators over ranges of particles of a ParticleStore. Both work on the same scaled
// columns r_k = dt^k r^(k)/k!: predict() advances positions and velocities before forces are
// computed, correct() folds in the accelerations from those forces.
#include <string_view>

#include "particles.hpp"

namespace rods {

enum class IntegratorKind { Gear5, Verlet };

// Parses "gear" / "verlet"; throws std::invalid_argument naming what is allowed.
IntegratorKind parseIntegrator(std::string_view name);
std::string_view integratorName(IntegratorKind k);

// Gear corrector coefficients for second-order equations (Allen & Tildesley). c0 = 3/16 when
// forces depend on velocity (the default here), 3/20 for position-only forces.
struct GearCoefficients {
  double c[kGearOrder];
  static GearCoefficients velocityDependent() {
    return {{3.0 / 16.0, 251.0 / 360.0, 1.0, 11.0 / 18.0, 1.0 / 6.0, 1.0 / 60.0}};
  }
  static GearCoefficients positionOnly() {
    return {{3.0 / 20.0, 251.0 / 360.0, 1.0, 11.0 / 18.0, 1.0 / 6.0, 1.0 / 60.0}};
  }
};

// 6-value Gear predictor-corrector for one column set (one degree of freedom).
// The per-particle operations are exposed so that range and index-list drivers share them.
struct Gear5 {
  GearCoefficients coef = GearCoefficients::velocityDependent();

  static void predictOne(GearColumns& r, int i) {  // Pascal triangle
    r[0][i] += r[1][i] + r[2][i] + r[3][i] + r[4][i] + r[5][i];
    r[1][i] += 2 * r[2][i] + 3 * r[3][i] + 4 * r[4][i] + 5 * r[5][i];
    r[2][i] += 3 * r[3][i] + 6 * r[4][i] + 10 * r[5][i];
    r[3][i] += 4 * r[4][i] + 10 * r[5][i];
    r[4][i] += 5 * r[5][i];
  }
  // force: the force (or torque), inv: inverse mass (or inertia), bias: extra acceleration
  // (gravity), h = dt^2 / 2.
  void correctOne(GearColumns& r, double force, double inv, double bias, double h, int i) const {
    const double delta = h * (force * inv + bias) - r[2][i];
    for (int k = 0; k < kGearOrder; ++k) r[k][i] += coef.c[k] * delta;
  }
};

// Velocity Verlet on the same columns: r1 holds the velocity used for the force evaluation (the
// half-step velocity after predict), r2 holds a dt^2/2.
struct VelocityVerlet {
  static void predictOne(GearColumns& r, int i) {
    r[0][i] += r[1][i] + r[2][i];
    r[1][i] += r[2][i];
  }
  void correctOne(GearColumns& r, double force, double inv, double bias, double h, int i) const {
    const double a = h * (force * inv + bias);
    r[1][i] += a;
    r[2][i] = a;
  }
};

// Range drivers over particles [begin, end) for either integrator (the serial stepper, tests).
template <class Integrator>
void predictRange(GearColumns& r, int begin, int end) {
  for (int i = begin; i < end; ++i) Integrator::predictOne(r, i);
}
template <class Integrator>
void correctRange(const Integrator& integrator, GearColumns& r, const double* force, const double* inv,
                  double bias, double dt, int begin, int end) {
  const double h = 0.5 * dt * dt;
  for (int i = begin; i < end; ++i) integrator.correctOne(r, force[i], inv[i], bias, h, i);
}

}  // namespace rods
