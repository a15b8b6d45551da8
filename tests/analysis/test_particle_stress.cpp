#include <catch2/catch.hpp>

#include "packings.hpp"
#include "particle_stress.hpp"

using namespace rods;
using namespace rods::analysis;
using test::addContact;
using test::addRod;
using Catch::Matchers::WithinAbs;

TEST_CASE("rod squeezed end to end: sigma_xx = F (d - 1) / A, compression positive", "[analysis][stress]") {
  // rho g W = 2 * 0.5 * 10 = 10: the tensor comes out in those units.
  const double d = 5, F = 3, unit = 10;
  Packing p = test::emptyPacking(10, 2, 0.5);
  addRod(p, 4, 2, 0, d);
  addContact(p, 0, -1, Vec2(4 + 2, 2), Vec2(-F, 0));  // right core end, pushed left
  addContact(p, -1, 0, Vec2(4 - 2, 2), Vec2(-F, 0));  // left end: the force on the wall is -F
  const ParticleStress s = particleStresses(p);
  const Tensor2& t = s.sigma[0];
  // Rounding only: every term is a product of small exact numbers.
  CHECK_THAT(t(0, 0), WithinAbs(F * (d - 1) / rodArea(d) / unit, 1e-15));
  CHECK_THAT(t(0, 1), WithinAbs(0.0, 1e-15));
  CHECK_THAT(t(1, 0), WithinAbs(0.0, 1e-15));
  CHECK_THAT(t(1, 1), WithinAbs(0.0, 1e-15));
  CHECK(s.contacts[0] == 2);
  CHECK_THAT(s.principal[0].major, WithinAbs(t(0, 0), 1e-15));
  CHECK_THAT(s.principal[0].phi, WithinAbs(0.0, 1e-15));
  // Pulling instead of pushing flips the sign: tension is negative.
  Packing pulled = p;
  pulled.fx = {F, F};
  CHECK(particleStresses(pulled).sigma[0](0, 0) < 0);
}

TEST_CASE("disk under n equal radial forces: isotropic r f n / (2 A)", "[analysis][stress]") {
  const int n = 7;
  const double f = 2.0, r = 0.5;
  Packing p = test::emptyPacking(1, 1, 1);
  addRod(p, 0, 0, 0.3, 1.0);
  for (int k = 0; k < n; ++k) {
    const Vec2 e(std::cos(2 * test::kPi * k / n + 0.1), std::sin(2 * test::kPi * k / n + 0.1));
    addContact(p, 0, -1, r * e, -f * e);
  }
  const ParticleStress s = particleStresses(p);
  // sum e (x) e over n >= 3 evenly spaced directions is (n/2) I.
  const double expected = r * f * n / 2 / rodArea(1.0);
  CHECK_THAT(s.sigma[0](0, 0), WithinAbs(expected, 1e-14));
  CHECK_THAT(s.sigma[0](1, 1), WithinAbs(expected, 1e-14));
  CHECK_THAT(s.sigma[0](0, 1), WithinAbs(0.0, 1e-14));
  CHECK_THAT(s.principal[0].major - s.principal[0].minor, WithinAbs(0.0, 1e-14));
}

TEST_CASE("torque-free forces give a symmetric tensor; a torque shows as its antisymmetric part",
          "[analysis][stress]") {
  Packing p = test::emptyPacking(1, 1, 1);
  addRod(p, 1, 1, 0.7, 4);
  const Vec2 u(std::cos(0.7), std::sin(0.7)), n = perp(u);
  // Two equal and opposite forces, both along the axis, at the two ends: no torque.
  addContact(p, 0, -1, Vec2(1, 1) + 1.5 * u, -2.0 * u + 0.0 * n);
  addContact(p, 0, -1, Vec2(1, 1) - 1.5 * u, 2.0 * u);
  Tensor2 t = particleStresses(p).sigma[0];
  CHECK_THAT(t(0, 1) - t(1, 0), WithinAbs(0.0, 1e-14));
  // Squeezed along its axis at 0.7 rad: that is the major direction.
  CHECK_THAT(principal(t).phi, WithinAbs(0.7, 1e-12));
  // A couple: +g n at one end, -g n at the other: torque 2 * 1.5 * g; M_xy - M_yx = -torque.
  const double g = 0.5;
  addContact(p, 0, -1, Vec2(1, 1) + 1.5 * u, g * n);
  addContact(p, 0, -1, Vec2(1, 1) - 1.5 * u, -g * n);
  t = particleStresses(p).sigma[0];
  CHECK_THAT((t(0, 1) - t(1, 0)) * rodArea(4), WithinAbs(-3.0 * g, 1e-14));
}

TEST_CASE("principal direction follows the squeeze axis", "[analysis][stress]") {
  for (double phi : {0.0, 0.3, test::kPi / 2, 2.0, 3.0}) {
    const Vec2 e(std::cos(phi), std::sin(phi));
    Tensor2 t = 3.0 * e * e.transpose() + 0.5 * Tensor2::Identity();
    const Principal pr = principal(t);
    CHECK_THAT(pr.major, WithinAbs(3.5, 1e-14));
    CHECK_THAT(pr.minor, WithinAbs(0.5, 1e-14));
    CHECK_THAT(pr.phi, WithinAbs(phi, 1e-12));
  }
}

TEST_CASE("P(phi) of a vertically loaded lattice sits in the vertical bin", "[analysis][stress]") {
  const Packing p = test::stackedColumn(30, 5, 1, 1);
  const ParticleStress s = particleStresses(p);
  const AngleHistogram h = principalDirectionDistribution(s, 18);
  CHECK(h.total == 30);
  // phi = pi/2 is the edge between bins 8 and 9 of 18; rounding may put it in either.
  CHECK(h.count[8] + h.count[9] == 30);
  double integral = 0;
  for (double v : h.density) integral += v * h.bin_width;
  CHECK_THAT(integral, WithinAbs(1.0, 1e-12));
  // A rattler without contacts is left out of P(phi).
  Packing with_rattler = p;
  addRod(with_rattler, 2.5, 40, 0, 5);
  CHECK(principalDirectionDistribution(particleStresses(with_rattler), 18).total == 30);
}
