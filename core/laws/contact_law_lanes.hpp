#pragma once
// The contact law (ContactLaw::apply, then addCohesion when kCohesion) on four contacts at once.
//
// Why: one contact's law is a chain of square roots and divisions (the Hertz root, the spring's
// two lengths, the Coulomb cap) of about 280 instructions, longer than the out-of-order window,
// so the scalar loop waited on each chain in turn (a sampled profile put 17 % of the force pass on
// the compare after the first root). Four independent chains side by side hide that latency.
// Every lane does the scalar code's IEEE operations in its order (branches become selects of
// values both sides computed), so the forces and springs are bit for bit the scalar law's;
// tests/test_contact_law_lanes.cpp compares the two on random and edge-case contacts.
#include <cstddef>

#include "../contact.hpp"
#include "../lanes4.hpp"
#include "../particles.hpp"
#include "contact_law.hpp"

namespace rods::laws {

// Four contacts' ContactForce fields, one lane each.
struct ForceLanes {
  lanes::D4 fx, fy, tau_a, tau_b;
};

// Contacts c[0..3] (consecutive records) of particles p: their forces, their springs updated,
// exactly as four calls of ContactLaw::apply (and addCohesion) would.
template <bool kCohesion, class Tangential, class Record>
[[gnu::always_inline]] inline ForceLanes applyToFourContacts(const ContactLaw<Tangential>& law,
                                                             const ConstantCohesion& cohesion, const ParticleStore& p,
                                                             double inv_dt, double dt, Record* c) {
  using lanes::D4;
  using lanes::M4;
  using lanes::select;
  using lanes::splat;
  const int a[4] = {c[0].a, c[1].a, c[2].a, c[3].a};
  const int b[4] = {c[0].b, c[1].b, c[2].b, c[3].b};
  auto ofContacts = [&](double ContactState::*field) {
    return D4{c[0].*field, c[1].*field, c[2].*field, c[3].*field};
  };
  auto ofParticles = [](const std::vector<double>& v, const int (&i)[4]) {
    return D4{v[i[0]], v[i[1]], v[i[2]], v[i[3]]};
  };
  const D4 zero = splat(0.0);
  const D4 nx = ofContacts(&ContactState::nx), ny = ofContacts(&ContactState::ny);
  const D4 px = ofContacts(&ContactState::px), py = ofContacts(&ContactState::py);
  const D4 delta = ofContacts(&ContactState::delta);

  // bodyMotion and m_eff (step_kernels.hpp).
  const D4 inv_dt4 = splat(inv_dt);
  const D4 rax = px - ofParticles(p.x[0], a), ray = py - ofParticles(p.y[0], a);
  const D4 rbx = px - ofParticles(p.x[0], b), rby = py - ofParticles(p.y[0], b);
  const D4 vax = ofParticles(p.x[1], a) * inv_dt4, vay = ofParticles(p.y[1], a) * inv_dt4;
  const D4 vbx = ofParticles(p.x[1], b) * inv_dt4, vby = ofParticles(p.y[1], b) * inv_dt4;
  const D4 wa = ofParticles(p.th[1], a) * inv_dt4, wb = ofParticles(p.th[1], b) * inv_dt4;
  const D4 m_eff = splat(1.0) / (ofParticles(p.inv_mass, a) + ofParticles(p.inv_mass, b));

  // v_rel = v_a + omega_a x r_a - v_b - omega_b x r_b, crossZ(w, r) = (-w r_y, w r_x).
  const D4 vrx = ((vax + (-wa) * ray) - vbx) - (-wb) * rby;
  const D4 vry = ((vay + wa * rax) - vby) - wb * rbx;
  const D4 v_n = vrx * nx + vry * ny;

  // HertzNormal::elastic and ::repulsive (the root of a negative overlap is a discarded NaN).
  const M4 touching = delta > zero;
  const D4 f_el = select(touching, splat(law.normal.k_n) * delta * lanes::sqrt(delta), zero);
  const D4 damped = f_el + splat(law.normal.gamma_n) * m_eff * (-v_n);
  const D4 repulsion = select(touching, lanes::maxOf(zero, damped), zero);
  D4 fx = repulsion * nx, fy = repulsion * ny;

  if constexpr (Tangential::enabled) {  // CundallStrack::force
    const Tangential& t = law.tangential;
    const D4 xi_x = ofContacts(&ContactState::xi_x), xi_y = ofContacts(&ContactState::xi_y);
    const D4 len = lanes::sqrt(xi_x * xi_x + xi_y * xi_y);
    const D4 along = xi_x * nx + xi_y * ny;
    D4 sx = xi_x - along * nx, sy = xi_y - along * ny;
    const D4 slen = lanes::sqrt(sx * sx + sy * sy);
    const M4 tilted = slen > zero;
    const D4 keep_length = len / slen;
    sx = select(tilted, sx * keep_length, sx);
    sy = select(tilted, sy * keep_length, sy);
    const D4 dt4 = splat(dt);
    const D4 vtx = vrx - v_n * nx, vty = vry - v_n * ny;
    sx = sx + vtx * dt4;
    sy = sy + vty * dt4;
    const D4 minus_k_t = splat(-t.k_t), damping = splat(t.gamma_t) * m_eff;
    D4 ftx = minus_k_t * sx - damping * vtx, fty = minus_k_t * sy - damping * vty;
    const D4 cap = splat(t.mu) * f_el;
    const D4 f2 = ftx * ftx + fty * fty;
    const M4 slips = f2 > cap * cap;
    if (lanes::any(slips)) {  // rare in a packing: its two roots and two divisions only then
      const D4 to_cap = cap / lanes::sqrt(f2);
      ftx = select(slips, ftx * to_cap, ftx);
      fty = select(slips, fty * to_cap, fty);
      const D4 s_len = lanes::sqrt(sx * sx + sy * sy);
      const D4 k_t = splat(t.k_t);
      const M4 stretched = slips & (s_len * k_t > cap);
      const D4 to_spring_cap = (cap / k_t) / s_len;
      sx = select(stretched, sx * to_spring_cap, sx);
      sy = select(stretched, sy * to_spring_cap, sy);
    }
    const M4 no_load = f_el <= zero;  // no friction and the spring forgotten
    sx = select(no_load, zero, sx);
    sy = select(no_load, zero, sy);
    fx = fx + select(no_load, zero, ftx);
    fy = fy + select(no_load, zero, fty);
    for (int k = 0; k < 4; ++k) {
      c[k].xi_x = sx[k];
      c[k].xi_y = sy[k];
    }
  }
  D4 tau_a = rax * fy - ray * fx;
  D4 tau_b = -(rbx * fy - rby * fx);

  if constexpr (kCohesion) {  // addCohesion with ConstantCohesion::attraction(-delta, v_n)
    const D4 gap = -delta;
    const D4 range = splat(cohesion.range), f_c = splat(cohesion.f_c);
    const D4 sweep = lanes::abs(v_n) * splat(cohesion.dt);
    const D4 swept = f_c * lanes::clamp(splat(0.5) + (range - gap) / sweep, zero, splat(1.0));
    const D4 unswept = select(gap <= range, f_c, zero);
    const D4 attraction = select(sweep > zero, swept, unswept);
    const D4 fcx = (-attraction) * nx, fcy = (-attraction) * ny;
    fx = fx + fcx;
    fy = fy + fcy;
    tau_a = tau_a + (rax * fcy - ray * fcx);
    tau_b = tau_b - (rbx * fcy - rby * fcx);
  }
  return ForceLanes{fx, fy, tau_a, tau_b};
}

// The same, the forces into out[0..3].
template <bool kCohesion, class Tangential, class Record, class ForceRecord>
void applyToFourContacts(const ContactLaw<Tangential>& law, const ConstantCohesion& cohesion, const ParticleStore& p,
                         double inv_dt, double dt, Record* c, ForceRecord* out) {
  const ForceLanes f = applyToFourContacts<kCohesion>(law, cohesion, p, inv_dt, dt, c);
  for (int k = 0; k < 4; ++k) {
    out[k].fx = f.fx[k];
    out[k].fy = f.fy[k];
    out[k].tau_a = f.tau_a[k];
    out[k].tau_b = f.tau_b[k];
  }
}

}  // namespace rods::laws
