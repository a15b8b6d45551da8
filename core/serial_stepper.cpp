#include "serial_stepper.hpp"

#include <algorithm>
#include <stdexcept>
#include <utility>

namespace rods {

using laws::CundallStrack;
using laws::NoFriction;

SerialStepper::SerialStepper(World& world, StepperOptions options, ContactList history)
    : w_(world), contacts_(std::move(history)) {
  const ModelParams& p = w_.params;
  if (!(p.dt > 0.0)) throw std::invalid_argument("dt must be > 0");
  cell_size_ = broadphaseCellSize(w_, options.cell_size);
  particlesChanged();
}

void SerialStepper::particlesChanged() {
  geometry_.layout(w_);
  laid_out_for_ = w_.particles.size();
}

template <class Integrator, class Law, bool kCohesion>
void SerialStepper::stepWith(const Integrator& integrator, const Law& law) {
  World& w = w_;
  ParticleStore& p = w.particles;
  if (laid_out_for_ != p.size()) particlesChanged();
  const int m0 = p.first_mobile, n = p.size();
  const double range = w.params.detectionRange();

  predictRange<Integrator>(p.x, m0, n);
  predictRange<Integrator>(p.y, m0, n);
  predictRange<Integrator>(p.th, m0, n);

  boxes_.resize(n);
  for (int i = 0; i < n; ++i) boxes_[i] = computeGeometryOf(w, geometry_, range, i);
  broadphase_.findPairs(boxes_, p.id.data(), m0, cell_size_, pairs_);

  next_contacts_.clear();
  NarrowphaseStats np;
  narrowphase(w, geometry_, pairs_.data(), 0, pairs_.size(), range, next_contacts_, np);
  if constexpr (Law::kFriction) carrySprings(contacts_, next_contacts_.data(), next_contacts_.size());
  evaluateForces(w, law, next_contacts_.data(), 0, next_contacts_.size());
  if constexpr (kCohesion) applyCohesion(w, next_contacts_.data(), 0, next_contacts_.size());
  gatherForces(p, next_contacts_.data(), next_contacts_.size());

  const double dt = w.params.dt;
  correctRange(integrator, p.x, p.fx.data(), p.inv_mass.data(), w.params.gravity.x(), dt, m0, n);
  correctRange(integrator, p.y, p.fy.data(), p.inv_mass.data(), w.params.gravity.y(), dt, m0, n);
  correctRange(integrator, p.th, p.tau.data(), p.inv_inertia.data(), 0.0, dt, m0, n);

  contacts_.swap(next_contacts_);
  ++w.step;
  w.time = static_cast<double>(w.step) * dt;
  stats_ = StepStats{pairs_.size(), np.contacts, np.core_crossings, np.max_overlap};
}

template <class Integrator>
void SerialStepper::stepWithIntegrator(const Integrator& integrator) {
  const ModelParams& p = w_.params;
  // One switch per step, outside every per-contact loop.
  const bool f = p.hasFriction(), c = p.hasCohesion();
  if (f && c) stepWith<Integrator, laws::ContactLaw<CundallStrack>, true>(integrator, laws::makeLaw<CundallStrack>(p));
  else if (f) stepWith<Integrator, laws::ContactLaw<CundallStrack>, false>(integrator, laws::makeLaw<CundallStrack>(p));
  else if (c) stepWith<Integrator, laws::ContactLaw<NoFriction>, true>(integrator, laws::makeLaw<NoFriction>(p));
  else stepWith<Integrator, laws::ContactLaw<NoFriction>, false>(integrator, laws::makeLaw<NoFriction>(p));
}

void SerialStepper::step() {
  if (w_.integrator == IntegratorKind::Gear5) {
    Gear5 gear{};
    gear.coef.c[0] = w_.gear_c0;
    stepWithIntegrator(gear);
  } else {
    stepWithIntegrator(VelocityVerlet{});
  }
}

}  // namespace rods
