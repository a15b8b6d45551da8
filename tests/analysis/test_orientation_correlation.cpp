#include <catch2/catch.hpp>

#include <random>

#include "orientation_correlation.hpp"
#include "packings.hpp"

using namespace rods;
using namespace rods::analysis;
using test::addContact;
using test::addRod;
using Catch::Matchers::WithinAbs;

TEST_CASE("aligned lattice: Q = 1 in every non-empty bin", "[analysis][q]") {
  Packing p = test::emptyPacking(60);
  for (int j = 0; j < 20; ++j)
    for (int i = 0; i < 10; ++i) addRod(p, 6 * i + 3, j + 0.5, (j % 2) * test::kPi, 5);  // 0 or pi
  const OrientationCorrelation q = orientationCorrelation(p, 15, 60);
  long long pairs = 0;
  for (std::size_t k = 0; k < q.q.size(); ++k) {
    if (q.pairs[k] == 0) {
      CHECK(std::isnan(q.q[k]));
      continue;
    }
    pairs += q.pairs[k];
    CHECK_THAT(q.q[k], WithinAbs(1.0, 1e-12));
  }
  CHECK(pairs > 0);
}

TEST_CASE("checkerboard of crossed rods: -1 at the neighbours, +1 at the diagonals", "[analysis][q]") {
  const int n = 12;
  Packing p = test::emptyPacking(n);
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) addRod(p, i + 0.5, j + 0.5, ((i + j) % 2) * test::kPi / 2, 1);
  // Bins of 0.1: r = 1 falls in [1.0, 1.1), r = sqrt 2 in [1.4, 1.5), r = 2 in [2.0, 2.1).
  const OrientationCorrelation q = orientationCorrelation(p, 2.5, 25);
  CHECK(q.pairs[10] == 2 * n * (n - 1));        // horizontal plus vertical neighbours
  CHECK_THAT(q.q[10], WithinAbs(-1.0, 1e-12));
  CHECK(q.pairs[14] == 2 * (n - 1) * (n - 1));  // both diagonals
  CHECK_THAT(q.q[14], WithinAbs(1.0, 1e-12));
  CHECK(q.pairs[20] == 2 * n * (n - 2));
  CHECK_THAT(q.q[20], WithinAbs(1.0, 1e-12));
  CHECK(q.pairs[5] == 0);
}

TEST_CASE("random orientations: Q near 0, and the cell list finds every pair", "[analysis][q]") {
  const int n = 4000;
  Packing p = test::emptyPacking(100);
  std::mt19937_64 rng(99);
  std::uniform_real_distribution<double> u(0, 1);
  for (int i = 0; i < n; ++i) addRod(p, 100 * u(rng), 100 * u(rng), test::kPi * u(rng), 3);
  const double r_max = 6;
  const int bins = 12;
  const OrientationCorrelation q = orientationCorrelation(p, r_max, bins);

  // Brute force over all pairs for the counts and sums.
  std::vector<long long> pairs(bins, 0);
  std::vector<double> sum(bins, 0);
  for (int i = 0; i < n; ++i)
    for (int j = i + 1; j < n; ++j) {
      const double r = std::hypot(p.x[i] - p.x[j], p.y[i] - p.y[j]);
      if (r >= r_max) continue;
      const int k = std::min(bins - 1, static_cast<int>(r / (r_max / bins)));
      ++pairs[k];
      sum[k] += std::cos(2 * (p.theta[i] - p.theta[j]));
    }
  for (int k = 0; k < bins; ++k) {
    CHECK(q.pairs[k] == pairs[k]);
    REQUIRE(pairs[k] > 0);
    CHECK_THAT(q.q[k], WithinAbs(sum[k] / pairs[k], 1e-12));
    // For independent uniform angles cos 2(ti - tj) has mean 0 and variance 1/2, and two pairs
    // sharing a rod are uncorrelated (averaging over the other rod's angle kills the product),
    // so the bin mean has standard deviation 1 / sqrt(2 pairs): 5 sigma.
    CHECK(std::abs(q.q[k]) < 5 / std::sqrt(2.0 * pairs[k]));
  }
}
