#include <catch2/catch.hpp>

#include <random>

#include "janssen_fit.hpp"

using namespace rods::analysis;
using Catch::Matchers::WithinAbs;
using Catch::Matchers::WithinRel;

namespace {
std::vector<double> depths(int n, double x_max) {
  std::vector<double> x(n);
  for (int k = 0; k < n; ++k) x[k] = x_max * (k + 0.5) / n;
  return x;
}
}  // namespace

TEST_CASE("exact Janssen data are recovered to 1e-8", "[analysis][janssen]") {
  // Saturation depths from far inside to beyond the data: the start must find each of them.
  for (double h_s : {0.2, 1.2, 2.2, 6.0}) {
    const double sigma_m = 4.8;
    const std::vector<double> x = depths(25, 8.0);
    std::vector<double> p;
    for (double xi : x) p.push_back(janssenPressure(xi, sigma_m, h_s));
    const JanssenFit fit = fitJanssen(x, p);
    CHECK(fit.converged);
    CHECK(fit.points == 25);
    CHECK_THAT(fit.sigma_m, WithinRel(sigma_m, 1e-8));
    CHECK_THAT(fit.h_s, WithinRel(h_s, 1e-8));
    CHECK(fit.rms_residual < 1e-10);
  }
}

TEST_CASE("noisy Janssen data: parameters within their reported errors", "[analysis][janssen]") {
  const double sigma_m = 2.5, h_s = 1.2, noise = 0.05;
  const std::vector<double> x = depths(30, 6.0);
  int within_2 = 0;
  const int seeds = 40;
  for (int seed = 1; seed <= seeds; ++seed) {
    std::mt19937_64 rng(seed);
    std::normal_distribution<double> eps(0, noise);
    std::vector<double> p;
    for (double xi : x) p.push_back(janssenPressure(xi, sigma_m, h_s) + eps(rng));
    const JanssenFit fit = fitJanssen(x, p);
    REQUIRE(fit.converged);
    // The estimates are close to Gaussian here (errors ~1-3 % of the values): 4 sigma never
    // fails by chance in 40 draws (6e-5 each).
    CHECK(std::abs(fit.sigma_m - sigma_m) < 4 * fit.sigma_m_error);
    CHECK(std::abs(fit.h_s - h_s) < 4 * fit.h_s_error);
    // The residual scatter estimates the noise: s^2 has 28 degrees of freedom, ~13 % spread.
    CHECK_THAT(fit.rms_residual * std::sqrt(30.0 / 28.0), WithinRel(noise, 0.5));
    if (std::abs(fit.h_s - h_s) < 2 * fit.h_s_error) ++within_2;
  }
  // Calibrated errors put ~95 % within 2 sigma: 38 of 40 expected; fewer than 32 would mean the
  // errors are too small (binomial(40, 0.95) gives < 32 with probability 1e-4).
  CHECK(within_2 >= 32);
}

TEST_CASE("data without saturation or too few points are reported, not fitted", "[analysis][janssen]") {
  const std::vector<double> x = depths(20, 5.0);
  std::vector<double> line;
  for (double xi : x) line.push_back(3 * xi);
  CHECK_FALSE(fitJanssen(x, line).converged);  // h_s runs off beyond 100 x_max
  const JanssenFit two = fitJanssen({1.0, 2.0}, {1.0, 1.5});
  CHECK(std::isnan(two.h_s_error));
  CHECK(fitJanssen({}, {}).points == 0);
}
