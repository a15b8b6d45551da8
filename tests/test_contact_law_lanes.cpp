// The four-lane contact law (laws/contact_law_lanes.hpp) against the scalar law it mirrors: the
// same forces, torques and springs, bit for bit (signed zeros included), on random contacts and on
// each branch's edge cases (no overlap, a gap inside or beyond the cohesion range or sweeping
// across its edge, a spring of zero length or along the normal, sliding with the spring cut back,
// a fixed body).
#include <catch2/catch.hpp>

#include <cmath>
#include <cstring>
#include <vector>

#include "laws/contact_law_lanes.hpp"
#include "random.hpp"
#include "step_kernels.hpp"

using namespace rods;

namespace {

constexpr double kDt = 5e-6;

bool sameBits(double x, double y) { return std::memcmp(&x, &y, sizeof x) == 0; }

ParticleStore randomBodies(Random& rng, int n) {
  ParticleStore p;
  p.inv_mass.resize(n);
  for (auto* columns : {&p.x, &p.y, &p.th})
    for (auto& c : *columns) c.assign(n, 0.0);
  for (int i = 0; i < n; ++i) {
    p.x[0][i] = rng.uniform(0.0, 10.0);
    p.y[0][i] = rng.uniform(0.0, 10.0);
    // Scaled first derivatives (v dt), speeds from 1e-6 to 1: the dashpots below and above the cap.
    const double speed = std::pow(10.0, rng.uniform(-6.0, 0.0));
    p.x[1][i] = rng.uniform(-1.0, 1.0) * speed * kDt;
    p.y[1][i] = rng.uniform(-1.0, 1.0) * speed * kDt;
    p.th[1][i] = rng.uniform(-5.0, 5.0) * speed * kDt;
    p.inv_mass[i] = i == 0 ? 0.0 : rng.uniform(0.5, 2.0);  // body 0 is fixed (a wall)
  }
  p.first_mobile = 1;
  return p;
}

// A contact between two random bodies; `kind` picks the branch its numbers lead into.
ContactState randomContact(Random& rng, int n, int kind) {
  ContactState c;
  c.a = static_cast<int>(rng.uniform() * n) % n;
  do c.b = static_cast<int>(rng.uniform() * n) % n; while (c.b == c.a);
  const double angle = rng.uniform(0.0, 6.283185307179586);
  c.nx = std::cos(angle);
  c.ny = std::sin(angle);
  c.px = rng.uniform(0.0, 10.0);
  c.py = rng.uniform(0.0, 10.0);
  c.delta = rng.uniform(1e-6, 1e-3);
  c.xi_x = rng.uniform(-1e-5, 1e-5);
  c.xi_y = rng.uniform(-1e-5, 1e-5);
  switch (kind) {
    case 1: c.delta = -rng.uniform(0.0, 0.02); break;  // a gap: inside or beyond d_c = 0.01
    case 2: c.delta = 0.0; break;
    case 3: c.xi_x = c.xi_y = 0.0; break;  // a new contact
    case 4: c.xi_x = 3e-5 * c.nx; c.xi_y = 3e-5 * c.ny; break;  // the spring along the normal
    case 5: c.xi_x = rng.uniform(-1.0, 1.0); c.xi_y = rng.uniform(-1.0, 1.0); break;  // slides, cut back
    case 6: c.a = 0; break;  // against the fixed body
    case 7: c.delta = -(0.01 + rng.uniform(-2e-6, 2e-6)); break;  // the gap's sweep crosses d_c
    default: break;
  }
  return c;
}

template <bool kCohesion, class Tangential>
void compareOn(std::vector<ContactState> contacts, const ParticleStore& p) {
  const ModelParams params;  // the model's defaults: k_n 1e3, k_t 1e2, gamma_n 3e2, gamma_t 1e2, mu 0.5
  const laws::ContactLaw<Tangential> law = laws::makeLaw<Tangential>(params);
  const laws::ConstantCohesion cohesion{10.0, 0.01, kDt};
  const double inv_dt = 1.0 / kDt;
  const std::vector<ContactState> before = contacts;
  std::vector<ContactState> scalar = contacts;
  std::vector<ContactForce> scalar_forces(contacts.size()), lane_forces(contacts.size());
  for (std::size_t k = 0; k < scalar.size(); ++k) {
    ContactState& c = scalar[k];
    const laws::BodyMotion ma = bodyMotion(p, c.a, inv_dt), mb = bodyMotion(p, c.b, inv_dt);
    law.apply(c, scalar_forces[k], ma, mb, 1.0 / (p.inv_mass[c.a] + p.inv_mass[c.b]), kDt);
    if constexpr (kCohesion) laws::addCohesion(c, scalar_forces[k], cohesion, ma, mb);
  }
  for (std::size_t k = 0; k + 4 <= contacts.size(); k += 4)
    laws::applyToFourContacts<kCohesion>(law, cohesion, p, inv_dt, kDt, contacts.data() + k,
                                         lane_forces.data() + k);
  int differing = 0, cut_back = 0, loaded = 0;
  for (std::size_t k = 0; k < contacts.size(); ++k) {
    const ContactForce &s = scalar_forces[k], &l = lane_forces[k];
    const bool same = sameBits(s.fx, l.fx) && sameBits(s.fy, l.fy) && sameBits(s.tau_a, l.tau_a) &&
                      sameBits(s.tau_b, l.tau_b) && sameBits(scalar[k].xi_x, contacts[k].xi_x) &&
                      sameBits(scalar[k].xi_y, contacts[k].xi_y);
    if (!same) {
      ++differing;
      UNSCOPED_INFO("contact " << k << ": fx " << s.fx << " vs " << l.fx << ", xi_x " << scalar[k].xi_x
                               << " vs " << contacts[k].xi_x);
    }
    if (s.fx != 0.0 || s.fy != 0.0) ++loaded;
    // Sliding: the spring was cut back to mu F_el / k_t (the capped branch ran).
    auto length2 = [](const ContactState& c) { return c.xi_x * c.xi_x + c.xi_y * c.xi_y; };
    if (before[k].delta > 0.0 && length2(scalar[k]) > 0.0 && length2(scalar[k]) < 0.25 * length2(before[k])) ++cut_back;
  }
  CHECK(differing == 0);
  CHECK(loaded > static_cast<int>(contacts.size()) / 4);  // the comparison is not of zeros
  if constexpr (Tangential::enabled) CHECK(cut_back > 0);
}

std::vector<ContactState> mixedContacts(Random& rng, int bodies, int count) {
  std::vector<ContactState> contacts;
  for (int k = 0; k < count; ++k) contacts.push_back(randomContact(rng, bodies, k % 8));
  return contacts;
}

}  // namespace

TEST_CASE("four lanes give the scalar Hertz + Cundall-Strack law bit for bit", "[lanes]") {
  Random rng(11);
  const ParticleStore p = randomBodies(rng, 50);
  compareOn<false, laws::CundallStrack>(mixedContacts(rng, 50, 4 * 700), p);
}

TEST_CASE("four lanes give the scalar law with cohesion bit for bit", "[lanes]") {
  Random rng(12);
  const ParticleStore p = randomBodies(rng, 50);
  compareOn<true, laws::CundallStrack>(mixedContacts(rng, 50, 4 * 700), p);
}

TEST_CASE("four lanes give the frictionless law bit for bit", "[lanes]") {
  Random rng(13);
  const ParticleStore p = randomBodies(rng, 50);
  std::vector<ContactState> contacts = mixedContacts(rng, 50, 4 * 300);
  const ModelParams params;
  const auto law = laws::makeLaw<laws::NoFriction>(params);
  const laws::ConstantCohesion cohesion{10.0, 0.01, kDt};
  std::vector<ContactForce> lanes_out(contacts.size());
  for (std::size_t k = 0; k < contacts.size(); k += 4)
    laws::applyToFourContacts<true>(law, cohesion, p, 1.0 / kDt, kDt, contacts.data() + k, lanes_out.data() + k);
  int differing = 0;
  for (std::size_t k = 0; k < contacts.size(); ++k) {
    ContactState c = contacts[k];
    ContactForce f;
    const laws::BodyMotion ma = bodyMotion(p, c.a, 1.0 / kDt), mb = bodyMotion(p, c.b, 1.0 / kDt);
    law.apply(c, f, ma, mb, 1.0 / (p.inv_mass[c.a] + p.inv_mass[c.b]), kDt);
    laws::addCohesion(c, f, cohesion, ma, mb);
    if (!sameBits(f.fx, lanes_out[k].fx) || !sameBits(f.fy, lanes_out[k].fy) ||
        !sameBits(f.tau_a, lanes_out[k].tau_a) || !sameBits(f.tau_b, lanes_out[k].tau_b))
      ++differing;
  }
  CHECK(differing == 0);
}
