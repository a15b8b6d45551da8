#include <catch2/catch.hpp>

#include <random>

#include "orientation.hpp"
#include "packings.hpp"

using namespace rods;
using namespace rods::analysis;
using test::addContact;
using test::addRod;
using Catch::Matchers::WithinAbs;

TEST_CASE("angles wrap onto [0, pi)", "[analysis][orientation]") {
  CHECK(wrapHalfTurn(test::kPi) == 0.0);
  CHECK_THAT(wrapHalfTurn(-test::kPi / 2), WithinAbs(test::kPi / 2, 1e-15));
  CHECK_THAT(wrapHalfTurn(7 * test::kPi + 0.25), WithinAbs(0.25, 1e-13));
  const double w = wrapHalfTurn(-1e-18);  // rounds to pi, must come back as 0
  CHECK((w >= 0.0 && w < test::kPi));
}

TEST_CASE("horizontal rods put all of f(theta) in the first bin", "[analysis][orientation]") {
  Packing p = test::emptyPacking(100);
  for (int i = 0; i < 50; ++i) addRod(p, 2 * i, 1, (i % 3) * test::kPi, 5);  // 0, pi, 2 pi
  const AngleHistogram f = orientationDistribution(p, 18);
  CHECK(f.count[0] == 50);
  CHECK_THAT(f.density[0], WithinAbs(1.0 / f.bin_width, 1e-12));
  for (int k = 1; k < 18; ++k) CHECK(f.density[k] == 0.0);
}

TEST_CASE("uniform orientations give a flat f(theta)", "[analysis][orientation]") {
  const int n = 200000, bins = 18;
  Packing p = test::emptyPacking(1);
  std::mt19937_64 rng(2024);
  // Six whole half turns: uniform modulo pi, and wrapping is exercised.
  std::uniform_real_distribution<double> angle(-3 * test::kPi, 3 * test::kPi);
  for (int i = 0; i < n; ++i) addRod(p, 0.5, 0.5, angle(rng), 2);
  const AngleHistogram f = orientationDistribution(p, bins);
  double integral = 0;
  for (int k = 0; k < bins; ++k) integral += f.density[k] * f.bin_width;
  CHECK_THAT(integral, WithinAbs(1.0, 1e-12));
  // Each count is binomial(n, 1/bins): within 5 sigma (a 6e-7 chance per bin of a false alarm,
  // and the seed is fixed). In density units that is 5 sd / (n bin_width) around 1/pi.
  const double q = 1.0 / bins, mean = n * q, sd = std::sqrt(n * q * (1 - q));
  for (int k = 0; k < bins; ++k) {
    CHECK(std::abs(f.count[k] - mean) < 5 * sd);
    CHECK_THAT(f.density[k], WithinAbs(1 / test::kPi, 5 * sd / (n * f.bin_width)));
  }
}
