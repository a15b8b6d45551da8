#pragma once
// Time integrators over ranges of particles of a ParticleStore. Both work on the same scaled
// columns r_k = dt^k r^(k)/k!: predict() advances positions and velocities before forces are
// computed, correct() folds in the accelerations from those forces.
#include <string_view>
#include <type_traits>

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

// 6-value Gear predictor-corrector for one column set (one degree of freedom), per particle and
// over ranges. The range forms let the compiler do two particles per instruction; each
// particle's arithmetic is the same, so are the bits.
struct Gear5 {
  GearCoefficients coef = GearCoefficients::velocityDependent();

  // Pascal triangle over particles [begin, end). The loop sits in a function with restrict
  // parameters, which is what lets GCC vectorize it.
  static void pascalRun(double* __restrict r0, double* __restrict r1, double* __restrict r2,
                        double* __restrict r3, double* __restrict r4, const double* __restrict r5, int begin,
                        int end) {
    for (int i = begin; i < end; ++i) {
      r0[i] += r1[i] + r2[i] + r3[i] + r4[i] + r5[i];
      r1[i] += 2 * r2[i] + 3 * r3[i] + 4 * r4[i] + 5 * r5[i];
      r2[i] += 3 * r3[i] + 6 * r4[i] + 10 * r5[i];
      r3[i] += 4 * r4[i] + 10 * r5[i];
      r4[i] += 5 * r5[i];
    }
  }
  static void predictOne(GearColumns& r, int i) { predictColumns(r, i, i + 1); }
  static void predictColumns(GearColumns& r, int begin, int end) {
    pascalRun(r[0].data(), r[1].data(), r[2].data(), r[3].data(), r[4].data(), r[5].data(), begin, end);
  }
  // force: the force (or torque), inv: inverse mass (or inertia), bias: extra acceleration
  // (gravity), h = dt^2 / 2.
  void correctOne(GearColumns& r, double force, double inv, double bias, double h, int i) const {
    correctRun(r[0].data() + i, r[1].data() + i, r[2].data() + i, r[3].data() + i, r[4].data() + i,
               r[5].data() + i, &force, &inv, bias, h, 0, 1);
  }
  // h = dt^2 / 2 here (the free correctRange below takes dt).
  void correctColumns(GearColumns& r, const double* force, const double* inv, double bias, double h, int begin,
                    int end) const {
    correctRun(r[0].data(), r[1].data(), r[2].data(), r[3].data(), r[4].data(), r[5].data(), force, inv, bias, h,
               begin, end);
  }
  void correctRun(double* __restrict r0, double* __restrict r1, double* __restrict r2, double* __restrict r3,
                  double* __restrict r4, double* __restrict r5, const double* __restrict force,
                  const double* __restrict inv, double bias, double h, int begin, int end) const {
    const double c0 = coef.c[0], c1 = coef.c[1], c2 = coef.c[2], c3 = coef.c[3], c4 = coef.c[4], c5 = coef.c[5];
    for (int i = begin; i < end; ++i) {
      const double delta = h * (force[i] * inv[i] + bias) - r2[i];
      r0[i] += c0 * delta;
      r1[i] += c1 * delta;
      r2[i] += c2 * delta;
      r3[i] += c3 * delta;
      r4[i] += c4 * delta;
      r5[i] += c5 * delta;
    }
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
  if constexpr (std::is_same_v<Integrator, Gear5>) {
    Gear5::predictColumns(r, begin, end);
  } else {
    for (int i = begin; i < end; ++i) Integrator::predictOne(r, i);
  }
}
template <class Integrator>
void correctRange(const Integrator& integrator, GearColumns& r, const double* force, const double* inv,
                  double bias, double dt, int begin, int end) {
  const double h = 0.5 * dt * dt;
  if constexpr (std::is_same_v<Integrator, Gear5>) {
    integrator.correctColumns(r, force, inv, bias, h, begin, end);
  } else {
    for (int i = begin; i < end; ++i) integrator.correctOne(r, force[i], inv[i], bias, h, i);
  }
}

}  // namespace rods
