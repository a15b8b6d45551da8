#include <catch2/catch.hpp>

#include <random>

#include "clipped_area.hpp"
#include "packings.hpp"

using namespace rods;
using namespace rods::analysis;
using Catch::Matchers::WithinAbs;

namespace {
double fullArea(double d) { return rodArea(d); }
}  // namespace

TEST_CASE("disk-triangle pieces add up to known disk areas", "[analysis][clip]") {
  const double r = 0.7;
  auto diskInPolygon = [r](std::initializer_list<Vec2> poly) {
    std::vector<Vec2> v(poly);
    double s = 0;
    for (std::size_t i = 0; i < v.size(); ++i) s += diskTriangleArea(v[i], v[(i + 1) % v.size()], r);
    return s;
  };
  // A square around the whole disk holds all of it; a square inside it only itself; the positive
  // quadrant a quarter. Only rounding separates these from the exact values.
  CHECK_THAT(diskInPolygon({{-2, -2}, {2, -2}, {2, 2}, {-2, 2}}), WithinAbs(test::kPi * r * r, 1e-14));
  CHECK_THAT(diskInPolygon({{-0.3, -0.3}, {0.3, -0.3}, {0.3, 0.3}, {-0.3, 0.3}}), WithinAbs(0.36, 1e-14));
  CHECK_THAT(diskInPolygon({{0, 0}, {5, 0}, {5, 5}, {0, 5}}), WithinAbs(test::kPi * r * r / 4, 1e-14));
  // Clockwise order flips the sign.
  CHECK_THAT(diskInPolygon({{-2, 2}, {2, 2}, {2, -2}, {-2, -2}}), WithinAbs(-test::kPi * r * r, 1e-14));
}

TEST_CASE("a rod inside the rectangle counts whole, outside not at all", "[analysis][clip]") {
  const double d = 5, a = coreHalfLength(d);
  CHECK_THAT(rodAreaInRect(Vec2(10, 10), 0.3, a, 0.5, Rect{0, 0, 20, 20}), WithinAbs(fullArea(d), 1e-13));
  CHECK(rodAreaInRect(Vec2(10, 10), 0.3, a, 0.5, Rect{13.6, 0, 20, 20}) == 0.0);
}

TEST_CASE("cuts through a rod's centre and along a vertical rod have exact areas", "[analysis][clip]") {
  const double d = 5, a = coreHalfLength(d), A = fullArea(d);
  // Point symmetry about the centre: any horizontal cut through it halves the rod.
  for (double theta : {0.0, 0.4, 1.1, test::kPi / 2, 2.5, -0.7})
    CHECK_THAT(rodAreaInRect(Vec2(3, 4), theta, a, 0.5, Rect{-10, -10, 10, 4}), WithinAbs(A / 2, 1e-13));
  // A vertical rod is a strip of width 1 away from its caps: a cut t above the centre adds t.
  for (double t : {0.25, 1.0, 1.9})
    CHECK_THAT(rodAreaInRect(Vec2(3, 4), test::kPi / 2, a, 0.5, Rect{-10, -10, 10, 4 + t}),
               WithinAbs(A / 2 + t, 1e-13));
  // And a horizontal rod cut vertically at distance t from its centre, likewise.
  CHECK_THAT(rodAreaInRect(Vec2(3, 4), 0.0, a, 0.5, Rect{3 - 1.5, -10, 30, 10}), WithinAbs(A / 2 + 1.5, 1e-13));
}

TEST_CASE("clipped areas over a tiling sum to the rod area", "[analysis][clip]") {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(0, 1);
  for (int trial = 0; trial < 200; ++trial) {
    const double d = 1 + 9 * u(rng), theta = 2 * test::kPi * u(rng);
    const Vec2 c(5 + u(rng), 5 + u(rng));
    // Irregular tiling of [0, 11] x [0, 11] (the rod is at most 5.5 from its centre).
    const double xs[] = {0, 2.1 + u(rng), 4.4 + u(rng), 5.5 + u(rng), 7.3 + u(rng), 11};
    const double ys[] = {0, 3.2 + u(rng), 4.9 + u(rng), 6.1 + u(rng), 11};
    double sum = 0;
    for (int i = 0; i < 5; ++i)
      for (int j = 0; j < 4; ++j)
        sum += rodAreaInRect(c, theta, coreHalfLength(d), 0.5, Rect{xs[i], ys[j], xs[i + 1], ys[j + 1]});
    // The pieces are computed independently; only rounding (~1e-15 each) may separate them.
    CHECK_THAT(sum, WithinAbs(fullArea(d), 1e-12));
  }
}

TEST_CASE("clipped area agrees with counting grid points", "[analysis][clip]") {
  const double d = 5, a = coreHalfLength(d), theta = 0.6;
  const Vec2 c(0.3, -0.2);
  const Rect rect{-1.0, -0.5, 4.0, 3.0};
  const double h = 2e-3;
  const Vec2 u(std::cos(theta), std::sin(theta));
  double counted = 0;
  for (double x = rect.x0 + h / 2; x < rect.x1; x += h)
    for (double y = rect.y0 + h / 2; y < rect.y1; y += h) {
      const Vec2 q = Vec2(x, y) - c;
      const double t = std::clamp(q.dot(u), -a, a);
      if ((q - t * u).squaredNorm() <= 0.25) counted += h * h;
    }
  // Only cells cut by the boundary can be miscounted, each by at most h^2: the boundary inside
  // the rectangle is shorter than the rod's perimeter P = 2(d-1) + pi, and crosses at most
  // 2 P / h cells, so the error is below 2 P h.
  const double bound = 2 * (2 * (d - 1) + test::kPi) * h;
  CHECK_THAT(rodAreaInRect(c, theta, a, 0.5, rect), WithinAbs(counted, bound));
}
