// Resting contacts: static overlap, Coulomb sticking and sliding on an incline, cohesion.
#include <catch2/catch.hpp>

#include "support.hpp"

using namespace rods;
using Catch::Matchers::WithinAbs;
using Catch::Matchers::WithinRel;

namespace {

// One d = 5 rod lying flat on a floor whose top face is y = 0, just touching it.
World rodOnFloor(const ModelParams& p) {
  World w;
  w.params = p;
  w.addWall(Vec2(-100, -0.5), Vec2(100, -0.5));
  w.addParticle(w.addShape(makeRod(5)), Vec2(0, 0.5), 0.0);
  return w;
}

// Steps w `seconds` from rest; returns the contacts it ends with.
ContactList settle(World& w, double seconds) {
  SerialStepper s(w);
  s.run(static_cast<std::uint64_t>(seconds / w.params.dt));
  return s.contacts();
}

}  // namespace

TEST_CASE("a rod resting on the floor: static overlap (F/k_N)^{2/3} per contact", "[static]") {
  ModelParams p;  // paper defaults: gravity, damping, friction
  World w = rodOnFloor(p);
  const ContactList contacts = settle(w, 0.2);
  REQUIRE(contacts.size() == 2);
  const double m = test::rodMass(w, 5);
  const double per_contact = m * 10.0 / 2;  // two feature contacts share the weight
  const double expected = std::pow(per_contact / p.k_n, 2.0 / 3.0);
  for (const Contact& c : contacts) CHECK_THAT(c.delta, WithinRel(expected, 1e-3));
  CHECK(w.kineticEnergy() < 1e-12 * m * 10.0);
}

TEST_CASE("a rod on an incline sticks below tan = mu and slides with g (sin - mu cos) above",
          "[static][friction]") {
  const double mu = 0.5;
  auto tilted = [&](double tan_angle) {
    ModelParams p;
    p.mu = mu;
    const double a = std::atan(tan_angle);
    p.gravity = 10.0 * Vec2(std::sin(a), -std::cos(a));  // tilting gravity tilts the floor
    return p;
  };
  SECTION("sticks at tan = 0.8 mu") {
    World w = rodOnFloor(tilted(0.8 * mu));
    SerialStepper s(w);
    s.run(40000);  // 0.2 s: the normal vibration has died out
    const double x0 = w.particles.x[0][1];
    s.run(40000);
    CHECK(std::abs(w.particles.x[0][1] - x0) < 1e-9);
    CHECK(std::abs(w.particles.velocity(1, w.params.dt).x()) < 1e-6);
  }
  SECTION("slides at tan = 1.4 mu with the Coulomb acceleration") {
    const double t = 1.4 * mu;
    World w = rodOnFloor(tilted(t));
    SerialStepper s(w);
    s.run(20000);
    const double v0 = w.particles.velocity(1, w.params.dt).x();
    s.run(40000);  // 0.2 s of steady sliding
    const double v1 = w.particles.velocity(1, w.params.dt).x();
    const double a = std::atan(t);
    const double expected = 10.0 * (std::sin(a) - mu * std::cos(a));
    CHECK_THAT((v1 - v0) / 0.2, WithinRel(expected, 1e-3));
  }
}

TEST_CASE("cohesion: a rod hangs from a ceiling for Bo > 1 and falls for Bo < 1", "[cohesion]") {
  // A vertical rod touches the ceiling (bottom face y = 0) with its upper tip: one feature contact.
  auto hanging = [](double bo) {
    World w;
    w.params = ModelParams{};
    w.addWall(Vec2(-20, 0.5), Vec2(20, 0.5));
    w.addParticle(w.addShape(makeRod(5)), Vec2(0, -0.5 - 2.0), test::kPi / 2);
    w.params.cohesion_force = bo * w.meanMobileMass() * 10.0;
    return w;
  };
  SECTION("Bo = 1.5 hangs at the equilibrium overlap ((F_c - m g)/k_N)^{2/3}") {
    World w = hanging(1.5);
    const ContactList contacts = settle(w, 0.2);
    REQUIRE(contacts.size() == 1);
    const double mg = w.meanMobileMass() * 10.0;
    CHECK_THAT(contacts[0].delta, WithinRel(std::pow(0.5 * mg / 1e3, 2.0 / 3.0), 1e-3));
  }
  SECTION("Bo = 0.7 falls off") {
    World w = hanging(0.7);
    CHECK(settle(w, 0.1).empty());
    CHECK(w.particles.y[0][1] < -2.5 - 0.01);
  }
}

TEST_CASE("cohesive equilibrium overlap on the floor without gravity is (F_c/k_N)^{2/3}",
          "[cohesion]") {
  ModelParams p;
  p.gravity = Vec2(0, 0);
  p.cohesion_force = 2e-3;
  World w = rodOnFloor(p);
  const ContactList contacts = settle(w, 0.2);
  REQUIRE(contacts.size() == 2);
  for (const Contact& c : contacts)
    CHECK_THAT(c.delta, WithinRel(std::pow(p.cohesion_force / p.k_n, 2.0 / 3.0), 1e-3));
}
