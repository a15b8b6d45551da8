// Time-averaged packings (apps/averaged_packing): a ringing contact averages to its static force.
#include <catch2/catch.hpp>

#include <cmath>

#include "analyze_run.hpp"
#include "averaged_packing.hpp"
#include "serial_stepper.hpp"
#include "state_hash.hpp"
#include "support.hpp"

using namespace rods;
using namespace rods::test;
using Catch::Matchers::WithinAbs;
using Catch::Matchers::WithinRel;

namespace {

// A d = 5 rod flat on the floor (top face y = 0), dropped from `lift` above its resting height
// with no dashpots: it bounces on its two Hertz contacts for ever.
WorldState bouncingRod(double lift) {
  ModelParams p = bareParams();
  p.gravity = Vec2(0, -10.0);
  World w;
  w.params = p;
  w.addWall(Vec2(-100, -0.5), Vec2(100, -0.5));
  const double m = p.density * areaMoments(makeRod(5)).area;
  const double delta_eq = std::pow(0.5 * m * 10.0 / p.k_n, 2.0 / 3.0);
  w.addParticle(w.addShape(makeRod(5)), Vec2(0, 0.5 - delta_eq + lift), 0.0);
  SerialStepper s(w);
  s.run(1000);  // fill the contact list (and start the oscillation)
  return {w, s.contacts()};
}

}  // namespace

TEST_CASE("the average of an undamped bouncing rod's contact forces is its weight, shared",
          "[averaging]") {
  auto [w, contacts] = bouncingRod(2e-4);  // ~ delta_eq: the contacts open and close every period
  const double m = w.particles.mass[w.particles.first_mobile], mg = m * 10.0;
  AveragingReport report;
  const analysis::Packing p = averagedPacking(w, contacts, 0.2, 1, report);
  REQUIRE(p.rodCount() == 1);
  REQUIRE(p.contactCount() == 2);
  INFO("instantaneous residual " << report.residual_start_median << " mg, averaged " << report.residual_median);
  CHECK(report.steps == 40000);
  CHECK(report.residual_start_median > 0.1);  // the state averaging started from is far off
  CHECK(report.residual_median < 1e-3);
  for (int c = 0; c < 2; ++c) {
    CHECK_THAT(p.fy[c], WithinRel(0.5 * mg, 2e-3));  // the force on the rod (a; the wall is b)
    CHECK_THAT(p.fx[c], WithinAbs(0.0, 1e-9 * mg));
    CHECK(p.b[c] == -1);
    CHECK_THAT(std::abs(p.px[c]), WithinRel(2.0, 1e-9));  // under the two vertices
  }
  CHECK_THAT(p.x[0], WithinAbs(0.0, 1e-12));
  CHECK_THAT(p.aspect_ratio[0], WithinRel(5.0, 1e-12));
  CHECK(report.displacement_median < 2e-4);  // the centre of a bounce of ~2e-4 w
}

TEST_CASE("averaging a rod at rest changes nothing", "[averaging]") {
  ModelParams params;  // with the paper's dashpots: the drop is damped out first
  World w;
  w.params = params;
  w.addWall(Vec2(-100, -0.5), Vec2(100, -0.5));
  w.addParticle(w.addShape(makeRod(5)), Vec2(0, 0.5), 0.0);
  SerialStepper s(w);
  s.run(static_cast<std::uint64_t>(0.3 / params.dt));
  ContactList contacts = s.contacts();
  const double y_rest = w.particles.y[0][w.particles.first_mobile];
  World plain = w;
  SerialStepper continued(plain, {}, contacts);
  AveragingReport report;
  const analysis::Packing p = averagedPacking(w, contacts, 0.01, 1, report);
  // The state comes back advanced (with its two resting contacts and their springs) exactly as
  // the serial stepper continues it.
  continued.run(report.steps);
  REQUIRE(contacts.size() == 2);
  CHECK(stateHash(w, contacts) == stateHash(plain, continued.contacts()));
  CHECK(report.residual_start_median < 1e-6);
  CHECK(report.residual_median < 1e-6);
  CHECK_THAT(p.y[0], WithinAbs(y_rest, 1e-9));
}

TEST_CASE("automatic averaging doubles the window until the network balances", "[averaging]") {
  auto [w, contacts] = bouncingRod(2e-4);
  AveragingReport report;
  // 0.01 s is a few bounce periods: not balanced to 1e-3 m g; the doubled windows are.
  const analysis::Packing p = balancedAveragedPacking(w, contacts, 0.01, 1.0, 1e-3, 1, report);
  INFO("windows " << report.windows << ", last " << report.seconds << " s, residual " << report.residual_median);
  CHECK(report.windows > 1);
  CHECK(report.residual_median <= 1e-3);
  CHECK_THAT(report.total_seconds, WithinRel(0.01 * ((1 << report.windows) - 1), 1e-9));
  CHECK_THAT(report.seconds, WithinRel(0.01 * (1 << (report.windows - 1)), 1e-9));
  CHECK(report.residual_start_median > 0.1);  // of the state it started from, not of a later window
  // A window cap stops the doubling even when the tolerance is not met.
  // Each window reports as it ends (progress for long averages).
  auto [v, v_contacts] = bouncingRod(2e-4);
  std::vector<double> reported;
  balancedAveragedPacking(v, v_contacts, 0.01, 0.04, 0.0, 1, report,
                          [&](int k, const AveragingReport& r) {
                            CHECK(k == static_cast<int>(reported.size()) + 1);
                            reported.push_back(r.seconds);
                          });
  REQUIRE(reported.size() == 3);
  for (int k = 0; k < 3; ++k) CHECK_THAT(reported[k], WithinRel(0.01 * (1 << k), 1e-9));
  CHECK(report.windows == 3);  // 0.01, 0.02, 0.04
  CHECK_THAT(report.total_seconds, WithinRel(0.07, 1e-9));
  CHECK(p.contactCount() == 2);
}

TEST_CASE("the --average value is auto or seconds", "[averaging]") {
  CHECK(parseAveraging("auto", 2).automatic);
  CHECK(parseAveraging("auto", 2).threads == 2);
  CHECK(parseAveraging("0.5", 1).seconds == 0.5);
  CHECK_FALSE(parseAveraging("0.5", 1).automatic);
  CHECK(parseAveraging("0", 1).seconds == 0.0);
  CHECK(parseAveraging("stored", 1).stored);
  CHECK(parseAveraging("stored", 1).seconds == 0.0);
  CHECK_THROWS_WITH(parseAveraging("-1", 1), Catch::Contains("allowed are \"auto\""));
  CHECK_THROWS_WITH(parseAveraging("soon", 1), Catch::Contains("'soon'"));
  CHECK_THROWS_WITH(parseAveraging("0.5s", 1), Catch::Contains("'0.5s'"));
}

TEST_CASE("an averaging window shorter than two steps is refused", "[averaging]") {
  auto [w, contacts] = bouncingRod(0.0);
  AveragingReport report;
  CHECK_THROWS_WITH(averagedPacking(w, contacts, 1e-7, 1, report), Catch::Contains("shorter than two time steps"));
  CHECK_THROWS_WITH(averagedPacking(w, contacts, 0.0, 1, report), Catch::Contains("positive"));
}
