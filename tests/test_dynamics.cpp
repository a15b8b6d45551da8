// Whole-body dynamics: settling, momentum conservation, determinism of the state hash.
#include <catch2/catch.hpp>

#include "drop_scene.hpp"
#include "state_hash.hpp"
#include "support.hpp"

using namespace rods;
using Catch::Matchers::WithinAbs;
using Catch::Matchers::WithinRel;

TEST_CASE("a tilted rod dropped on the floor comes to rest flat", "[dynamics]") {
  World w;
  w.params = ModelParams{};
  w.addWall(Vec2(-100, -0.5), Vec2(100, -0.5));
  w.addParticle(w.addShape(makeRod(5)), Vec2(0, 3.0), 0.4, Vec2(0.2, 0), 1.0);
  SerialStepper s(w);
  s.run(static_cast<std::uint64_t>(3.5 / w.params.dt));  // it bounces for ~2.9 s
  const double th = w.particles.angle(1);
  INFO("final angle " << th);
  CHECK(std::abs(std::sin(th)) < 1e-4);
  CHECK_THAT(w.particles.y[0][1], WithinAbs(0.5, 1e-4));
  CHECK(w.kineticEnergy() < 1e-10 * w.meanMobileMass() * 10.0);
  CHECK(s.contacts().size() == 2);
}

TEST_CASE("free two-rod collision conserves momentum and angular momentum", "[dynamics]") {
  World w;
  w.params = test::bareParams();
  w.params.mu = 0.5;  // friction and damping on: still no external force or torque
  w.params.gamma_n = 300;
  w.params.gamma_t = 100;
  const std::uint32_t rod = w.addShape(makeRod(5));
  w.addParticle(rod, Vec2(0, 0), 0.3, Vec2(0.5, 0.1), 2.0);
  w.addParticle(rod, Vec2(4.5, 1.2), 2.0, Vec2(-0.6, 0.0), -1.0);
  const ParticleStore& p = w.particles;
  const double dt = w.params.dt;
  auto momentum = [&] {
    Vec2 P(0, 0);
    for (int i = 0; i < 2; ++i) P += p.mass[i] * p.velocity(i, dt);
    return P;
  };
  auto angularMomentum = [&] {
    double L = 0;
    for (int i = 0; i < 2; ++i)
      L += p.mass[i] * cross(p.position(i), p.velocity(i, dt)) + p.angularVelocity(i, dt) / p.inv_inertia[i];
    return L;
  };
  const Vec2 P0 = momentum();
  const double L0 = angularMomentum();
  SerialStepper s(w);
  std::uint64_t contact_steps = 0;
  for (int k = 0; k < 400000; ++k) {
    s.step();
    contact_steps += s.contacts().empty() ? 0 : 1;
  }
  REQUIRE(contact_steps > 50);  // the rods did collide
  const double p_scale = p.mass[0] * 1.0;
  CHECK((momentum() - P0).norm() < 1e-10 * p_scale);
  CHECK_THAT(angularMomentum(), WithinRel(L0, 1e-6));
}

TEST_CASE("the same scene and seed give the same state hash; another seed does not",
          "[dynamics][determinism]") {
  auto run = [](std::uint64_t seed) {
    DropSceneSpec spec;
    spec.count = 40;
    spec.bond_number = 100;
    spec.seed = seed;
    World w = makeDropScene(spec);
    SerialStepper s(w);
    s.run(20000);
    return stateHash(w, s.contacts());
  };
  const std::uint64_t a = run(7);
  CHECK(a == run(7));
  CHECK(a != run(8));
}

TEST_CASE("the state hash sees every Gear value and the spring history", "[determinism]") {
  DropSceneSpec spec;
  spec.count = 5;
  World w = makeDropScene(spec);
  const std::uint64_t h0 = stateHash(w, {});
  w.particles.th[5][4] = std::nextafter(w.particles.th[5][4], 1.0);
  CHECK(stateHash(w, {}) != h0);
  World w2 = makeDropScene(spec);
  CHECK(stateHash(w2, {}) == h0);
  Contact c;
  c.key = 42;
  ContactList contacts{c};
  const std::uint64_t h1 = stateHash(w2, contacts);
  CHECK(h1 != h0);
  contacts[0].xi_x = 1e-300;
  CHECK(stateHash(w2, contacts) != h1);
}
