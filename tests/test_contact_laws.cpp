// The Cundall-Strack law on its own, against hand-computed updates (model.md, "Forces").
#include <catch2/catch.hpp>

#include <cmath>

#include "laws/cundall_strack.hpp"

using namespace rods;
using Catch::Matchers::WithinAbs;
using Catch::Matchers::WithinRel;

namespace {
const laws::CundallStrack law{100.0, 100.0, 0.5};  // k_T, gamma_T, mu
const Vec2 n_up(0.0, 1.0);
constexpr double dt = 5e-6;
}  // namespace

TEST_CASE("below the cap the spring grows by v_t dt and the force is -k_T xi - gamma_T m v_t",
          "[friction]") {
  Vec2 xi(2e-6, 0.0);
  const Vec2 v_t(0.1, 0.0);
  const double m_eff = 1e-6, f_el = 1.0;  // cap 0.5, far away
  const Vec2 f = law.force(xi, n_up, v_t, f_el, m_eff, dt);
  CHECK_THAT(xi.x(), WithinRel(2e-6 + 0.1 * dt, 1e-12));
  CHECK(xi.y() == 0.0);
  CHECK_THAT(f.x(), WithinRel(-100.0 * (2e-6 + 0.1 * dt) - 100.0 * 1e-6 * 0.1, 1e-12));
}

TEST_CASE("an elastic force above the cap truncates the spring to mu F_el / k_T", "[friction]") {
  Vec2 xi(1e-3, 0.0);  // k_T xi = 0.1, cap = 0.5 * 0.02 = 0.01
  const double f_el = 0.02;
  const Vec2 f = law.force(xi, n_up, Vec2(0, 0), f_el, 1e-6, dt);
  CHECK_THAT(f.norm(), WithinRel(0.5 * f_el, 1e-12));
  CHECK(f.x() < 0.0);
  CHECK_THAT(xi.x(), WithinRel(0.5 * f_el / 100.0, 1e-12));
}

TEST_CASE("a force capped because of its dashpot leaves the shorter spring alone", "[friction]") {
  // The dashpot alone exceeds the cap while k_T xi is below it: "truncated" must not lengthen
  // the spring, which would store energy that no work put there.
  Vec2 xi(0.0, 0.0);
  const Vec2 v_t(1.0, 0.0);
  const double m_eff = 1e-4, f_el = 4e-3;  // dashpot 1e-2, cap 2e-3, k_T v dt = 5e-4
  const Vec2 f = law.force(xi, n_up, v_t, f_el, m_eff, dt);
  CHECK_THAT(f.norm(), WithinRel(0.5 * f_el, 1e-12));
  CHECK(f.x() < 0.0);
  CHECK_THAT(xi.x(), WithinRel(1.0 * dt, 1e-12));
  CHECK(100.0 * xi.norm() < 0.5 * f_el);
}

TEST_CASE("a turned normal rotates the spring into the new tangent line, keeping its length",
          "[friction]") {
  Vec2 xi(1e-4, 0.0);
  const double a = 0.3;
  const Vec2 n(std::sin(a), std::cos(a));
  law.force(xi, n, Vec2(0, 0), 1.0, 1e-6, dt);
  CHECK_THAT(xi.norm(), WithinRel(1e-4, 1e-12));
  CHECK_THAT(xi.dot(n), WithinAbs(0.0, 1e-18));
  CHECK(xi.x() > 0.0);  // same sense as before
}

TEST_CASE("without overlap there is no friction and the spring is forgotten", "[friction]") {
  Vec2 xi(1e-4, 0.0);
  const Vec2 f = law.force(xi, n_up, Vec2(1, 0), 0.0, 1e-6, dt);
  CHECK(f.norm() == 0.0);
  CHECK(xi.norm() == 0.0);
}
