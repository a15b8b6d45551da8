// Energy: no force law creates it, and why cohesive packings keep ringing (model.md, "Forces").
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <vector>

#include "drop_scene.hpp"
#include "energy.hpp"
#include "support.hpp"

using namespace rods;
using namespace rods::test;
using Catch::Matchers::WithinRel;

namespace {

// Largest rise of the total energy above its start, and the final change, over `seconds`; the
// scale is the largest kinetic energy seen (the energy that went through the contacts).
struct EnergyTrace {
  double start = 0, max_rise = 0, change = 0, scale = 0;
  std::size_t max_contacts = 0;
};

EnergyTrace traceEnergy(World& w, double seconds) {
  SerialStepper s(w);
  s.step();  // fill the contact list
  EnergyTrace t;
  t.start = energyBudget(w, s.contacts()).total();
  const auto steps = static_cast<std::uint64_t>(seconds / w.params.dt);
  for (std::uint64_t k = 1; k <= steps; ++k) {
    s.step();
    if (k % 50 == 0) {
      const EnergyBudget e = energyBudget(w, s.contacts());
      t.max_rise = std::max(t.max_rise, e.total() - t.start);
      t.scale = std::max(t.scale, e.kinetic);
    }
    t.max_contacts = std::max(t.max_contacts, s.contacts().size());
  }
  t.change = energyBudget(w, s.contacts()).total() - t.start;
  return t;
}

World cohesivePile(double mu, double gamma) {
  ModelParams p;
  p.mu = mu;
  p.gamma_n = gamma;
  p.gamma_t = gamma;
  DropSceneSpec spec;
  spec.count = 30;
  spec.aspect_ratio = 2.0;
  spec.bond_number = 1e4;
  spec.seed = 3;
  return makeDropScene(spec, p);
}

}  // namespace

TEST_CASE("without dashpots a cohesive frictionless pile conserves its energy", "[energy]") {
  World w = cohesivePile(0.0, 0.0);
  const EnergyTrace t = traceEnergy(w, 1.5);
  INFO("start " << t.start << " rise " << t.max_rise << " change " << t.change << " scale " << t.scale);
  REQUIRE(t.max_contacts >= 5);  // the rods have landed (and bounce: nothing dissipates)
  // Gear's error at contact onset and at the cohesion step, a few 1e-4 of the fall energy.
  // Measured 2.3e-4 and 2.4e-3 of the largest kinetic energy; 1.2e-2 for the rise before the
  // attraction's switch was resolved inside the step.
  CHECK(std::abs(t.change) < 2e-3 * t.scale);
  CHECK(t.max_rise < 5e-3 * t.scale);
}

TEST_CASE("with friction but no dashpots energy only leaves (Coulomb sliding), never enters",
          "[energy]") {
  World w = cohesivePile(0.5, 0.0);
  const EnergyTrace t = traceEnergy(w, 1.5);
  INFO("start " << t.start << " rise " << t.max_rise << " change " << t.change << " scale " << t.scale);
  CHECK(t.max_rise < 5e-3 * t.scale);
  CHECK(t.change < 0.0);
}

TEST_CASE("with the paper's dashpots the energy falls", "[energy]") {
  World w = cohesivePile(0.5, 100.0);
  w.params.gamma_n = 300.0;
  const EnergyTrace t = traceEnergy(w, 1.5);
  INFO("start " << t.start << " rise " << t.max_rise << " change " << t.change << " scale " << t.scale);
  CHECK(t.max_rise < 5e-3 * t.scale);
  CHECK(t.change < -0.1 * t.scale);
}

// Relative energy change of a flat d = 2 rod that bounces off a cohesive floor (no gravity,
// friction or dashpots): it falls into the F_c well, hits the Hertz wall at ~4.6 w/s and climbs
// out again. Conservative, so any change is integration error.
double cohesiveBounceError(double dt, IntegratorKind integrator) {
  ModelParams p = bareParams();
  p.cohesion_force = 0.18;  // Bo ~ 1e4 for d = 2: 20 times the rod's kinetic energy over d_c
  p.dt = dt;
  World w;
  w.params = p;
  w.integrator = integrator;
  w.addWall(Vec2(-10.0, -0.5), Vec2(10.0, -0.5));
  w.addParticle(w.addShape(makeRod(2)), Vec2(0.0, 0.51), 0.0, Vec2(0.0, -1.0), 0.0);
  const double e0 = energyBudget(w, {}).total();
  SerialStepper s(w);
  s.run(static_cast<std::uint64_t>(0.05 / dt));
  REQUIRE(s.contacts().empty());  // gone again
  return (energyBudget(w, s.contacts()).total() - e0) / e0;
}

// Switching the attraction on or off at a step boundary misplaces up to F_c dt of impulse, and
// the error does not shrink with dt (measured before the switch was resolved: +10 %, +8 %, -40 %
// at dt = 5e-6, 2.5e-6, 1.25e-6). Resolved inside the step it converges at second order.
TEST_CASE("a cohesive bounce conserves energy to second order in dt", "[energy][cohesion]") {
  const double e1 = cohesiveBounceError(5e-6, IntegratorKind::Gear5);
  const double e2 = cohesiveBounceError(2.5e-6, IntegratorKind::Gear5);
  const double e3 = cohesiveBounceError(1.25e-6, IntegratorKind::Gear5);
  INFO("Gear: " << e1 << " " << e2 << " " << e3);  // measured -0.157, -0.040, -0.0093
  CHECK(std::abs(e2) < std::abs(e1) / 2.5);
  CHECK(std::abs(e3) < std::abs(e2) / 2.5);
  CHECK(std::abs(e3) < 0.02);
  // Verlet samples forces with the half-step velocity v + a dt/2, which lags by F_c dt / 2m here,
  // so its estimate of the gap's speed, and phi, are only first order (measured 1.3e-2, 1.2e-2,
  // 7.5e-3): bounded, not converging at second order.
  for (double dt : {5e-6, 2.5e-6, 1.25e-6}) CHECK(std::abs(cohesiveBounceError(dt, IntegratorKind::Verlet)) < 0.03);
}

// A d = 2 rod held by cohesion on the end of a fixed rod, the two overlapping over 0.12 w: two
// feature contacts 0.12 apart form a hinge. Linearised about the cohesive overlap delta_c, each
// feature is a spring k = 3/2 k_N delta_c^{1/2} along the normal, and its dashpot gamma_N m
// ddelta/dt is the same spring matrix times gamma_N m / k: stiffness-proportional damping. A mode
// of frequency omega therefore decays at gamma_N m omega^2 / (2 k): the stiff bouncing mode in
// milliseconds, the soft rocking mode about the hinge ~ (omega_contact / omega)^2 more slowly.
// This is why cohesive packings ring for seconds after they are built.
TEST_CASE("a cohesive hinge rocks at the linearised frequency and decays at gamma m w^2 / 2k",
          "[energy][cohesion]") {
  ModelParams p = bareParams();
  p.cohesion_force = 0.18;  // Bo ~ 1e4 for d = 2
  p.gamma_n = 300.0;
  const double delta_c = std::pow(p.cohesion_force / p.k_n, 2.0 / 3.0);
  World w;
  w.params = p;
  w.addWall(Vec2(-1.0, 0.0), Vec2(0.0, 0.0), 0.5);
  const double xc = 0.38;  // rod core from -0.12 to 0.88: overlap [-0.12, 0]
  w.addParticle(w.addShape(makeRod(2)), Vec2(xc, 1.0 - delta_c), 5e-5);
  const int a = w.particles.first_mobile;
  const double m = w.particles.mass[a], inertia = 1.0 / w.particles.inv_inertia[a];

  // The two features sit at s1 = -0.5 and s2 = -0.38 along the rod from its centre; the normal
  // displacement at s is u + theta s. Lowest root of det(K - omega^2 M) = 0, M = diag(m, I).
  const double s1 = -0.12 - xc, s2 = 0.0 - xc;
  const double k = 1.5 * p.k_n * std::sqrt(delta_c);
  const double k11 = 2 * k, k12 = k * (s1 + s2), k22 = k * (s1 * s1 + s2 * s2);
  const double A = m * inertia, B = -(k11 * inertia + k22 * m), C = k11 * k22 - k12 * k12;
  const double omega2 = (-B - std::sqrt(B * B - 4 * A * C)) / (2 * A);
  const double omega = std::sqrt(omega2), decay = p.gamma_n * m * omega2 / (2 * k);

  SerialStepper s(w);
  const double dt = p.dt;
  const double t0 = 0.05, t1 = 1.0;  // skip the bouncing mode, which is gone by t0
  std::vector<double> peak_t, peak_a;
  int crossings = 0, lost_contacts = 0;
  double first_cross = 0, last_cross = 0, prev = 0, prev2 = 0;
  for (std::uint64_t k_step = 1; k_step * dt <= t1; ++k_step) {
    s.step();
    const double th = w.particles.th[0][a], t = k_step * dt;
    if (t > t0) {
      if (s.contacts().size() != 2) ++lost_contacts;
      if (prev * th < 0) {
        if (crossings == 0) first_cross = t;
        last_cross = t;
        ++crossings;
      }
      if (std::abs(prev) > std::abs(prev2) && std::abs(prev) >= std::abs(th)) {
        peak_t.push_back(t - dt);
        peak_a.push_back(std::log(std::abs(prev)));
      }
    }
    prev2 = prev;
    prev = th;
  }
  REQUIRE(lost_contacts == 0);
  const double measured_omega = kPi * (crossings - 1) / (last_cross - first_cross);
  // Least-squares slope of log |theta| at the peaks.
  double st = 0, sa = 0, stt = 0, sta = 0;
  const double np = static_cast<double>(peak_t.size());
  for (std::size_t i = 0; i < peak_t.size(); ++i) {
    st += peak_t[i];
    sa += peak_a[i];
    stt += peak_t[i] * peak_t[i];
    sta += peak_t[i] * peak_a[i];
  }
  const double measured_decay = -(np * sta - st * sa) / (np * stt - st * st);
  INFO("omega " << measured_omega << " expected " << omega << "; decay " << measured_decay
                << " expected " << decay << "; bouncing mode decays at about "
                << p.gamma_n * m * (k11 * inertia + k22 * m) / (A * 2 * k));
  CHECK_THAT(measured_omega, WithinRel(omega, 0.01));
  CHECK_THAT(measured_decay, WithinRel(decay, 0.03));
  CHECK(decay < 0.01 * p.gamma_n);  // the hinge rings ~ 100x longer than a head-on contact
}
