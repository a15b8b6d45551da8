// rods: command-line front end. For now one job: drop a small bed of rods into the paper's box
// and report what happened (the deposition issue grows this into `rods deposit`).
#include <CLI/CLI.hpp>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <iostream>

#include "drop_scene.hpp"
#include "serial_stepper.hpp"
#include "shape.hpp"

namespace {

struct DemoOptions {
  rods::DropSceneSpec spec;
  double mu = 0.5;
  double sim_time = 3.0;
  double ke_drop = 1e-5;  // stop when KE per particle fell this far below its peak
  std::string integrator = "gear";
};

double bedTop(const rods::World& w) {
  double top = 0;
  const auto& p = w.particles;
  for (int i = p.first_mobile; i < p.size(); ++i) {
    const rods::Shape& s = w.shapes[p.shape[i]];
    double extent = s.radius;
    for (const auto& v : s.vertices) extent = std::max(extent, std::abs(std::sin(p.th[0][i]) * v.x()) + s.radius);
    top = std::max(top, p.y[0][i] + extent);
  }
  return top;
}

int runDemo(const DemoOptions& o) {
  rods::ModelParams params;
  params.mu = o.mu;
  rods::World w = rods::makeDropScene(o.spec, params);
  w.integrator = rods::parseIntegrator(o.integrator);
  rods::SerialStepper stepper(w);
  const int n = w.particles.mobileCount();
  const double dt = w.params.dt;
  std::printf("rods demo: %d rods, d = %g, Bo = %g (F_c = %.3g), mu = %g, dt = %g, %s integrator\n",
              n, o.spec.aspect_ratio, o.spec.bond_number, w.params.cohesion_force, w.params.mu, dt,
              o.integrator.c_str());
  const auto t0 = std::chrono::steady_clock::now();
  auto last_report = t0;
  const std::uint64_t max_steps = static_cast<std::uint64_t>(std::ceil(o.sim_time / dt));
  const std::uint64_t check_every = 2000;
  double peak_ke = 0.0;
  const char* stop_reason = "simulated-time cap";
  double max_overlap = 0.0;
  for (std::uint64_t s = 0; s < max_steps; ++s) {
    stepper.step();
    max_overlap = std::max(max_overlap, stepper.lastStats().max_overlap);
    if (w.step % check_every != 0) continue;
    const double ke = w.kineticEnergy() / n;
    peak_ke = std::max(peak_ke, ke);
    const auto now = std::chrono::steady_clock::now();
    if (std::chrono::duration<double>(now - last_report).count() > 2.0) {
      last_report = now;
      const double wall = std::chrono::duration<double>(now - t0).count();
      std::printf("  t = %.3f s  steps/s = %.0f  KE/particle = %.3e  contacts = %llu  max overlap/w = %.2e\n",
                  w.time, w.step / wall, ke, static_cast<unsigned long long>(stepper.lastStats().contacts),
                  stepper.lastStats().max_overlap);
      std::fflush(stdout);
    }
    if (peak_ke > 0 && ke < o.ke_drop * peak_ke && w.time > 0.1) {
      stop_reason = "kinetic energy fell below the threshold";
      break;
    }
  }
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  double area = 0;
  for (int i = w.particles.first_mobile; i < w.particles.size(); ++i)
    area += rods::areaMoments(w.shapes[w.particles.shape[i]]).area;
  const double width = o.spec.box_width > 0 ? o.spec.box_width : 20 * o.spec.aspect_ratio;
  const double top = bedTop(w);
  std::printf("stopped: %s\n", stop_reason);
  std::printf("simulated %.3f s in %llu steps, wall %.2f s, %.3g particle-steps/s\n", w.time,
              static_cast<unsigned long long>(w.step), wall, double(w.step) * n / wall);
  std::printf("final: KE/particle = %.3e, feature contacts/particle = %.2f, max overlap/w = %.2e "
              "(run max %.2e), bed height = %.2f, bulk area fraction ~ %.3f\n",
              w.kineticEnergy() / n, double(stepper.lastStats().contacts) / n,
              stepper.lastStats().max_overlap, max_overlap, top, area / (width * top));
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"rods: 2D DEM of cohesive elongated grains"};
  app.require_subcommand(0, 1);
  DemoOptions o;
  CLI::App* demo = app.add_subcommand("demo", "drop a small bed of rods into the paper's box (default)");
  for (CLI::App* a : {static_cast<CLI::App*>(&app), demo}) {
    a->add_option("-n,--count", o.spec.count, "number of rods")->check(CLI::PositiveNumber);
    a->add_option("-d,--aspect-ratio", o.spec.aspect_ratio, "rod aspect ratio d >= 1")->check(CLI::Range(1.0, 1e3));
    a->add_option("--bo", o.spec.bond_number, "Bond number F_c/(m g)")->check(CLI::Range(0.0, 1e12));
    a->add_option("--mu", o.mu, "friction coefficient")->check(CLI::Range(0.0, 1e3));
    a->add_option("--seed", o.spec.seed, "random seed");
    a->add_option("--time", o.sim_time, "simulated-time cap in s")->check(CLI::PositiveNumber);
    a->add_option("--integrator", o.integrator, "gear or verlet")->check(CLI::IsMember({"gear", "verlet"}));
  }
  CLI11_PARSE(app, argc, argv);
  try {
    return runDemo(o);
  } catch (const std::exception& e) {
    std::cerr << "rods: error: " << e.what() << "\n";
    return 1;
  }
}
