#include "deposition_run.hpp"

#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>

#include "feeder.hpp"
#include "graph_stepper.hpp"
#include "packing_svg.hpp"
#include "run_file.hpp"
#include "xdmf_writer.hpp"

namespace rods {

namespace {

FeedSpec feedSpec(const SceneConfig& s, double box_width, double box_height) {
  FeedSpec f;
  f.count = static_cast<int>(s.integer("particles.count"));
  f.aspect_ratio = s.real("particles.aspect_ratio");
  f.box_width = box_width;
  f.box_height = box_height;
  f.mode = s.text("feed.mode") == "fixed" ? FeedMode::FixedHeight : FeedMode::DropHeight;
  f.drop_height = s.real("feed.drop_height");
  f.insert_height = s.real("feed.insert_height");
  f.rate = s.real("feed.rate");
  f.max_speed = s.real("feed.max_speed");
  f.max_spin = s.real("feed.max_spin");
  f.seed = static_cast<std::uint64_t>(s.integer("run.seed"));
  return f;
}

double boxWidth(const SceneConfig& s) {
  const double w = s.real("box.width");
  return w > 0 ? w : 20.0 * s.real("particles.aspect_ratio");
}

double boxHeight(const SceneConfig& s) {
  if (s.real("box.height") > 0) return s.real("box.height");
  // Room for a deposit as loose as area fraction 0.15, plus the feed above it.
  const double d = s.real("particles.aspect_ratio");
  const double area = areaMoments(makeRod(d)).area;
  return s.integer("particles.count") * area / (boxWidth(s) * 0.15) + (s.real("feed.drop_height") + 4.0) * d;
}

void prepareOutputDir(const std::string& dir) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  const std::string probe = dir + "/.rods-write-test";
  std::ofstream f(probe);
  if (ec || !f) throw ConfigError("output folder '" + dir + "' is not writable" + (ec ? ": " + ec.message() : ""));
  f.close();
  std::filesystem::remove(probe, ec);
}

std::string clock(double seconds) {
  if (!std::isfinite(seconds) || seconds < 0) return "--:--:--";
  const long s = static_cast<long>(seconds);
  char buf[32];
  std::snprintf(buf, sizeof buf, "%02ld:%02ld:%02ld", s / 3600, (s / 60) % 60, s % 60);
  return buf;
}

}  // namespace

World worldForScene(const SceneConfig& s) {
  World w;
  ModelParams& p = w.params;
  p.gravity = Vec2(0.0, -s.real("model.gravity"));
  p.k_n = s.real("model.k_n");
  p.k_t = s.real("model.k_t");
  p.gamma_n = s.real("model.gamma_n");
  p.gamma_t = s.real("model.gamma_t");
  p.mu = s.real("model.friction");
  p.cohesion_range = s.real("model.cohesion_range");
  p.density = s.real("model.density");
  p.dt = s.real("integration.dt");
  w.integrator = parseIntegrator(s.text("integration.integrator"));
  addBox(w, boxWidth(s), boxHeight(s));
  const Shape rod = makeRod(s.real("particles.aspect_ratio"));
  w.addShape(rod);
  // Monodisperse: the mean mass of Bo is the rod's mass.
  p.cohesion_force = s.real("model.bond_number") * p.density * areaMoments(rod).area * s.real("model.gravity");
  return w;
}

double bulkAreaFraction(const World& w, double box_width) {
  const ParticleStore& p = w.particles;
  double top = 0;
  for (int i = p.first_mobile; i < p.size(); ++i) top = std::max(top, p.y[0][i]);
  if (top <= 0) return 0;
  double lmax = 0;
  for (const Shape& s : w.shapes) lmax = std::max(lmax, 2 * (s.boundingRadius()));
  lmax = std::min(lmax, 0.25 * box_width);  // walls are shapes too
  const double y0 = 0.2 * top, y1 = 0.8 * top, x0 = lmax, x1 = box_width - lmax;
  if (x1 <= x0) return 0;
  double area = 0;
  for (int i = p.first_mobile; i < p.size(); ++i)
    if (p.y[0][i] >= y0 && p.y[0][i] < y1 && p.x[0][i] >= x0 && p.x[0][i] < x1)
      area += w.area(i);
  return area / ((y1 - y0) * (x1 - x0));
}

DepositionResult runDeposition(const SceneConfig& scene, const DepositionOptions& opt) {
  scene.validate();
  prepareOutputDir(opt.out_dir);
  World w = worldForScene(scene);
  const double width = boxWidth(scene), height = boxHeight(scene);
  const auto rod_shape = static_cast<std::uint32_t>(w.shapes.size() - 1);  // after the walls' shapes
  Feeder feeder(feedSpec(scene, width, height), rod_shape);
  feeder.feed(w, 0.0);

  DepositionResult res;
  res.run_file = opt.out_dir + "/run.h5";
  res.xdmf_file = opt.out_dir + "/run.xmf";
  res.picture_file = opt.out_dir + "/packing.svg";
  RunFile out(res.run_file, scene);

  GraphOptions go;
  go.threads = opt.threads >= 0 ? opt.threads : static_cast<int>(scene.integer("run.threads"));
  GraphStepper stepper(w, go);

  const int total = static_cast<int>(scene.integer("particles.count"));
  const double dt = w.params.dt;
  const auto steps_of = [&](double seconds) {
    return std::max<std::uint64_t>(1, static_cast<std::uint64_t>(std::llround(seconds / dt)));
  };
  const std::uint64_t series_every = steps_of(scene.real("output.series_interval"));
  const std::uint64_t snapshot_every = steps_of(scene.real("output.snapshot_interval"));
  const double progress_every = scene.real("output.progress_interval");
  const double orders = scene.real("stop.ke_orders");
  const double relax_cap = scene.real("stop.max_relax_time");
  const bool tty = isatty(fileno(stdout));

  const auto t0 = std::chrono::steady_clock::now();
  auto last_progress = t0;
  std::uint64_t steps_at_last_series = 0;
  auto time_at_last_series = t0;
  double feed_end_time = -1, ke_ref = -1, ke = 0, steps_per_s = 0;
  std::string stop;
  out.writeSnapshot(w);
  while (stop.empty()) {
    if (!feeder.done() && feeder.feed(w, w.time) > 0) stepper.particlesChanged();
    stepper.step();
    if (feed_end_time < 0 && feeder.done()) feed_end_time = w.time;

    if (w.step % series_every == 0) {
      const auto now = std::chrono::steady_clock::now();
      const double wall = std::chrono::duration<double>(now - time_at_last_series).count();
      steps_per_s = wall > 0 ? double(w.step - steps_at_last_series) / wall : 0;
      steps_at_last_series = w.step;
      time_at_last_series = now;
      const int n = w.particles.mobileCount();
      ke = n > 0 ? w.kineticEnergy() / n : 0;
      out.appendSeries({w.time, double(feeder.inserted()), ke, double(stepper.lastStats().contacts),
                        stepper.lastStats().max_overlap, steps_per_s});
      if (feed_end_time >= 0) {
        ke_ref = std::max(ke_ref, ke);  // the peak after the last insertion (late rods still fall)
        char why[160];
        if (ke_ref > 0 && ke < ke_ref * std::pow(10.0, -orders)) {
          std::snprintf(why, sizeof why, "kinetic energy fell %g decades below its peak after the last insertion", orders);
          stop = why;
        } else if (w.time - feed_end_time >= relax_cap) {
          std::snprintf(why, sizeof why, "relaxation time cap of %g s reached (KE fell %.2f of %g decades)",
                        relax_cap, ke_ref > 0 && ke > 0 ? std::log10(ke_ref / ke) : 0.0, orders);
          stop = why;
        }
      }
    }
    if (w.step % snapshot_every == 0) out.writeSnapshot(w);

    if (!opt.quiet && (w.step & 255) == 0) {
      const auto now = std::chrono::steady_clock::now();
      if (std::chrono::duration<double>(now - last_progress).count() >= progress_every) {
        last_progress = now;
        const double wall = std::chrono::duration<double>(now - t0).count();
        const double sim_rate = w.time / std::max(wall, 1e-9);  // simulated s per wall s
        char line[256];
        if (feed_end_time < 0) {
          const double eta = (double(total - feeder.inserted()) / scene.real("feed.rate")) / sim_rate;
          std::snprintf(line, sizeof line,
                        "feeding %d/%d rods  t = %.3f s  %.0f steps/s  feed ETA %s  KE/rod %.2e  max overlap/w %.1e",
                        feeder.inserted(), total, w.time, steps_per_s, clock(eta).c_str(), ke,
                        stepper.lastStats().max_overlap);
        } else {
          std::snprintf(line, sizeof line,
                        "relaxing %d rods  t = %.3f s  %.0f steps/s  KE/rod %.2e (%.2f of %g decades)  max overlap/w %.1e",
                        feeder.inserted(), w.time, steps_per_s, ke,
                        ke_ref > 0 && ke > 0 ? std::log10(ke_ref / ke) : 0.0, orders,
                        stepper.lastStats().max_overlap);
        }
        std::printf(tty ? "\r%s\033[K" : "%s\n", line);
        std::fflush(stdout);
      }
    }
  }
  if (!opt.quiet && tty) std::printf("\n");
  stepper.syncWorld();
  res.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  out.writeFinal(w, stop, res.wall_seconds);
  std::vector<XdmfSnapshot> snaps = out.snapshots();
  snaps.push_back({"/final", w.time, static_cast<std::size_t>(w.particles.mobileCount())});
  writeXdmf(res.xdmf_file, std::filesystem::path(res.run_file).filename().string(), snaps);
  if (scene.flag("output.picture")) {
    SvgOptions so;
    char title[160];
    std::snprintf(title, sizeof title, "d = %g, Bo = %g, N = %d, t = %.2f s",
                  scene.real("particles.aspect_ratio"), scene.real("model.bond_number"),
                  feeder.inserted(), w.time);
    so.title = title;
    writePackingSvg(w, res.picture_file, so);
  } else {
    res.picture_file.clear();
  }
  res.stop_reason = stop;
  res.steps = w.step;
  res.sim_time = w.time;
  res.inserted = feeder.inserted();
  res.kinetic_energy_per_particle = ke;
  res.area_fraction = bulkAreaFraction(w, width);
  return res;
}

}  // namespace rods
