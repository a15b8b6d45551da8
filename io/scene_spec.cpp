#include "scene_spec.hpp"

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "shape.hpp"

namespace rods {

namespace {

std::string num(double x) {
  char b[32];
  std::snprintf(b, sizeof b, "%g", x);
  return b;
}

// The wall height the scene leaves to rods (box.height = 0).
double derivedBoxHeight(const SceneConfig& s, double width) {
  const double d = s.real("particles.aspect_ratio");
  const double area = areaMoments(makeRod(d)).area;
  if (s.text("feed.mode") == "fixed") {
    // Rods fall from the top of the box: room for a deposit at area fraction 0.3 (looser than the
    // loosest measured here, 0.335 at d = 10 and Bo = 1e4) and the insertion band above it.
    return s.integer("particles.count") * area / (width * 0.3) + 4.0 * d;
  }
  // Room for a deposit as loose as area fraction 0.15, plus the feed above it (drop mode inserts
  // relative to the deposit, so the wall height only bounds it).
  return s.integer("particles.count") * area / (width * 0.15) + (s.real("feed.drop_height") + 4.0) * d;
}

// What the keys imply together: a box positions can resolve, rods entering inside it.
void checkDerivedQuantities(const SceneConfig& s, const DepositionSpec& spec) {
  const double d = spec.aspect_ratio, width = spec.box_width, height = spec.box_height;
  const std::string limit = num(kMaxBoxExtent);
  if (!(width <= kMaxBoxExtent))
    throw ConfigError("box.width = " + num(s.real("box.width")) + ": the box would be " + num(width) +
                      " w wide, more than the " + limit + " w positions resolve (double precision against "
                      "moves of 1e-5 w per step)");
  if (!(height <= kMaxBoxExtent)) {
    if (spec.box_height_given)
      throw ConfigError("box.height = " + num(height) + ": more than the " + limit + " w positions resolve");
    throw ConfigError("the box height derived from particles.count = " + std::to_string(spec.count) +
                      ", box.width = " + num(width) + " and feed.drop_height = " + num(spec.feed.drop_height) +
                      " would be " + num(height) + " w, more than the " + limit +
                      " w positions resolve; lower them or set box.height");
  }
  if (spec.feed.mode == FeedMode::DropHeight && !((spec.feed.drop_height + 1.0) * d <= kMaxBoxExtent))
    throw ConfigError("feed.drop_height = " + num(spec.feed.drop_height) + " rod lengths is more than the " + limit +
                      " w positions resolve");
  if (spec.feed.mode == FeedMode::FixedHeight && spec.feed.insert_height > height)
    throw ConfigError("feed.insert_height = " + num(spec.feed.insert_height) + " is above the box, " + num(height) +
                      " w high" + (spec.box_height_given ? "" : " (derived; set box.height)"));
}

std::uint64_t stepsOf(double seconds, double dt) {
  return std::max<std::uint64_t>(1, static_cast<std::uint64_t>(std::llround(seconds / dt)));
}

// model.*, integration.dt: the contact law's and the integrator's parameters.
ModelParams modelParams(const SceneConfig& s, const DepositionSpec& spec) {
  ModelParams p;
  p.gravity = Vec2(0.0, -spec.gravity);
  p.k_n = s.real("model.k_n");
  p.k_t = s.real("model.k_t");
  p.gamma_n = s.real("model.gamma_n");
  p.gamma_t = s.real("model.gamma_t");
  p.mu = s.real("model.friction");
  p.cohesion_range = s.real("model.cohesion_range");
  p.density = s.real("model.density");
  p.dt = s.real("integration.dt");
  // Monodisperse: the mean mass of Bo is the rod's mass.
  p.cohesion_force = spec.bond_number * p.density * areaMoments(makeRod(spec.aspect_ratio)).area * spec.gravity;
  return p;
}

// feed.*, run.seed: the feeder's settings, for the rods and the box of `spec`.
FeedSpec feedSpec(const SceneConfig& s, const DepositionSpec& spec) {
  FeedSpec f;
  f.count = spec.count;
  f.aspect_ratio = spec.aspect_ratio;
  f.box_width = spec.box_width;
  f.box_height = spec.box_height;
  f.mode = s.text("feed.mode") == "fixed" ? FeedMode::FixedHeight : FeedMode::DropHeight;
  f.drop_height = s.real("feed.drop_height");
  f.insert_height = s.real("feed.insert_height");
  f.rate = s.real("feed.rate");
  f.max_speed = s.real("feed.max_speed");
  f.max_spin = s.real("feed.max_spin");
  f.seed = static_cast<std::uint64_t>(s.integer("run.seed"));
  return f;
}

// stop.*, checkpoint.*, output.*, run.threads: when the run ends and what it records meanwhile.
void readStopAndCadences(const SceneConfig& s, DepositionSpec& spec) {
  spec.stop.ke_orders = s.real("stop.ke_orders");
  spec.stop.max_relax_time = s.real("stop.max_relax_time");
  spec.stop.feed_stall_time = s.real("stop.feed_stall_time");
  spec.stop.max_overlap = s.real("stop.max_overlap");
  spec.stop.max_steps = static_cast<std::uint64_t>(s.integer("stop.max_steps"));
  spec.checkpoint.every_minutes = s.real("checkpoint.every_minutes");
  spec.checkpoint.every_steps = static_cast<std::uint64_t>(s.integer("checkpoint.every_steps"));
  spec.checkpoint.keep = static_cast<int>(s.integer("checkpoint.keep"));
  spec.output.snapshot_interval = s.real("output.snapshot_interval");
  spec.output.series_interval = s.real("output.series_interval");
  spec.output.progress_interval = s.real("output.progress_interval");
  spec.output.picture = s.flag("output.picture");
  spec.output.in_situ = s.flag("output.in_situ");
  spec.threads = static_cast<int>(s.integer("run.threads"));
}

}  // namespace

DepositionSpec DepositionSpec::from(const SceneConfig& s) {
  DepositionSpec spec;
  spec.count = static_cast<int>(s.integer("particles.count"));
  spec.aspect_ratio = s.real("particles.aspect_ratio");
  spec.gravity = s.real("model.gravity");
  spec.bond_number = s.real("model.bond_number");
  spec.params = modelParams(s, spec);
  spec.integrator = parseIntegrator(s.text("integration.integrator"));
  // The box first: the feed enters it.
  const double width = s.real("box.width");
  spec.box_width = width > 0 ? width : 20.0 * spec.aspect_ratio;
  spec.box_height_given = s.real("box.height") > 0;
  spec.box_height = spec.box_height_given ? s.real("box.height") : derivedBoxHeight(s, spec.box_width);
  spec.feed = feedSpec(s, spec);
  readStopAndCadences(s, spec);
  checkDerivedQuantities(s, spec);
  return spec;
}

World DepositionSpec::world() const {
  World w;
  w.params = params;
  w.integrator = integrator;
  addBox(w, box_width, box_height);
  w.addShape(makeRod(aspect_ratio));
  return w;
}

Feeder DepositionSpec::feeder(const World& w) const {
  // The rod is the last shape, after the walls'.
  return Feeder(feed, static_cast<std::uint32_t>(w.shapes.size() - 1));
}

double DepositionSpec::insertionHeightAboveFloor() const {
  const double d = aspect_ratio;
  if (feed.mode == FeedMode::DropHeight) return (feed.drop_height + 1.0) * d + 0.5 * d;  // above the deposit
  return feed.insert_height > 0 ? feed.insert_height : box_height - d;
}

double DepositionSpec::fallTime() const { return std::sqrt(2.0 * insertionHeightAboveFloor() / gravity); }

double DepositionSpec::landingDeadline() const { return 2.0 * fallTime() + 1.0; }

double DepositionSpec::feedStallTime() const {
  return stop.feed_stall_time > 0 ? stop.feed_stall_time : landingDeadline();
}

TimeStepAdvice DepositionSpec::timeStepAdvice() const {
  const Shape rod = makeRod(aspect_ratio);
  const AreaMoments am = areaMoments(rod);
  const double d = aspect_ratio, g = gravity;
  ContactScales c;
  c.mass = params.density * am.area;
  c.inertia = params.density * am.second_moment;
  c.lever = rod.boundingRadius();
  // Fall from the top of the insertion band (drop mode: drop height plus the one-length spread).
  const double fall = feed.mode == FeedMode::DropHeight ? insertionHeightAboveFloor()
                                                        : insertionHeightAboveFloor() + 2.0 * d;
  c.impact_speed = feed.max_speed + std::sqrt(2.0 * g * fall);
  // The whole deposit (as loose as area fraction 0.5) resting on one rod length: no Janssen
  // screening, so an upper bound.
  const double height = count * am.area / (box_width * 0.5);
  c.column_force = params.density * g * height * d;
  return adviseTimeStep(params, integrator, World{}.gear_c0, c);
}

DepositionLoop::Settings DepositionSpec::loopSettings() const {
  DepositionLoop::Settings s;
  s.stop.count = count;
  s.stop.ke_orders = stop.ke_orders;
  s.stop.max_relax_time = stop.max_relax_time;
  s.stop.feed_stall_time = feedStallTime();
  s.stop.max_steps = stop.max_steps;
  s.stop.series_every = stepsOf(output.series_interval, params.dt);
  s.feed_rate = feed.rate;
  s.landing_deadline = landingDeadline();
  s.max_overlap = stop.max_overlap;
  s.snapshot_every = stepsOf(output.snapshot_interval, params.dt);
  s.checkpoint_every_steps = checkpoint.every_steps;
  s.checkpoint_every_seconds = 60.0 * checkpoint.every_minutes;
  s.progress_every_seconds = output.progress_interval;
  return s;
}

std::string DepositionSpec::stopRuleSummary() const {
  char m[600];
  std::snprintf(m, sizeof m,
                "stop: once every rod has landed (touches something; a fall from the insertion height takes "
                "%.2f s, the deadline is %.2f s after the last insertion), when KE/rod falls %g decades below "
                "its peak, or %g s after the landing (stop.max_relax_time); the feed counts as blocked, and the run "
                "ends, after %.2f s without an insertion (stop.feed_stall_time)",
                fallTime(), landingDeadline(), stop.ke_orders, stop.max_relax_time, feedStallTime());
  return m;
}

std::string DepositionSpec::largeRunEstimate() const {
  const double n = double(count), dt = params.dt;
  const double feed_s = n / feed.rate, relax_s = stop.max_relax_time;
  double feed_steps = feed_s / dt, relax_steps = relax_s / dt;
  const double max_steps = double(stop.max_steps);
  if (max_steps > 0) {
    feed_steps = std::min(feed_steps, max_steps);
    relax_steps = std::min(relax_steps, max_steps - feed_steps);
  }
  const double particle_steps = feed_steps * n / 2 + relax_steps * n;  // rods enter at a steady rate
  const double memory = n * 1000.0;  // particle store, contacts and springs, cell lists: ~1 kB per rod
  const double snapshots = (feed_s + relax_s) / output.snapshot_interval * n * 60.0;
  if (n < 20000 && particle_steps < 3.6e9) return {};
  const long pages = sysconf(_SC_PHYS_PAGES), page = sysconf(_SC_PAGE_SIZE);
  const double ram = pages > 0 && page > 0 ? double(pages) * double(page) : 0;
  char m[640];
  std::snprintf(m, sizeof m,
                "estimate for this large run: up to %.3g steps, %.3g particle-steps, about %.2g to %.2g hours on one "
                "core (4 to 15 M particle-steps/s, bench/README.md; two cores step 1.7 to 1.9 times as fast); memory about %.0f MB, "
                "run file up to about %.0f MB of snapshots%s",
                feed_steps + relax_steps, particle_steps, particle_steps / 15e6 / 3600, particle_steps / 4e6 / 3600,
                memory / 1e6, snapshots / 1e6,
                ram > 0 && memory > 0.5 * ram ? " (more than half of this machine's memory)" : "");
  return m;
}

}  // namespace rods
