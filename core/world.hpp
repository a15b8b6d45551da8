#pragma once
// The state of a simulation but its contacts: shapes, particles, model parameters and the clock.
// The contacts (with the spring history) belong to the stepper that advances the World, which
// hands out a key-ordered view of them (contact.hpp: ContactList); hashes, checkpoints and run
// files take the World and that view.
#include <cstdint>
#include <vector>

#include "contact.hpp"
#include "integrator.hpp"
#include "params.hpp"
#include "particles.hpp"
#include "shape.hpp"

namespace rods {

struct World {
  ModelParams params;
  IntegratorKind integrator = IntegratorKind::Gear5;
  double gear_c0 = 3.0 / 16.0;  // 3/20 is the textbook value for position-only forces
  std::vector<Shape> shapes;
  ParticleStore particles;  // particle i has id i: particles are only ever appended
  std::uint64_t step = 0;
  double time = 0.0;

  std::uint32_t addShape(const Shape& s);
  // Adds a mobile particle of the given shape, mass from rho * area; returns its id.
  std::uint32_t addParticle(std::uint32_t shape, const Vec2& pos, double angle,
                            const Vec2& vel = Vec2(0, 0), double omega = 0.0);
  // Adds a fixed wall from a to b with the given sweep radius; must precede mobile particles.
  std::uint32_t addWall(const Vec2& a, const Vec2& b, double radius = 0.5);
  // Mass-weighted mean over mobile particles (the m of Bo = F_c / (m g)).
  double meanMobileMass() const;
  double kineticEnergy() const;
  // Area of a mobile particle, from its mass (no shape integration per call).
  double area(int i) const { return particles.mass[i] / params.density; }
};

// A World with its contacts: what a stepper starts from and what a bed file stores.
struct WorldState {
  World world;
  ContactList contacts;
};

// The core of particle i as a segment: a 2-vertex shape's (a rod's, a wall's) two end points,
// which lie on its body x axis, or its centre twice for any other shape.
void coreSegment(const World& w, int i, Vec2& q0, Vec2& q1);

// Adds the paper's box: left, right and bottom walls whose inner faces are x = 0, x = width,
// y = 0, reaching up to `height`.
void addBox(World& w, double width, double height, double wall_radius = 0.5);

}  // namespace rods
