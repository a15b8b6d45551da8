#include "particle_stress.hpp"

#include <cmath>

namespace rods::analysis {

std::vector<Tensor2> contactMoments(const Packing& p) {
  std::vector<Tensor2> m(p.rodCount(), Tensor2::Zero());
  for (int c = 0; c < p.contactCount(); ++c) {
    const Vec2 point = p.contactPoint(c), force = p.contactForce(c);
    if (p.a[c] >= 0) m[p.a[c]] -= (point - p.centre(p.a[c])) * force.transpose();
    if (p.b[c] >= 0) m[p.b[c]] += (point - p.centre(p.b[c])) * force.transpose();  // b feels -F
  }
  return m;
}

Principal principal(const Tensor2& t) {
  const double mean = 0.5 * (t(0, 0) + t(1, 1));
  const double half_diff = 0.5 * (t(0, 0) - t(1, 1));
  const double shear = 0.5 * (t(0, 1) + t(1, 0));
  const double radius = std::hypot(half_diff, shear);
  Principal pr;
  pr.major = mean + radius;
  pr.minor = mean - radius;
  // Mohr's circle: the major axis sits at half the angle of (half_diff, shear).
  pr.phi = wrapHalfTurn(0.5 * std::atan2(shear, half_diff));
  return pr;
}

ParticleStress particleStresses(const Packing& p) {
  const std::vector<Tensor2> m = contactMoments(p);
  const double unit = stressUnit(p);
  ParticleStress s;
  s.sigma.resize(m.size());
  s.principal.resize(m.size());
  s.contacts.assign(m.size(), 0);
  for (int c = 0; c < p.contactCount(); ++c) {
    if (p.a[c] >= 0) ++s.contacts[p.a[c]];
    if (p.b[c] >= 0) ++s.contacts[p.b[c]];
  }
  for (std::size_t i = 0; i < m.size(); ++i) {
    s.sigma[i] = m[i] / (p.area[i] * unit);
    s.principal[i] = principal(s.sigma[i]);
  }
  return s;
}

AngleHistogram principalDirectionDistribution(const ParticleStress& s, int bins) {
  std::vector<double> phis;
  phis.reserve(s.sigma.size());
  for (std::size_t i = 0; i < s.sigma.size(); ++i)
    if (s.contacts[i] > 0) phis.push_back(s.principal[i].phi);
  return angleHistogram(phis, bins);
}

}  // namespace rods::analysis
