#include <catch2/catch.hpp>

#include <cmath>

#include "integrator.hpp"

using namespace rods;

namespace {

// Harmonic oscillator x'' = -x from x = 1, v = 0, integrated to t = 2; returns |x - cos 2|.
template <class Integrator>
double oscillatorError(const Integrator& integ, double dt, bool gear_start) {
  GearColumns r;
  for (auto& c : r) c.assign(1, 0.0);
  // Scaled derivatives r_k = dt^k x^(k) / k! of cos t at t = 0 (exact start for Gear).
  r[0][0] = 1.0;
  r[2][0] = -dt * dt / 2;
  if (gear_start) r[4][0] = std::pow(dt, 4) / 24;
  const int steps = static_cast<int>(std::lround(2.0 / dt));
  double force = 0.0;
  const double inv = 1.0;
  for (int s = 0; s < steps; ++s) {
    predictRange<Integrator>(r, 0, 1);
    force = -r[0][0];
    correctRange(integ, r, &force, &inv, 0.0, dt, 0, 1);
  }
  return std::abs(r[0][0] - std::cos(2.0));
}

template <class Integrator>
double observedOrder(const Integrator& integ, double dt, bool gear_start) {
  const double e1 = oscillatorError(integ, dt, gear_start);
  const double e2 = oscillatorError(integ, dt / 2, gear_start);
  return std::log2(e1 / e2);
}

}  // namespace

TEST_CASE("velocity Verlet converges at second order", "[integrator]") {
  const double p = observedOrder(VelocityVerlet{}, 0.02, false);
  INFO("observed order " << p);
  CHECK(p > 1.9);
  CHECK(p < 2.1);
}

TEST_CASE("Gear 5 with c0 = 3/20 converges at high order on a smooth problem", "[integrator]") {
  Gear5 g;
  g.coef = GearCoefficients::positionOnly();
  const double p = observedOrder(g, 0.02, true);
  INFO("observed order " << p);
  // Observed 5.99 from dt = 0.02 to 0.01: the textbook coefficient cancels the leading terms.
  CHECK(p > 5.5);
  CHECK(p < 6.5);
  CHECK(oscillatorError(g, 0.01, true) < 1e-9);
}

TEST_CASE("Gear 5 with c0 = 3/16 (the velocity-dependent choice) also converges at high order",
          "[integrator]") {
  const Gear5 g{};
  const double p = observedOrder(g, 0.02, true);
  INFO("observed order " << p);
  // Observed 5.69 from dt = 0.02 to 0.01; still far above Verlet's 2.
  CHECK(p > 4.5);
  CHECK(oscillatorError(g, 0.01, true) < 1e-5);
}

TEST_CASE("integrator names parse and bad names are rejected", "[integrator]") {
  CHECK(parseIntegrator("gear") == IntegratorKind::Gear5);
  CHECK(parseIntegrator("verlet") == IntegratorKind::Verlet);
  CHECK_THROWS_WITH(parseIntegrator("rk4"), Catch::Contains("allowed: gear, verlet"));
}
