// The averaging protocol (core/protocol/averaging) with the serial stepper and no HDF5: a ringing
// contact averages to its static force, every window gets a fresh stepper, and the stop check is
// asked every 256 steps and may abandon the average.
#include <catch2/catch.hpp>

#include <cmath>
#include <stdexcept>

#include "averaging.hpp"
#include "state_hash.hpp"
#include "serial_loop_stepper.hpp"
#include "support.hpp"

using namespace rods;
using namespace rods::test;

namespace {

// A d = 5 rod flat on the floor, dropped 2e-4 w with no dashpots: it bounces on two contacts.
WorldState bouncingRod() {
  ModelParams p = bareParams();
  p.gravity = Vec2(0, -10.0);
  World w;
  w.params = p;
  w.addWall(Vec2(-100, -0.5), Vec2(100, -0.5));
  const double m = p.density * areaMoments(makeRod(5)).area;
  const double delta_eq = std::pow(0.5 * m * 10.0 / p.k_n, 2.0 / 3.0);
  w.addParticle(w.addShape(makeRod(5)), Vec2(0, 0.5 - delta_eq + 2e-4), 0.0);
  SerialStepper s(w);
  s.run(1000);  // fill the contact list (and start the oscillation)
  return {w, s.contacts()};
}

}  // namespace

TEST_CASE("the averaging protocol steps a stepper it is given and asks the stop check", "[averaging]") {
  auto [w, contacts] = bouncingRod();
  int steppers = 0;
  std::vector<std::uint64_t> asked;
  const AveragingStepper make = [&](World& world, ContactList history) {
    ++steppers;
    return std::make_unique<SerialLoopStepper>(world, std::move(history));
  };
  AveragingReport report;
  const std::uint64_t start = w.step;
  const analysis::Packing p = averagedPacking(w, contacts, 0.05, make, [&](std::uint64_t k, std::uint64_t steps) {
    CHECK(steps == 10000);
    asked.push_back(k);
  }, report);
  CHECK(steppers == 1);
  CHECK(w.step == start + 10000);
  REQUIRE(asked.size() == 40);  // steps 0, 256, ..., 9984
  CHECK(asked.front() == 0);
  CHECK(asked.back() == 9984);
  REQUIRE(p.rodCount() == 1);
  CHECK(p.contactCount() == 2);
  CHECK(report.residual_start_median > 0.1);
  CHECK(report.residual_median < 0.1 * report.residual_start_median);
  // The state (world and contacts) is advanced exactly as a plain continuation of it.
  auto [plain, plain_contacts] = bouncingRod();
  SerialStepper continued(plain, {}, plain_contacts);
  continued.run(10000);
  CHECK(stateHash(w, contacts) == stateHash(plain, continued.contacts()));

  // The automatic mode makes a stepper per window (two here: 0.01 s, then 0.02 s).
  auto [v, v_contacts] = bouncingRod();
  steppers = 0;
  balancedAveragedPacking(v, v_contacts, 0.01, 0.02, 0.0, make, {}, report);
  CHECK(steppers == 2);
  CHECK(report.windows == 2);
}

TEST_CASE("a stop check that throws abandons the average at its step", "[averaging]") {
  auto [w, contacts] = bouncingRod();
  const std::uint64_t start = w.step;
  AveragingReport report;
  const auto make = [](World& world, ContactList history) {
    return std::make_unique<SerialLoopStepper>(world, std::move(history));
  };
  const auto stop_at_512 = [](std::uint64_t k, std::uint64_t) {
    if (k == 512) throw std::runtime_error("stop requested");
  };
  CHECK_THROWS_WITH(averagedPacking(w, contacts, 0.05, make, stop_at_512, report), "stop requested");
  CHECK(w.step == start + 512);
}
