#include "particles.hpp"

#include <stdexcept>

#include "array_slack.hpp"

namespace rods {

int ParticleStore::add(std::uint32_t particle_id, std::uint32_t shape_index, double m,
                       double inertia, bool fixed, const Vec2& pos, double angle, const Vec2& vel,
                       double omega, double dt) {
  if (fixed && first_mobile != size())
    throw std::logic_error("fixed particles must be added before mobile ones");
  id.push_back(particle_id);
  shape.push_back(shape_index);
  mass.push_back(m);
  inv_mass.push_back(fixed ? 0.0 : 1.0 / m);
  inv_inertia.push_back(fixed ? 0.0 : 1.0 / inertia);
  const double vx = fixed ? 0.0 : vel.x() * dt;
  const double vy = fixed ? 0.0 : vel.y() * dt;
  const double vw = fixed ? 0.0 : omega * dt;
  for (int k = 0; k < kGearOrder; ++k) {
    x[k].push_back(k == 0 ? pos.x() : (k == 1 ? vx : 0.0));
    y[k].push_back(k == 0 ? pos.y() : (k == 1 ? vy : 0.0));
    th[k].push_back(k == 0 ? angle : (k == 1 ? vw : 0.0));
  }
  if (fixed) ++first_mobile;
  resizeForces();
  return size() - 1;
}

void ParticleStore::resizeForces() {
  fx.resize(id.size(), 0.0);
  fy.resize(id.size(), 0.0);
  tau.resize(id.size(), 0.0);
  contact_count.resize(id.size(), 0);
}

void ParticleStore::keepSlackAfterArrays() {
  keepSlackAfter(id);
  keepSlackAfter(shape);
  keepSlackAfter(inv_mass);
  keepSlackAfter(inv_inertia);
  keepSlackAfter(mass);
  for (int k = 0; k < kGearOrder; ++k) {
    keepSlackAfter(x[k]);
    keepSlackAfter(y[k]);
    keepSlackAfter(th[k]);
  }
  keepSlackAfter(fx);
  keepSlackAfter(fy);
  keepSlackAfter(tau);
  keepSlackAfter(contact_count);
}

}  // namespace rods
