// Head-on Hertz collisions against the analytic contact time, maximum overlap and restitution.
#include <catch2/catch.hpp>

#include "support.hpp"

using namespace rods;
using Catch::Matchers::WithinRel;

namespace {

struct Impact {
  double delta_max = 0, contact_time = 0, restitution = 0, energy_ratio = 0;
};

// A vertical d = 5 rod falls tip-first onto the middle of a horizontal one (or the floor) in a
// T, so there is exactly one feature contact and no torque. Closing speed v, no gravity.
Impact runImpact(double v, double gamma_n, bool onto_wall, double dt,
                 IntegratorKind integrator = IntegratorKind::Gear5) {
  World w;
  w.params = test::bareParams();
  w.params.gamma_n = gamma_n;
  w.params.dt = dt;
  w.integrator = integrator;
  const double gap = 1e-3, h = 2.0;  // core half-length of a d = 5 rod
  const std::uint32_t rod = [&] {
    if (onto_wall) w.addWall(Vec2(-20, -0.5), Vec2(20, -0.5));
    return w.addShape(makeRod(5));
  }();
  double v_stem = -v;
  if (!onto_wall) {
    w.addParticle(rod, Vec2(0, -0.5), 0.0, Vec2(0, v / 2));  // bar, top face at y = 0
    v_stem = -v / 2;
  }
  const std::uint32_t stem = w.addParticle(rod, Vec2(0, 0.5 + h + gap), test::kPi / 2, Vec2(0, v_stem));
  const double e0 = w.kineticEnergy();
  SerialStepper stepper(w);
  Impact out;
  int touching_steps = 0;
  bool touched = false;
  const int i = static_cast<int>(stem);  // ids are indices
  for (int s = 0; s < 2000000; ++s) {
    stepper.step();
    const ContactList& contacts = stepper.contacts();
    const bool in_contact = !contacts.empty() && contacts[0].delta > 0;
    out.delta_max = std::max(out.delta_max, test::maxOverlap(contacts));
    if (in_contact) {
      touched = true;
      ++touching_steps;
    } else if (touched) {
      break;
    }
  }
  REQUIRE(touched);
  out.contact_time = touching_steps * dt;
  const double v_after = onto_wall ? w.particles.velocity(i, dt).y()
                                   : w.particles.velocity(i, dt).y() -
                                         w.particles.velocity(1 - i, dt).y();
  out.restitution = v_after / v;
  out.energy_ratio = w.kineticEnergy() / e0;
  return out;
}

}  // namespace

TEST_CASE("undamped Hertz collision of two rods: delta_max, t_c, energy", "[collision]") {
  const double v = 1.0, dt = 1e-6;
  World probe;
  const double m = test::rodMass(probe, 5);
  const Impact r = runImpact(v, 0.0, false, dt);
  const double m_eff = m / 2;
  CHECK_THAT(r.delta_max, WithinRel(test::hertzDeltaMax(m_eff, v, 1e3), 0.01));
  CHECK_THAT(r.contact_time, WithinRel(test::hertzContactTime(m_eff, v, 1e3), 0.01));
  CHECK_THAT(r.energy_ratio, WithinRel(1.0, 1e-3));
  CHECK_THAT(r.restitution, WithinRel(1.0, 1e-3));
}

TEST_CASE("undamped Hertz collision of a rod with a wall", "[collision]") {
  const double v = 0.8, dt = 1e-6;
  World probe;
  const double m = test::rodMass(probe, 5);  // m_eff = m against a wall
  const Impact r = runImpact(v, 0.0, true, dt);
  CHECK_THAT(r.delta_max, WithinRel(test::hertzDeltaMax(m, v, 1e3), 0.01));
  CHECK_THAT(r.contact_time, WithinRel(test::hertzContactTime(m, v, 1e3), 0.01));
  CHECK_THAT(r.energy_ratio, WithinRel(1.0, 1e-3));
}

TEST_CASE("velocity Verlet also reproduces the Hertz collision", "[collision]") {
  const double v = 1.0, dt = 1e-6;
  World probe;
  const double m_eff = test::rodMass(probe, 5) / 2;
  const Impact r = runImpact(v, 0.0, false, dt, IntegratorKind::Verlet);
  CHECK_THAT(r.delta_max, WithinRel(test::hertzDeltaMax(m_eff, v, 1e3), 0.01));
  CHECK_THAT(r.contact_time, WithinRel(test::hertzContactTime(m_eff, v, 1e3), 0.01));
  CHECK_THAT(r.energy_ratio, WithinRel(1.0, 1e-3));
}

TEST_CASE("damped collisions: restitution depends only on beta = gamma_N delta_max / v",
          "[collision]") {
  World probe;
  const double m_eff = test::rodMass(probe, 5) / 2;
  const double v1 = 1.0, gamma1 = 300.0;  // the paper's gamma_N
  const double beta = gamma1 * test::hertzDeltaMax(m_eff, v1, 1e3) / v1;
  const double v2 = 0.2;
  const double gamma2 = beta * v2 / test::hertzDeltaMax(m_eff, v2, 1e3);
  const Impact a = runImpact(v1, gamma1, false, 1e-6);
  const Impact b = runImpact(v2, gamma2, false, 2e-6);
  INFO("beta = " << beta << ", e1 = " << a.restitution << ", e2 = " << b.restitution);
  CHECK(a.restitution < 0.999);
  CHECK(a.restitution > 0.5);
  CHECK_THAT(b.restitution, WithinRel(a.restitution, 2e-3));
  // Same gamma at the lower speed means a larger beta, hence more dissipation.
  const Impact c = runImpact(v2, gamma1, false, 2e-6);
  CHECK(c.restitution < a.restitution - 0.01);
}
