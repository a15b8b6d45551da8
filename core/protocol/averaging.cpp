#include "averaging.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "feature_key.hpp"

namespace rods {

namespace {

struct ContactSum {
  std::uint64_t key;
  double w_present = 0;  // sum of weights of the steps the contact existed
  double fx = 0, fy = 0, px = 0, py = 0;
};

// Adds one step's key-sorted contacts with weight wt into the key-sorted sums.
void accumulate(std::vector<ContactSum>& sums, const std::vector<Contact>& contacts, double wt,
                std::vector<ContactSum>& fresh) {
  fresh.clear();
  std::size_t i = 0;
  for (const Contact& c : contacts) {
    while (i < sums.size() && sums[i].key < c.key) ++i;
    ContactSum* s;
    if (i < sums.size() && sums[i].key == c.key) {
      s = &sums[i];
    } else {
      fresh.push_back({c.key});
      s = &fresh.back();
    }
    s->w_present += wt;
    s->fx += wt * c.fx;
    s->fy += wt * c.fy;
    s->px += wt * c.px;
    s->py += wt * c.py;
  }
  if (fresh.empty()) return;
  const std::size_t old = sums.size();
  sums.insert(sums.end(), fresh.begin(), fresh.end());
  std::inplace_merge(sums.begin(), sums.begin() + static_cast<std::ptrdiff_t>(old), sums.end(),
                     [](const ContactSum& a, const ContactSum& b) { return a.key < b.key; });
}

// Median and 90th percentile over rods of |sum of contact forces + weight| / (m g), from
// (key, force on the key's a) triples.
struct Residual {
  double median = 0, p90 = 0;
};
template <class Contacts, class ForceOf>
Residual forceResidual(const World& w, const std::vector<int>& rod_of_id, const std::vector<double>& mass,
                       const Contacts& contacts, ForceOf force_of) {
  const std::size_t n = mass.size();
  std::vector<double> rx(n), ry(n);
  for (std::size_t r = 0; r < n; ++r) {
    rx[r] = mass[r] * w.params.gravity.x();
    ry[r] = mass[r] * w.params.gravity.y();
  }
  for (const auto& c : contacts) {
    const Vec2 f = force_of(c);
    const int a = rod_of_id[FeatureKey::idA(c.key)], b = rod_of_id[FeatureKey::idB(c.key)];
    if (a >= 0) rx[a] += f.x(), ry[a] += f.y();
    if (b >= 0) rx[b] -= f.x(), ry[b] -= f.y();
  }
  std::vector<double> res(n);
  const double g = w.params.gravity.norm() > 0 ? w.params.gravity.norm() : 1.0;
  for (std::size_t r = 0; r < n; ++r) res[r] = std::hypot(rx[r], ry[r]) / (mass[r] * g);
  Residual out;
  if (n == 0) return out;
  std::sort(res.begin(), res.end());
  out.median = res[n / 2];
  out.p90 = res[std::min(n - 1, std::size_t(0.9 * double(n)))];
  return out;
}

// Median over rods of the distance between the packing's centres and `start` (same rod order).
double medianDisplacement(const analysis::Packing& p, const std::vector<Vec2>& start) {
  std::vector<double> moved(start.size());
  for (std::size_t r = 0; r < start.size(); ++r) moved[r] = (Vec2(p.x[r], p.y[r]) - start[r]).norm();
  if (moved.empty()) return 0.0;
  std::nth_element(moved.begin(), moved.begin() + moved.size() / 2, moved.end());
  return moved[moved.size() / 2];
}

}  // namespace

analysis::Packing averagedPacking(World& w, ContactList& contacts, double seconds,
                                  const AveragingStepper& make_stepper, const AveragingStopCheck& stop_check,
                                  AveragingReport& report) {
  if (!(seconds > 0.0)) throw std::invalid_argument("averaging window must be positive seconds");
  const double dt = w.params.dt;
  const auto steps = static_cast<std::uint64_t>(std::llround(seconds / dt));
  if (steps < 2) throw std::invalid_argument("averaging window is shorter than two time steps");
  ParticleStore& p = w.particles;
  const int m0 = p.first_mobile, n = p.mobileCount();
  // Rod r is particle m0 + r (particles are only ever appended, so indices do not move).
  std::vector<Vec2> start(n);
  std::vector<int> rod_of_id(p.size(), -1);
  std::vector<double> mass(n);
  for (int r = 0; r < n; ++r) {
    start[r] = p.position(m0 + r);
    rod_of_id[m0 + r] = r;
    mass[r] = p.mass[m0 + r];
  }
  // The instantaneous network the run ended with, for comparison.
  const Residual at_start = forceResidual(w, rod_of_id, mass, contacts,
                                          [](const Contact& c) { return Vec2(c.fx, c.fy); });

  const std::unique_ptr<LoopStepper> stepper = make_stepper(w, std::move(contacts));
  report = AveragingReport{};
  report.seconds = report.total_seconds = double(steps) * dt;
  report.steps = steps;
  report.ke_start = n > 0 ? w.kineticEnergy() / n : 0;
  report.residual_start_median = at_start.median;

  std::vector<double> sx(n, 0.0), sy(n, 0.0), sth(n, 0.0);
  std::vector<ContactSum> sums, fresh;
  double w_total = 0;
  for (std::uint64_t k = 0; k < steps; ++k) {
    if ((k & 255) == 0 && stop_check) stop_check(k, steps);
    stepper->step();
    // Hann weights: the average of a slow oscillation over the window falls as 1/(f T)^2.
    const double s = std::sin(std::numbers::pi * (double(k) + 0.5) / double(steps));
    const double wt = s * s;
    w_total += wt;
    for (int r = 0; r < n; ++r) {
      const int i = m0 + r;
      sx[r] += wt * p.x[0][i];
      sy[r] += wt * p.y[0][i];
      sth[r] += wt * p.th[0][i];
    }
    accumulate(sums, stepper->contacts(), wt, fresh);
  }
  contacts = stepper->contacts();
  report.ke_end = n > 0 ? w.kineticEnergy() / n : 0;

  analysis::Packing out;
  out.density = w.params.density;
  out.gravity = w.params.gravity.norm();
  out.x.resize(n);
  out.y.resize(n);
  out.theta.resize(n);
  out.aspect_ratio.resize(n);
  out.area.resize(n);
  for (int r = 0; r < n; ++r) {
    const int i = m0 + r;
    out.x[r] = sx[r] / w_total;
    out.y[r] = sy[r] / w_total;
    out.theta[r] = sth[r] / w_total;
    out.aspect_ratio[r] = w.shapes[p.shape[i]].aspectRatio();
    out.area[r] = analysis::rodArea(out.aspect_ratio[r]);
  }
  for (const ContactSum& c : sums) {
    if (c.fx == 0.0 && c.fy == 0.0) continue;  // detected beyond d_c all along: no force
    int a = rod_of_id[FeatureKey::idA(c.key)], b = rod_of_id[FeatureKey::idB(c.key)];
    double fx = c.fx / w_total, fy = c.fy / w_total;  // force on the key's a
    if (a < 0 && b < 0) continue;
    if (a < 0) {  // keep a a rod: the wall is b, the force on the rod is minus
      std::swap(a, b);
      fx = -fx;
      fy = -fy;
    }
    out.a.push_back(a);
    out.b.push_back(b);
    out.px.push_back(c.px / c.w_present);
    out.py.push_back(c.py / c.w_present);
    out.fx.push_back(fx);
    out.fy.push_back(fy);
  }
  report.contacts = out.contactCount();
  report.displacement_median = medianDisplacement(out, start);
  const Residual averaged = forceResidual(w, rod_of_id, mass, sums, [w_total](const ContactSum& c) {
    return Vec2(c.fx / w_total, c.fy / w_total);
  });
  report.residual_median = averaged.median;
  report.residual_p90 = averaged.p90;
  return out;
}

analysis::Packing balancedAveragedPacking(World& w, ContactList& contacts, double first_seconds, double max_window,
                                          double tolerance, const AveragingStepper& make_stepper,
                                          const AveragingStopCheck& stop_check,
                                          AveragingReport& report, const WindowDone& on_window) {
  const ParticleStore& ps = w.particles;
  std::vector<Vec2> start;
  for (int i = ps.first_mobile; i < ps.size(); ++i) start.push_back(ps.position(i));
  double total = 0, start_residual = 0, start_ke = 0;
  double window = first_seconds;
  for (int k = 1;; ++k, window *= 2) {
    analysis::Packing p = averagedPacking(w, contacts, window, make_stepper, stop_check, report);
    total += report.seconds;
    if (on_window) on_window(k, report);
    if (k == 1) {
      start_residual = report.residual_start_median;
      start_ke = report.ke_start;
    }
    if (report.residual_median <= tolerance || 2 * window > max_window * (1 + 1e-9)) {
      report.windows = k;
      report.total_seconds = total;
      report.residual_start_median = start_residual;  // of the state the averaging started from
      report.ke_start = start_ke;
      report.displacement_median = medianDisplacement(p, start);  // from the first window's start
      return p;
    }
  }
}

}  // namespace rods
