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
struct Gear5 {
  GearCoefficients coef = GearCoefficients::velocityDependent();

  static void predict(GearColumns& r, int begin, int end) {
    double* r0 = r[0].data(); double* r1 = r[1].data(); double* r2 = r[2].data();
    double* r3 = r[3].data(); double* r4 = r[4].data(); const double* r5 = r[5].data();
    for (int i = begin; i < end; ++i) {  // Pascal triangle
      r0[i] += r1[i] + r2[i] + r3[i] + r4[i] + r5[i];
      r1[i] += 2 * r2[i] + 3 * r3[i] + 4 * r4[i] + 5 * r5[i];
      r2[i] += 3 * r3[i] + 6 * r4[i] + 10 * r5[i];
      r3[i] += 4 * r4[i] + 10 * r5[i];
      r4[i] += 5 * r5[i];
    }
  }
  // accel[i] is the force (or torque) of particle i, inv[i] its inverse mass (or inertia).
  void correct(GearColumns& r, const double* force, const double* inv, double bias, double dt,
               int begin, int end) const {
    const double h = 0.5 * dt * dt;
    for (int i = begin; i < end; ++i) {
      const double delta = h * (force[i] * inv[i] + bias) - r[2][i];
      for (int k = 0; k < kGearOrder; ++k) r[k][i] += coef.c[k] * delta;
    }
  }
};

// Velocity Verlet on the same columns: r1 holds the velocity used for the force evaluation (the
// half-step velocity after predict), r2 holds a dt^2/2.
struct VelocityVerlet {
  static void predict(GearColumns& r, int begin, int end) {
    double* r0 = r[0].data(); double* r1 = r[1].data(); const double* r2 = r[2].data();
    for (int i = begin; i < end; ++i) {
      r0[i] += r1[i] + r2[i];
      r1[i] += r2[i];
    }
  }
  void correct(GearColumns& r, const double* force, const double* inv, double bias, double dt,
               int begin, int end) const {
    const double h = 0.5 * dt * dt;
    for (int i = begin; i < end; ++i) {
      const double a = h * (force[i] * inv[i] + bias);
      r[1][i] += a;
      r[2][i] = a;
    }
  }
};

}  // namespace rods
