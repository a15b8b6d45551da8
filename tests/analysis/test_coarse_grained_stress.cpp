#include <catch2/catch.hpp>

#include "coarse_grained_stress.hpp"
#include "packings.hpp"

using namespace rods;
using namespace rods::analysis;
using test::addContact;
using test::addRod;
using Catch::Matchers::WithinAbs;
using Catch::Matchers::WithinRel;

namespace {
// 8-point Gauss-Legendre on [0, 1] applied to each of m equal sub-intervals: an independent
// check of the closed-form line integral.
double numericSegmentKernel(const Vec2& r, const Vec2& a, const Vec2& b, double s, int m) {
  static const double xg[4] = {0.1834346424956498, 0.5255324099163290, 0.7966664774136267, 0.9602898564975363};
  static const double wg[4] = {0.3626837833783620, 0.3137066458778873, 0.2223810344533745, 0.1012285362903763};
  double sum = 0;
  for (int k = 0; k < m; ++k)
    for (int q = 0; q < 4; ++q)
      for (double sign : {-1.0, 1.0}) {
        const double t = (k + 0.5 * (1 + sign * xg[q])) / m;
        const Vec2 d = r - a - t * (b - a);
        sum += 0.5 * wg[q] / m * std::exp(-d.squaredNorm() / (2 * s * s)) / (2 * test::kPi * s * s);
      }
  return sum;
}
}  // namespace

TEST_CASE("segment kernel: closed form matches quadrature and integrates to 1", "[analysis][cg]") {
  const double s = 1.3;
  const Vec2 a(0.2, -0.1), b(2.2, 1.4);
  for (const Vec2& r : {Vec2(0, 0), Vec2(1.5, 0.7), Vec2(-3, 2), Vec2(6, 4), Vec2(1, -4)})
    // 64 Gauss points on a 2.5 long piece of a width-1.3 Gaussian: error far below 1e-14.
    CHECK_THAT(segmentKernel(r, a, b, s), WithinAbs(numericSegmentKernel(r, a, b, s, 16), 1e-14));
  // Midpoint sums of a Gaussian on a grid of spacing s/8 are exact to exp(-2 pi^2 64) and the
  // box reaches 8 s past the piece (missing mass ~ exp(-32)): 1e-12 leaves room for rounding.
  for (const Vec2& to : {b, a}) {  // a piece and a point
    const double h = s / 8, lo = -8 * s - 1, hi = 8 * s + 3;
    double sum = 0;
    for (double x = lo + h / 2; x < hi; x += h)
      for (double y = lo + h / 2; y < hi; y += h) sum += segmentKernel(Vec2(x, y), a, to, s) * h * h;
    CHECK_THAT(sum, WithinAbs(1.0, 1e-12));
  }
}

TEST_CASE("coarse-grained field of a uniformly loaded lattice equals the RVE average", "[analysis][cg]") {
  // Horizontal rods d = 3 end to end (period 3) in 60 unit rows; each pair of rows touches at
  // two points per rod, x = +-1 from its centre, with a vertical compression f: every rod has
  // M_yy = 2 f, M_xy = M_yx = M_xx = 0, so the mean stress is 2 f / 3 per unit area.
  const double d = 3, f = 1.5;
  const int columns = 20, rows = 60;
  Packing p = test::emptyPacking(columns * d, 1, 0);  // g = 0: stresses in force per length
  for (int j = 0; j < rows; ++j)
    for (int i = 0; i < columns; ++i) addRod(p, d * (i + 0.5), j + 0.5, 0.0, d);
  auto rod = [&](int i, int j) { return j * columns + i; };
  for (int j = 0; j <= rows; ++j)
    for (int i = 0; i < columns; ++i)
      for (double side : {-1.0, 1.0}) {
        const Vec2 point(d * (i + 0.5) + side, j);
        // The floor and the lid (-1) close the load path at the ends.
        if (j == 0) addContact(p, rod(i, 0), -1, point, Vec2(0, f));
        else if (j == rows) addContact(p, rod(i, rows - 1), -1, point, Vec2(0, -f));
        else addContact(p, rod(i, j), rod(i, j - 1), point, Vec2(0, f));
      }
  const double s = d, cutoff = 6;
  const StressField field = coarseGrainedStress(p, boxFieldGrid(p, 1.5), s, cutoff);
  const RveGrid rve = rveStress(p, particleStresses(p), 15);
  REQUIRE(rve.nx == 4);
  REQUIRE(rve.ny == 4);
  // The interior RVE (ix 1..2, rows 1..2) are 15 = 5 s from the lattice edge. The field there
  // is uniform to: ripple of a period-3 line pattern under a width-3 Gaussian, 2 exp(-2 pi^2) ~
  // 5e-9; mass beyond 5 s of the nearest edge, erfc(5 / sqrt 2) / 2 ~ 3e-7; the cutoff at 6 s,
  // exp(-18) ~ 2e-8. Relative tolerance 1e-6.
  const RveComparison cmp = compareWithRve(field, rve);
  for (int iy = 1; iy <= 2; ++iy)
    for (int ix = 1; ix <= 2; ++ix) {
      const int k = rve.index(ix, iy);
      CHECK(cmp.nodes[k] == 100);  // 10 x 10 nodes of spacing 1.5
      CHECK_THAT(cmp.rve[k](1, 1), WithinRel(2 * f / d, 1e-12));
      CHECK_THAT(cmp.field_mean[k](1, 1), WithinRel(cmp.rve[k](1, 1), 1e-6));
      CHECK_THAT(cmp.field_mean[k](0, 0), WithinAbs(0.0, 1e-6 * 2 * f / d));
      CHECK_THAT(cmp.field_mean[k](0, 1), WithinAbs(0.0, 1e-6 * 2 * f / d));
    }
  // Pointwise too, at a node in the middle.
  const Tensor2 mid = field.sigma[field.grid.index(field.grid.nx / 2, field.grid.ny / 2)];
  CHECK_THAT(mid(1, 1), WithinRel(2 * f / d, 1e-6));
  // The field's integral is sum_i M_i (kernel of mass 1): on a grid reaching 6 s past the
  // lattice it holds to the cutoff's exp(-18) ~ 2e-8 of the total (the midpoint sum of a
  // width-3 Gaussian at spacing 1.5 is exact to exp(-2 pi^2 4) ~ 1e-34).
  FieldGrid wide{-24, -24, 1.5, static_cast<int>((p.box_width + 48) / 1.5), (rows + 48) * 2 / 3};
  const StressField all = coarseGrainedStress(p, wide, s, cutoff);
  double integral = 0;
  for (const Tensor2& t : all.sigma) integral += t(1, 1) * 1.5 * 1.5;
  CHECK_THAT(integral, WithinRel(2 * f * rows * columns, 1e-7));
}
