#pragma once
// Particle state as structure-of-arrays. Every degree of freedom (x, y, theta) carries the six
// scaled Gear values r_k = dt^k r^(k) / k!, k = 0..5 (Verlet uses k = 0..2 of the same arrays).
// Fixed particles (walls) come first, mobile particles after them.
#include <array>
#include <cstdint>
#include <vector>

#include "vec2.hpp"

namespace rods {

inline constexpr int kGearOrder = 6;
using GearColumns = std::array<std::vector<double>, kGearOrder>;

struct ParticleStore {
  // Stable identity and shape; ids never change, dense indices may.
  std::vector<std::uint32_t> id;
  std::vector<std::uint32_t> shape;
  std::vector<double> inv_mass;     // 0 for fixed particles
  std::vector<double> inv_inertia;  // 0 for fixed particles
  std::vector<double> mass;         // finite also for walls (unused there)
  // Gear values per degree of freedom, scaled by powers of dt.
  GearColumns x, y, th;
  // Force and torque accumulators of the current step, and its feature contacts per particle.
  std::vector<double> fx, fy, tau;
  std::vector<std::uint16_t> contact_count;  // saturates at 65535
  int first_mobile = 0;  // particles [0, first_mobile) are fixed

  int size() const { return static_cast<int>(id.size()); }
  int mobileCount() const { return size() - first_mobile; }
  bool isFixed(int i) const { return i < first_mobile; }

  Vec2 position(int i) const { return Vec2(x[0][i], y[0][i]); }
  double angle(int i) const { return th[0][i]; }
  // Velocities from the scaled first derivatives.
  Vec2 velocity(int i, double dt) const { return Vec2(x[1][i], y[1][i]) / dt; }
  double angularVelocity(int i, double dt) const { return th[1][i] / dt; }
  // Translational plus rotational kinetic energy of a mobile particle.
  double kineticEnergy(int i, double dt) const {
    const double vx = x[1][i] / dt, vy = y[1][i] / dt, om = th[1][i] / dt;
    return 0.5 * mass[i] * (vx * vx + vy * vy) + 0.5 * om * om / inv_inertia[i];
  }

  // Appends a particle at rest-derivatives zero except position, angle and velocities.
  int add(std::uint32_t particle_id, std::uint32_t shape_index, double m, double inertia,
          bool fixed, const Vec2& pos, double angle, const Vec2& vel, double omega, double dt);
  void resizeForces();
  // Keeps unused capacity after every array (array_slack.hpp): for steppers that stream through
  // parts of them on several cores. Contents unchanged.
  void keepSlackAfterArrays();
};

}  // namespace rods
