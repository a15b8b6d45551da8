#include "deposition_guards.hpp"

#include <cmath>
#include <cstdio>

namespace rods {

double mechanicalEnergy(const World& w, int i) {
  const ParticleStore& p = w.particles;
  return p.kineticEnergy(i, w.params.dt) - p.mass[i] * w.params.gravity.dot(p.position(i));
}

std::string energyProblem(const World& w, const RunProgress& pr, const StepStats& st) {
  const ParticleStore& p = w.particles;
  double e = 0, worst = -1;
  int worst_i = -1;
  for (int i = p.first_mobile; i < p.size(); ++i) {
    const double k = p.kineticEnergy(i, w.params.dt);
    e += k - p.mass[i] * w.params.gravity.dot(p.position(i));
    if (!(k <= worst)) {
      worst = k;
      worst_i = i;
    }
  }
  const double slack = double(st.contacts) * w.params.cohesion_force * (w.params.cohesion_range + st.max_overlap);
  const double allowed = pr.energy_in + slack + 1e-3 * std::abs(pr.energy_in);
  if (std::isfinite(e) && e <= allowed) return {};
  char s[360];
  std::snprintf(s, sizeof s,
                "%s: KE + PE = %.6g exceeds the energy put in, %.6g (+ cohesive work <= %.3g); the fastest "
                "particle is id %u at (%.4g, %.4g) with KE %.4g",
                std::isfinite(e) ? "energy rose without input" : "non-finite energy", e, pr.energy_in, slack,
                worst_i >= 0 ? p.id[worst_i] : 0u, worst_i >= 0 ? p.x[0][worst_i] : 0.0,
                worst_i >= 0 ? p.y[0][worst_i] : 0.0, worst);
  return s;
}

std::string deepestContact(const World& w, const LoopStepper& stepper, double limit) {
  const Contact* deepest = nullptr;
  for (const Contact& c : stepper.contacts())
    if (!deepest || c.delta > deepest->delta) deepest = &c;
  char s[320];
  if (!deepest) {
    std::snprintf(s, sizeof s, "overlap %.4g w above stop.max_overlap = %g", stepper.lastStats().max_overlap, limit);
    return s;
  }
  const ParticleStore& p = w.particles;
  const double dt = w.params.dt;
  std::snprintf(s, sizeof s,
                "overlap %.4g w above stop.max_overlap = %g between particle ids %u and %u at (%.4g, %.4g); "
                "their speeds %.4g and %.4g w/s",
                deepest->delta, limit, p.id[deepest->a], p.id[deepest->b], deepest->px, deepest->py,
                p.velocity(deepest->a, dt).norm(), p.velocity(deepest->b, dt).norm());
  return s;
}

}  // namespace rods
