// rods_accuracy: accuracy versus run time of the integrators (issue 7, docs/accuracy.md).
//
// Three integrators (Gear-5 with c0 = 3/16, Gear-5 with c0 = 3/20, velocity Verlet) over a ladder
// of time steps 5e-6 * 2^k, on three problems:
//   a  head-on Hertz impact of a vertical d = 5 rod on the floor (undamped and damped): contact
//      time, maximum overlap, restitution against the analytic values (undamped) or a fine run
//      (damped); plus a fine scan of large steps to locate where each integrator breaks down;
//   b  a tilted d = 5 rod landing on the floor and rocking to rest (gravity,
//      friction, damping): position and angle at fixed times and the time to rest, against a run
//      at the smallest step / 16;
//   c  a small cohesive deposition (Feeder + SerialStepper): positions at fixed times and the
//      ensemble quantities (bulk area fraction, mean height, coordination) against runs at the
//      smallest step / 16, over several seeds.
// Writes OUT/accuracy_<problem>.csv. Wall time with std::chrono::steady_clock (serial stepper).
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <limits>
#include <numbers>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

#include "feeder.hpp"
#include "serial_stepper.hpp"
#include "shape.hpp"
#include "world.hpp"

using namespace rods;

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kPaperDt = 5e-6;

struct Method {
  const char* name;
  IntegratorKind kind;
  double c0;
};
const Method kMethods[] = {{"gear16", IntegratorKind::Gear5, 3.0 / 16.0},
                           {"gear20", IntegratorKind::Gear5, 3.0 / 20.0},
                           {"verlet", IntegratorKind::Verlet, 3.0 / 16.0}};

void apply(World& w, const Method& m) {
  w.integrator = m.kind;
  w.gear_c0 = m.c0;
}

double now() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

double median(std::vector<double> v) {
  if (v.empty()) return kNaN;
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

// Runs f (which returns the simulated time it covered) until `min_wall` seconds have passed or
// `max_reps` runs, at least once; returns the median wall seconds per simulated second.
double timed(const std::function<double()>& f, double min_wall, int max_reps) {
  std::vector<double> rates;
  const double start = now();
  do {
    const double t0 = now();
    const double sim = f();
    rates.push_back((now() - t0) / sim);
  } while (static_cast<int>(rates.size()) < max_reps && now() - start < min_wall);
  return median(rates);
}

// dt ladder 5e-6 * 2^k for k = hi down to lo (all powers of two times the paper's step, so that
// fixed output times and feed times fall on every grid).
std::vector<double> ladder(int hi, int lo) {
  std::vector<double> v;
  for (int k = hi; k >= lo; --k) v.push_back(std::ldexp(kPaperDt, k));
  return v;
}

std::FILE* openCsv(const std::string& dir, const std::string& name, const std::string& header) {
  const std::string path = dir + "/" + name;
  std::FILE* f = std::fopen(path.c_str(), "w");
  if (!f) throw std::runtime_error("cannot write " + path);
  std::fprintf(f, "%s\n", header.c_str());
  std::printf("writing %s\n", path.c_str());
  return f;
}

double rel(double x, double ref) { return std::isfinite(x) ? std::abs(x - ref) / std::abs(ref) : kNaN; }

// ------------------------------------------------------------------------------------------------
// (a) Head-on impact of a vertical d = 5 rod, tip first, on the floor: one feature contact, no
// torque, no gravity, m_eff = m.
namespace impact {

constexpr double kD = 5.0;
constexpr double kHalf = 0.5 * (kD - 1.0);  // core half-length

struct Result {
  bool ok = false;
  double t_c = kNaN, delta_max = kNaN, e = kNaN;
  double sim_time = 0;
};

// The exact Hertz constant: t_c = 2 I delta_max / v, I = int_0^1 (1 - x^{5/2})^{-1/2} dx
// = (2/5) B(2/5, 1/2). model.md quotes 2.94328.
double hertzConstant() {
  return 2.0 * 0.4 * std::tgamma(0.4) * std::tgamma(0.5) / std::tgamma(0.9);
}

double rodMass(double rho) { return rho * areaMoments(makeRod(kD)).area; }

Result run(const Method& m, double dt, double v, double gamma_n, double phase = 0.0) {
  World w;
  w.params.gravity = Vec2(0, 0);
  w.params.mu = 0;
  w.params.gamma_t = 0;
  w.params.gamma_n = gamma_n;
  w.params.cohesion_force = 0;
  w.params.dt = dt;
  apply(w, m);
  w.addWall(Vec2(-20, -0.5), Vec2(20, -0.5));  // top face at y = 0
  const std::uint32_t rod = w.addShape(makeRod(kD));
  // The fraction of a step by which the onset falls between grid points is set by `phase`.
  const double gap = 1e-3 + phase * v * dt;
  const std::uint32_t id = w.addParticle(rod, Vec2(0, 0.5 + kHalf + gap), std::numbers::pi / 2, Vec2(0, -v));
  const int i = static_cast<int>(id);  // ids are indices
  SerialStepper st(w);
  const auto overlap = [&] { return 0.5 + kHalf - w.particles.y[0][i]; };
  const auto vel = [&] { return w.particles.y[1][i] / dt; };  // dy/dt
  Result r;
  // Before contact: the last free sample; the onset is extrapolated from it along its velocity.
  double t_prev = 0, d_prev = overlap(), v_prev = vel();
  double t_start = kNaN, t_end = kNaN;
  std::vector<double> ds;  // overlaps during contact, for the peak
  const long max_steps = static_cast<long>(std::ceil(0.05 / dt));
  long s = 0;
  for (; s < max_steps; ++s) {
    st.step();
    const double d = overlap(), vy = vel();
    if (!std::isfinite(d)) return r;
    if (std::isnan(t_start)) {
      if (d > 0) {
        t_start = t_prev + (-d_prev) / (-v_prev);
        ds.push_back(d_prev);
        ds.push_back(d);
      } else {
        t_prev = w.time, d_prev = d, v_prev = vy;
      }
    } else {
      ds.push_back(d);
      if (d <= 0) {
        // Free flight again (upward, vy > 0): extrapolate back to delta = 0.
        t_end = vy > 0 ? w.time + d / vy : kNaN;
        break;
      }
    }
  }
  if (std::isnan(t_end)) return r;
  // Let the corrector flush its higher derivatives in free flight, then read the velocity.
  for (int k = 0; k < 200; ++k) st.step();
  r.e = vel() / v;
  r.t_c = t_end - t_start;
  // Peak: parabola through the largest sample and its neighbours.
  const auto k = static_cast<std::size_t>(std::max_element(ds.begin(), ds.end()) - ds.begin());
  if (k > 0 && k + 1 < ds.size()) {
    const double a = ds[k - 1], b = ds[k], c = ds[k + 1];
    const double den = a - 2 * b + c;
    r.delta_max = den < 0 ? b - 0.125 * (c - a) * (c - a) / den : b;
  } else {
    r.delta_max = ds[k];
  }
  r.ok = std::isfinite(r.e) && std::isfinite(r.t_c);
  r.sim_time = w.time;
  return r;
}


// Linear stability of a resting Hertz contact: the rod stands tip-down on the floor under a body
// force F0 = k_N delta0^{3/2} that holds it at delta0 = the impact's delta_max (so the tangent
// stiffness is the impact's peak k_eff), is kicked by 1e-3 delta0 and run for 400 periods
// (rotation frozen: one degree of freedom).
// Returns the growth of the oscillation amplitude (NaN: blew up).
double restingGrowth(const Method& m, double dt, double delta0, double gamma_n) {
  World w;
  const double mass = rodMass(w.params.density);
  const double f0 = w.params.k_n * std::pow(delta0, 1.5);
  w.params.gravity = Vec2(0, -f0 / mass);
  w.params.mu = 0;
  w.params.gamma_t = 0;
  w.params.gamma_n = gamma_n;
  w.params.dt = dt;
  apply(w, m);
  w.addWall(Vec2(-20, -0.5), Vec2(20, -0.5));
  const std::uint32_t rod = w.addShape(makeRod(kD));
  const double amp0 = 1e-3 * delta0;  // initial displacement
  const std::uint32_t id = w.addParticle(rod, Vec2(0, 0.5 + kHalf - delta0 + amp0), std::numbers::pi / 2);
  const int i = static_cast<int>(id);  // ids are indices
  w.particles.inv_inertia[i] = 0.0;  // a standing rod falls over under this load: keep it upright
  SerialStepper st(w);
  const double k_eff = 1.5 * w.params.k_n * std::sqrt(delta0);
  const double period = 2 * std::numbers::pi * std::sqrt(mass / k_eff);
  const long steps = std::max<long>(4000, std::lround(400 * period / dt));
  // Growth: amplitude over the last two periods over that of the first two (a stable scheme's
  // numerical amplitude differs from amp0 by O((omega dt)^2) but does not grow).
  const long window = std::max<long>(20, std::lround(2 * period / dt));
  double first = 0, last = 0;
  for (long s = 0; s < steps; ++s) {
    st.step();
    const double dev = std::abs(0.5 + kHalf - delta0 - w.particles.y[0][i]);
    if (!std::isfinite(dev) || dev > 0.5) return kNaN;
    if (s < window) first = std::max(first, dev);
    if (s >= steps - window) last = std::max(last, dev);
  }
  return last / first;
}

void study(const std::string& out, bool quick) {
  const double rho = ModelParams{}.density, k_n = ModelParams{}.k_n;
  const double g = 10.0, drop = 2.0 * kD;  // a drop of two rod lengths, as in the deposition feed
  const double v = std::sqrt(2 * g * drop);
  const double m = rodMass(rho);
  const double dmax = std::pow(5.0 * m * v * v / (4.0 * k_n), 0.4);
  const double C = hertzConstant();
  const double tc = C * dmax / v;
  const double k_eff = 1.5 * k_n * std::sqrt(dmax);  // tangent stiffness at the peak
  const double t_osc = std::sqrt(m / k_eff);
  const double gamma_paper = ModelParams{}.gamma_n;
  std::printf("(a) rod d = %g on the floor, v = %.6g (drop %g), m = %.6g, delta_max = %.6g, t_c = %.6g "
              "(constant %.8f vs 2.94328), sqrt(m/k_eff) = %.6g\n",
              kD, v, drop, m, dmax, tc, C, t_osc);

  // Stability of a resting contact with the impact's peak stiffness, dt in units of
  // sqrt(m / k_eff), by 2^(1/16); and the single impact at the same steps (where its error
  // explodes).
  {
    std::FILE* f = openCsv(out, "accuracy_a_scan.csv",
                           "integrator,dt,dt_over_sqrt_m_keff,dt_over_tc,resting_growth_undamped,resting_growth_damped,"
                           "impact_ok,impact_err_tc,impact_err_dmax,impact_err_e");
    const int n = quick ? 24 : 96;
    for (const Method& meth : kMethods) {
      double crit = kNaN;
      for (int k = 0; k < n; ++k) {
        const double x = 4.0 * std::pow(2.0, -k / 16.0);  // dt / sqrt(m/k_eff) from 4 down
        const double dt = x * t_osc;
        const double gu = restingGrowth(meth, dt, dmax, 0.0);
        const double gd = restingGrowth(meth, dt, dmax, gamma_paper);
        const Result r = run(meth, dt, v, 0.0);
        if (std::isnan(crit) && std::isfinite(gu) && gu < 2.0) crit = dt;
        std::fprintf(f, "%s,%.6e,%.6e,%.6e,%.6e,%.6e,%d,%.6e,%.6e,%.6e\n", meth.name, dt, x, dt / tc, gu, gd, r.ok,
                     rel(r.t_c, tc), rel(r.delta_max, dmax), rel(r.e, 1.0));
      }
      std::printf("    %s: largest stable dt of the resting contact (scanning down) %.4g = %.3f sqrt(m/k_eff) = "
                  "%.3f t_c\n", meth.name, crit, crit / t_osc, crit / tc);
    }
    std::fclose(f);
  }

  const std::vector<double> dts = quick ? ladder(6, 0) : ladder(6, -4);
  std::FILE* f = openCsv(out, "accuracy_a.csv",
                         "case,integrator,dt,steps_per_contact,t_c,delta_max,e,ref_t_c,ref_delta_max,ref_e,"
                         "err_tc,err_dmax,err_e,ok,wall_seconds_per_sim_second");
  for (const bool damped : {false, true}) {
    const double gamma = damped ? gamma_paper : 0.0;
    double ref_tc = tc, ref_dm = dmax, ref_e = 1.0;
    if (damped) {
      // Reference: the finest step / 16 with Gear 3/16; the other two and a Richardson estimate
      // are printed to show it is converged.
      const double dt_ref = dts.back() / 16;
      const Result r = run(kMethods[0], dt_ref, v, gamma);
      ref_tc = r.t_c, ref_dm = r.delta_max, ref_e = r.e;
      std::printf("(a) damped (gamma_N = %g, beta = gamma delta_max / v = %.4g): reference at dt = %.4g: "
                  "t_c = %.10g, delta_max = %.10g, e = %.10g\n",
                  gamma, gamma * dmax / v, dt_ref, ref_tc, ref_dm, ref_e);
      for (const Method& meth : {kMethods[1], kMethods[2]}) {
        const Result q = run(meth, dt_ref, v, gamma);
        const Result q2 = run(meth, 2 * dt_ref, v, gamma);
        std::printf("    %s at dt_ref: e = %.10g (diff %.2e); Richardson(2nd order) e = %.10g\n", meth.name, q.e,
                    q.e - ref_e, q.e + (q.e - q2.e) / 3.0);
      }
    }
    for (const Method& meth : kMethods)
      for (const double dt : dts) {
        // Mean of |error| over `phases` onset phases (the onset falls anywhere between two steps),
        // the reported values from phase 0.
        const int phases = quick ? 2 : 8;
        double e_tc = 0, e_dm = 0, e_e = 0;
        bool ok = true;
        Result r0;
        for (int j = 0; j < phases; ++j) {
          const Result r = run(meth, dt, v, gamma, double(j) / phases);
          if (j == 0) r0 = r;
          ok = ok && r.ok;
          e_tc += rel(r.t_c, ref_tc) / phases, e_dm += rel(r.delta_max, ref_dm) / phases, e_e += rel(r.e, ref_e) / phases;
        }
        const double wall = timed([&] {
          const Result r = run(meth, dt, v, gamma);
          return std::max(r.sim_time, dt);
        }, quick ? 0.02 : 0.2, quick ? 3 : 15);
        std::fprintf(f, "%s,%s,%.6e,%.4f,%.12e,%.12e,%.12e,%.12e,%.12e,%.12e,%.6e,%.6e,%.6e,%d,%.6e\n",
                     damped ? "damped" : "undamped", meth.name, dt, tc / dt, r0.t_c, r0.delta_max, r0.e, ref_tc,
                     ref_dm, ref_e, e_tc, e_dm, e_e, ok, wall);
        std::fflush(f);
      }
  }
  std::fclose(f);
}

}  // namespace impact

// ------------------------------------------------------------------------------------------------
// (b) A tilted d = 5 rod lands on the floor and rocks to rest.
namespace rocking {

constexpr double kD = 5.0;
const double kTimes[] = {0.04, 0.16, 0.64, 1.28};  // sample times (on every dt grid)
constexpr int kNt = 4;
constexpr double kEnd = 2.56;

struct Result {
  bool ok = false;
  double x[kNt], y[kNt], th[kNt];
  double t_rest = kNaN;
  double sim_time = 0;
};

Result run(const Method& m, double dt) {
  World w;
  w.params.dt = dt;  // gravity, friction, damping: the defaults
  apply(w, m);
  w.addWall(Vec2(-100, -0.5), Vec2(100, -0.5));
  const std::uint32_t rod = w.addShape(makeRod(kD));
  // Tilted by 0.2 rad, lowest tip 1e-3 above the floor, falling at the speed of a 0.5 w drop:
  // it lands on one end, rocks onto the other and settles (faster, steeper impacts tumble it
  // chaotically; see docs/accuracy.md).
  const double tilt = 0.2, half = 0.5 * (kD - 1);
  const double v = std::sqrt(2 * 10.0 * 0.5);
  const std::uint32_t id = w.addParticle(rod, Vec2(0, 0.5 + 1e-3 + half * std::sin(tilt)), tilt, Vec2(0, -v), 0.0);
  const int i = static_cast<int>(id);  // ids are indices
  SerialStepper st(w);
  Result r;
  const double ke0 = w.kineticEnergy();
  const double ke_rest = 1e-8 * ke0;
  double t_last_moving = 0;
  int next = 0;
  const long steps = std::lround(kEnd / dt);
  for (long s = 1; s <= steps; ++s) {
    st.step();
    const double ke = w.kineticEnergy();
    if (!std::isfinite(ke) || ke > 10 * ke0) return r;
    if (ke >= ke_rest) t_last_moving = w.time;
    if (next < kNt && s == std::lround(kTimes[next] / dt)) {
      r.x[next] = w.particles.x[0][i];
      r.y[next] = w.particles.y[0][i];
      r.th[next] = w.particles.th[0][i];
      ++next;
    }
  }
  r.t_rest = t_last_moving < kEnd - 0.1 ? t_last_moving : kNaN;
  r.ok = true;
  r.sim_time = w.time;
  return r;
}

void study(const std::string& out, bool quick) {
  const std::vector<double> dts = quick ? ladder(6, 1) : ladder(6, -2);
  const double dt_ref = dts.back() / 16;
  std::printf("(b) rocking rod: reference at dt = %.4g (%ld steps)\n", dt_ref, std::lround(kEnd / dt_ref));
  const Result ref = run(kMethods[0], dt_ref);
  std::printf("    reference t_rest = %.6g, angle at t = %.2f..: %.6f %.6f %.6f %.6f\n", ref.t_rest, kTimes[0],
              ref.th[0], ref.th[1], ref.th[2], ref.th[3]);
  std::string header = "integrator,dt,ok";
  for (int k = 0; k < kNt; ++k) {
    char b[160];
    std::snprintf(b, sizeof b, ",x_%g,y_%g,theta_%g,err_pos_%g,err_theta_%g", kTimes[k], kTimes[k], kTimes[k],
                  kTimes[k], kTimes[k]);
    header += b;
  }
  header += ",err_pos_max,err_theta_max,t_rest,ref_t_rest,err_t_rest,wall_seconds_per_sim_second";
  std::FILE* f = openCsv(out, "accuracy_b.csv", header);
  for (const Method& meth : kMethods)
    for (const double dt : dts) {
      Result r;
      const double wall = timed([&] {
        r = run(meth, dt);
        return kEnd;
      }, quick ? 0.05 : 0.5, quick ? 1 : 5);
      std::fprintf(f, "%s,%.6e,%d", meth.name, dt, r.ok);
      double ep = 0, et = 0;
      for (int k = 0; k < kNt; ++k) {
        const double e_pos = r.ok ? std::hypot(r.x[k] - ref.x[k], r.y[k] - ref.y[k]) : kNaN;
        const double e_th = r.ok ? std::abs(r.th[k] - ref.th[k]) : kNaN;
        ep = std::max(ep, e_pos), et = std::max(et, e_th);
        std::fprintf(f, ",%.12e,%.12e,%.12e,%.6e,%.6e", r.ok ? r.x[k] : kNaN, r.ok ? r.y[k] : kNaN,
                     r.ok ? r.th[k] : kNaN, e_pos, e_th);
      }
      if (!r.ok) ep = et = kNaN;
      std::fprintf(f, ",%.6e,%.6e,%.10e,%.10e,%.6e,%.6e\n", ep, et, r.t_rest, ref.t_rest,
                   std::abs(r.t_rest - ref.t_rest), wall);
      std::fflush(f);
    }
  std::fclose(f);
}

}  // namespace rocking

// ------------------------------------------------------------------------------------------------
// (c) A small cohesive deposition: Feeder (fixed insertion line) + SerialStepper.
namespace pile {

struct Spec {
  int count = 150;
  double d = 2.0;
  double bo = 1e3;
  double width = 40.0;        // 20 d, the paper's box
  double rate = 250.0;        // rods per second: the feed interval 4e-3 lies on every dt grid
  double insert = 8.0;        // centre height of the insertion line (+ up to one rod length)
  double end = 1.6;           // simulated seconds
};
const double kTimes[] = {0.1, 0.2, 0.4, 0.8};  // position-error sample times (on every grid)
constexpr int kNt = 4;

struct Result {
  bool ok = false;
  std::vector<double> x[kNt], y[kNt];  // by particle id (walls included, ignored)
  double phi = kNaN, height = kNaN, coordination = kNaN, ke = kNaN, t_rest = kNaN, max_overlap = 0;
  int inserted = 0;
  double sim_time = 0;
};

// Bulk area fraction by rod centres (the deposit summary's measure before rods 0.7.0): rods whose centre lies
// between 0.2 and 0.8 of the highest centre and more than one rod length from the side walls.
double bulkAreaFraction(const World& w, double box_width, double d) {
  const ParticleStore& p = w.particles;
  double top = 0;
  for (int i = p.first_mobile; i < p.size(); ++i) top = std::max(top, p.y[0][i]);
  if (top <= 0) return 0;
  const double lmax = std::min(d, 0.25 * box_width);
  const double y0 = 0.2 * top, y1 = 0.8 * top, x0 = lmax, x1 = box_width - lmax;
  double area = 0;
  for (int i = p.first_mobile; i < p.size(); ++i)
    if (p.y[0][i] >= y0 && p.y[0][i] < y1 && p.x[0][i] >= x0 && p.x[0][i] < x1) area += w.area(i);
  return area / ((y1 - y0) * (x1 - x0));
}

Result run(const Method& m, double dt, const Spec& sp, std::uint64_t seed) {
  World w;
  w.params.dt = dt;
  apply(w, m);
  const double box_h = sp.insert + 3 * sp.d + 10;
  addBox(w, sp.width, box_h);
  const std::uint32_t rod = w.addShape(makeRod(sp.d));
  w.params.cohesion_force = sp.bo * w.params.density * areaMoments(makeRod(sp.d)).area * w.params.gravity.norm();
  FeedSpec fs;
  fs.count = sp.count;
  fs.aspect_ratio = sp.d;
  fs.box_width = sp.width;
  fs.box_height = box_h;
  fs.mode = FeedMode::FixedHeight;
  fs.insert_height = sp.insert;
  fs.rate = sp.rate;
  fs.seed = seed;
  Feeder feeder(fs, rod);
  feeder.feed(w, 0.5 * dt);
  SerialStepper st(w);
  Result r;
  const long steps = std::lround(sp.end / dt);
  int next = 0;
  const double ke_scale = w.params.density * areaMoments(makeRod(sp.d)).area * 10.0 * sp.d;  // m g d
  double t_last_moving = 0;
  for (long s = 1; s <= steps; ++s) {
    // Insert at the step on which a rod is due (the feed times lie on every grid).
    if (!feeder.done() && feeder.feed(w, w.time + 0.5 * dt) > 0) st.particlesChanged();
    st.step();
    r.max_overlap = std::max(r.max_overlap, st.lastStats().max_overlap);
    if ((s & 63) == 0 || s == steps) {
      const double ke = w.kineticEnergy() / std::max(1, w.particles.mobileCount());
      if (!std::isfinite(ke) || r.max_overlap > 0.5) {
        r.sim_time = w.time;
        return r;  // blown up (or overlaps of half a width)
      }
      if (!feeder.done() || ke > 1e-6 * ke_scale) t_last_moving = w.time;
    }
    if (next < kNt && s == std::lround(kTimes[next] / dt)) {
      r.x[next] = w.particles.x[0];
      r.y[next] = w.particles.y[0];
      ++next;
    }
  }
  const ParticleStore& p = w.particles;
  r.inserted = feeder.inserted();
  r.phi = bulkAreaFraction(w, sp.width, sp.d);
  double hs = 0;
  for (int i = p.first_mobile; i < p.size(); ++i) hs += p.y[0][i];
  r.height = hs / p.mobileCount();
  // Coordination: distinct touching (delta >= 0) mobile pairs, 2 per pair, per rod.
  std::set<std::pair<int, int>> pairs;
  for (const Contact& c : st.contacts())
    if (c.delta >= 0 && !p.isFixed(c.a) && !p.isFixed(c.b)) pairs.insert({std::min(c.a, c.b), std::max(c.a, c.b)});
  r.coordination = 2.0 * pairs.size() / p.mobileCount();
  r.ke = w.kineticEnergy() / p.mobileCount() / ke_scale;
  r.t_rest = t_last_moving < sp.end - 0.05 ? t_last_moving : kNaN;
  r.ok = true;
  r.sim_time = w.time;
  return r;
}

// RMS distance over the particles present in both (ids are dense: the walls first, then rods in
// insertion order); returns NaN if the insertion histories differ.
double rmsDistance(const Result& a, const Result& b, int k) {
  const std::size_t n = std::min(a.x[k].size(), b.x[k].size());
  if (n <= 3) return kNaN;
  double s = 0;
  for (std::size_t i = 3; i < n; ++i) s += std::pow(a.x[k][i] - b.x[k][i], 2) + std::pow(a.y[k][i] - b.y[k][i], 2);
  return std::sqrt(s / (n - 3));
}

void study(const std::string& out, bool quick) {
  Spec sp;
  int seeds = 2;
  std::vector<double> dts = ladder(5, 0);
  int ref_div = 8;  // reference step: the smallest / 8 (/16 would take 4 min per seed here)
  if (quick) {
    sp.count = 60;
    sp.end = 0.8;
    seeds = 1;
    dts = ladder(5, 2);
    ref_div = 16;
  }
  const double dt_ref = dts.back() / ref_div;
  std::printf("(c) pile: %d rods d = %g, Bo = %g, box %g, feed %g/s from y = %g, %g s; %d seeds; reference dt = %.4g\n",
              sp.count, sp.d, sp.bo, sp.width, sp.rate, sp.insert, sp.end, seeds, dt_ref);
  std::vector<Result> refs;
  double ref_wall = 0;
  for (int s = 0; s < seeds; ++s) {
    const double t0 = now();
    refs.push_back(run(kMethods[0], dt_ref, sp, 1 + s));
    ref_wall += now() - t0;
    const Result& r = refs.back();
    std::printf("    ref seed %d: ok %d, phi %.5f, <y> %.4f, Z %.4f, t_rest %.4g, max overlap %.3g (%.1f s wall)\n", s + 1,
                r.ok, r.phi, r.height, r.coordination, r.t_rest, r.max_overlap, now() - t0);
    std::fflush(stdout);
  }
  std::string header = "integrator,dt,seed,ok,inserted";
  for (int k = 0; k < kNt; ++k) header += ",rms_pos_" + std::to_string(kTimes[k]).substr(0, 3);
  header += ",phi,ref_phi,err_phi,mean_height,ref_mean_height,err_height,coordination,ref_coordination,err_coordination,"
            "t_rest,ref_t_rest,max_overlap,final_ke,wall_seconds_per_sim_second";
  std::FILE* f = openCsv(out, "accuracy_c.csv", header);
  const auto row = [&](const char* name, double dt, int s, const Result& r, const Result& ref, double wall) {
    std::fprintf(f, "%s,%.6e,%d,%d,%d", name, dt, s + 1, r.ok, r.inserted);
    for (int k = 0; k < kNt; ++k) std::fprintf(f, ",%.6e", rmsDistance(r, ref, k));
    std::fprintf(f, ",%.8f,%.8f,%.6e,%.8f,%.8f,%.6e,%.8f,%.8f,%.6e,%.6e,%.6e,%.6e,%.6e,%.6e\n", r.phi, ref.phi,
                 std::abs(r.phi - ref.phi), r.height, ref.height, std::abs(r.height - ref.height), r.coordination,
                 ref.coordination, std::abs(r.coordination - ref.coordination), r.t_rest, ref.t_rest, r.max_overlap,
                 r.ke, wall);
    std::fflush(f);
  };
  for (int s = 0; s < seeds; ++s) row("ref_gear16", dt_ref, s, refs[s], refs[s], ref_wall / seeds / sp.end);
  for (const Method& meth : kMethods)
    for (const double dt : dts)
      for (int s = 0; s < seeds; ++s) {
        const double t0 = now();
        const Result r = run(meth, dt, sp, 1 + s);
        const double wall = (now() - t0) / std::max(r.sim_time, dt);
        row(meth.name, dt, s, r, refs[s], wall);
        std::printf("    %s dt %.3g seed %d: ok %d phi %.5f (ref %.5f) wall/sim-s %.3g\n", meth.name, dt, s + 1, r.ok,
                    r.phi, refs[s].phi, wall);
        std::fflush(stdout);
      }
  std::fclose(f);
}

}  // namespace pile

}  // namespace

int main(int argc, char** argv) {
  std::string problem = "all", out = ".";
  bool quick = false;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--quick") quick = true;
    else if (a == "--problem" && i + 1 < argc) problem = argv[++i];
    else if (a == "--out" && i + 1 < argc) out = argv[++i];
    else {
      std::fprintf(stderr,
                   "usage: rods_accuracy [--quick] [--problem a|b|c|all] [--out DIR]\n"
                   "  a: Hertz impact (contact time, overlap, restitution; breakdown scan)\n"
                   "  b: rod rocking to rest on the floor\n"
                   "  c: small cohesive deposition (positions and ensemble quantities)\n");
      return 2;
    }
  }
  if (problem != "a" && problem != "b" && problem != "c" && problem != "all") {
    std::fprintf(stderr, "--problem must be a, b, c or all, got '%s'\n", problem.c_str());
    return 2;
  }
  try {
    const double t0 = now();
    if (problem == "a" || problem == "all") impact::study(out, quick);
    if (problem == "b" || problem == "all") rocking::study(out, quick);
    if (problem == "c" || problem == "all") pile::study(out, quick);
    std::printf("done in %.1f s\n", now() - t0);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "rods_accuracy: %s\n", e.what());
    return 1;
  }
  return 0;
}
