#include <catch2/catch.hpp>

#include "shape.hpp"
#include "support.hpp"

using namespace rods;
using Catch::Matchers::WithinRel;

namespace {
// Brute-force area, centroid and polar moment of a swept shape on a fine grid (midpoint rule).
struct GridMoments { double area, cx, cy, second; };
GridMoments gridMoments(const Shape& s, double h) {
  double R = s.boundingRadius();
  GridMoments g{0, 0, 0, 0};
  auto dist2ToCore = [&](const Vec2& p) {
    const int n = s.vertexCount();
    double best = 1e300;
    if (n == 1) return (p - s.vertices[0]).squaredNorm();
    bool inside = n >= 3;
    for (int i = 0; i < n; ++i) {
      const Vec2 a = s.vertices[i], b = s.vertices[(i + 1) % n];
      const Vec2 e = b - a;
      const double t = std::clamp((p - a).dot(e) / e.squaredNorm(), 0.0, 1.0);
      best = std::min(best, (a + t * e - p).squaredNorm());
      if (cross(e, p - a) < 0) inside = false;
    }
    return inside ? 0.0 : best;
  };
  for (double x = -R + h / 2; x < R; x += h)
    for (double y = -R + h / 2; y < R; y += h) {
      const Vec2 p(x, y);
      if (dist2ToCore(p) <= s.radius * s.radius) {
        g.area += h * h; g.cx += x * h * h; g.cy += y * h * h; g.second += p.squaredNorm() * h * h;
      }
    }
  g.cx /= g.area; g.cy /= g.area;
  return g;
}
}  // namespace

TEST_CASE("rod area and moment of inertia match model.md", "[shape]") {
  // model.md: rho = w = 1 gives I = 0.6279, 9.573, 79.00 for d = 2, 5, 10.
  const double expected[] = {0.6279, 9.573, 79.00};
  const double ds[] = {2, 5, 10};
  for (int k = 0; k < 3; ++k) {
    const double d = ds[k];
    const AreaMoments m = areaMoments(makeRod(d));
    const double l = d - 1, r = 0.5;
    const double area = l + test::kPi * r * r;
    const double inertia = l * (l * l + 1) / 12 +
                           test::kPi * r * r * (r * r / 2 + l * l / 4 + 4 * l * r / (3 * test::kPi));
    CHECK_THAT(m.area, WithinRel(area, 1e-12));
    CHECK_THAT(m.second_moment, WithinRel(inertia, 1e-12));
    CHECK_THAT(m.second_moment, WithinRel(expected[k], 1e-3));  // model.md rounds to 4 digits
    CHECK(std::abs(m.first_moment.x()) < 1e-12);
  }
}

TEST_CASE("disk and zero-length rod are the same disk", "[shape]") {
  const Shape disk = makeRod(1.0, 2.0);
  REQUIRE(disk.vertexCount() == 1);
  REQUIRE(disk.edgeCount() == 0);
  const AreaMoments m = areaMoments(disk);
  CHECK_THAT(m.area, WithinRel(test::kPi, 1e-14));
  CHECK_THAT(m.second_moment, WithinRel(test::kPi / 2, 1e-14));
}

TEST_CASE("rod has two vertices and one contact edge", "[shape]") {
  const Shape rod = makeRod(5);
  CHECK(rod.vertexCount() == 2);
  CHECK(rod.edgeCount() == 1);
  CHECK_THAT(rod.boundingRadius(), WithinRel(2.5, 1e-14));
}

TEST_CASE("spheropolygon area and inertia: square analytic, triangle against a grid", "[shape]") {
  SECTION("square of side s swept by r") {
    const double s = 2.0, r = 0.3;
    const Shape sq = makeSpheropolygon({Vec2(0, 0), Vec2(s, 0), Vec2(s, s), Vec2(0, s)}, r);
    const AreaMoments m = areaMoments(sq);
    CHECK_THAT(m.area, WithinRel(s * s + 4 * s * r + test::kPi * r * r, 1e-12));
    // Square s^4/6; four strips s x r at distance s/2 + r/2; four quarter disks at the corners.
    const double strip = s * r * (s * s + r * r) / 12 + s * r * std::pow(s / 2 + r / 2, 2);
    const double quarter_about_corner = test::kPi * std::pow(r, 4) / 8;
    const double q_area = test::kPi * r * r / 4, q_off = 4 * r / (3 * test::kPi);
    const double corner_dist2 = 2 * std::pow(s / 2 + q_off, 2);
    const double quarter = quarter_about_corner - q_area * 2 * q_off * q_off + q_area * corner_dist2;
    CHECK_THAT(m.second_moment, WithinRel(std::pow(s, 4) / 6 + 4 * strip + 4 * quarter, 1e-12));
  }
  SECTION("asymmetric triangle is re-centred on its swept centroid") {
    const Shape tri = makeSpheropolygon({Vec2(0, 0), Vec2(3, 0), Vec2(0.5, 1.5)}, 0.4);
    const AreaMoments m = areaMoments(tri);
    CHECK(m.first_moment.norm() < 1e-12);
    const auto g = gridMoments(tri, 0.004);
    CHECK_THAT(m.area, WithinRel(g.area, 2e-3));
    CHECK_THAT(m.second_moment, WithinRel(g.second, 2e-3));
    CHECK(std::abs(g.cx) < 5e-3);
    CHECK(std::abs(g.cy) < 5e-3);
  }
  SECTION("non-convex cores are rejected") {
    CHECK_THROWS_AS(makeSpheropolygon({Vec2(0, 0), Vec2(2, 0), Vec2(1, 0.2), Vec2(1, 2)}, 0.1),
                    std::invalid_argument);
  }
}

TEST_CASE("bad rod parameters are rejected with the value", "[shape]") {
  CHECK_THROWS_WITH(makeRod(0.5), Catch::Contains("0.5"));
  CHECK_THROWS_AS(makeRod(std::nan("")), std::invalid_argument);
  CHECK_THROWS_AS(makeRod(3, -1), std::invalid_argument);
}
