#include "deposition_run.hpp"

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <optional>
#include <random>

#include "checkpoint.hpp"
#include "density_profile.hpp"
#include "durable_file.hpp"
#include "feeder.hpp"
#include "graph_stepper.hpp"
#include "hash64.hpp"
#include "hdf5_file.hpp"
#include "in_flight.hpp"
#include "state_hash.hpp"
#include "packing_svg.hpp"
#include "run_file.hpp"
#include "run_lock.hpp"
#include "stop_signals.hpp"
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
  const double d = s.real("particles.aspect_ratio");
  const double area = areaMoments(makeRod(d)).area;
  if (s.text("feed.mode") == "fixed") {
    // Rods fall from the top of the box: room for a deposit at area fraction 0.3 (looser than the
    // loosest measured here, 0.335 at d = 10 and Bo = 1e4) and the insertion band above it.
    return s.integer("particles.count") * area / (boxWidth(s) * 0.3) + 4.0 * d;
  }
  // Room for a deposit as loose as area fraction 0.15, plus the feed above it (drop mode inserts
  // relative to the deposit, so the wall height only bounds it).
  return s.integer("particles.count") * area / (boxWidth(s) * 0.15) + (s.real("feed.drop_height") + 4.0) * d;
}

std::string num(double x) {
  char b[32];
  std::snprintf(b, sizeof b, "%g", x);
  return b;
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

void checkDerivedQuantities(const SceneConfig& s) {
  const double d = s.real("particles.aspect_ratio");
  const double width = boxWidth(s), height = boxHeight(s);
  const std::string limit = num(kMaxBoxExtent);
  if (!(width <= kMaxBoxExtent))
    throw ConfigError("box.width = " + num(s.real("box.width")) + ": the box would be " + num(width) +
                      " w wide, more than the " + limit + " w positions resolve (double precision against "
                      "moves of 1e-5 w per step)");
  if (!(height <= kMaxBoxExtent)) {
    if (s.real("box.height") > 0)
      throw ConfigError("box.height = " + num(height) + ": more than the " + limit + " w positions resolve");
    throw ConfigError("the box height derived from particles.count = " + std::to_string(s.integer("particles.count")) +
                      ", box.width = " + num(width) + " and feed.drop_height = " + num(s.real("feed.drop_height")) +
                      " would be " + num(height) + " w, more than the " + limit +
                      " w positions resolve; lower them or set box.height");
  }
  if (s.text("feed.mode") == "drop" && !((s.real("feed.drop_height") + 1.0) * d <= kMaxBoxExtent))
    throw ConfigError("feed.drop_height = " + num(s.real("feed.drop_height")) + " rod lengths is more than the " + limit +
                      " w positions resolve");
  if (s.text("feed.mode") == "fixed" && s.real("feed.insert_height") > height)
    throw ConfigError("feed.insert_height = " + num(s.real("feed.insert_height")) + " is above the box, " + num(height) +
                      " w high" + (s.real("box.height") > 0 ? "" : " (derived; set box.height)"));
}

std::string largeRunEstimate(const SceneConfig& s) {
  const double n = double(s.integer("particles.count")), dt = s.real("integration.dt");
  const double feed_s = n / s.real("feed.rate"), relax_s = s.real("stop.max_relax_time");
  double feed_steps = feed_s / dt, relax_steps = relax_s / dt;
  const double max_steps = double(s.integer("stop.max_steps"));
  if (max_steps > 0) {
    feed_steps = std::min(feed_steps, max_steps);
    relax_steps = std::min(relax_steps, max_steps - feed_steps);
  }
  const double particle_steps = feed_steps * n / 2 + relax_steps * n;  // rods enter at a steady rate
  const double memory = n * 1000.0;  // particle store, contacts and springs, cell lists: ~1 kB per rod
  const double snapshots = (feed_s + relax_s) / s.real("output.snapshot_interval") * n * 60.0;
  if (n < 20000 && particle_steps < 3.6e9) return {};
  const long pages = sysconf(_SC_PHYS_PAGES), page = sysconf(_SC_PAGE_SIZE);
  const double ram = pages > 0 && page > 0 ? double(pages) * double(page) : 0;
  char m[640];
  std::snprintf(m, sizeof m,
                "estimate for this large run: up to %.3g steps, %.3g particle-steps, about %.2g to %.2g hours on one "
                "core (1 to 4 M particle-steps/s, bench/README.md; more threads divide it); memory about %.0f MB, "
                "run file up to about %.0f MB of snapshots%s",
                feed_steps + relax_steps, particle_steps, particle_steps / 4e6 / 3600, particle_steps / 1e6 / 3600,
                memory / 1e6, snapshots / 1e6,
                ram > 0 && memory > 0.5 * ram ? " (more than half of this machine's memory)" : "");
  return m;
}

namespace {
// Where rods enter: drop mode above the deposit top, fixed mode above the floor.
double insertionHeightAboveFloor(const SceneConfig& s) {
  const double d = s.real("particles.aspect_ratio");
  if (s.text("feed.mode") == "drop") return (s.real("feed.drop_height") + 1.0) * d + 0.5 * d;  // above the deposit
  return s.real("feed.insert_height") > 0 ? s.real("feed.insert_height") : boxHeight(s) - d;
}

// Seconds a rod takes to fall from the insertion height.
double fallTime(const SceneConfig& s) { return std::sqrt(2.0 * insertionHeightAboveFloor(s) / s.real("model.gravity")); }
}  // namespace

double landingDeadline(const SceneConfig& s) { return 2.0 * fallTime(s) + 1.0; }

namespace {
// Seconds without an insertion, while rods are due, after which the feed counts as blocked.
double feedStallTime(const SceneConfig& scene) {
  const double t = scene.real("stop.feed_stall_time");
  return t > 0 ? t : landingDeadline(scene);
}
}  // namespace

std::string stopRuleSummary(const SceneConfig& s) {
  const double fall = fallTime(s);
  char m[600];
  std::snprintf(m, sizeof m,
                "stop: once every rod has landed (touches something; a fall from the insertion height takes "
                "%.2f s, the deadline is %.2f s after the last insertion), when KE/rod falls %g decades below "
                "its peak, or %g s after the landing (stop.max_relax_time); the feed counts as blocked, and the run "
                "ends, after %.2f s without an insertion (stop.feed_stall_time)",
                fall, landingDeadline(s), s.real("stop.ke_orders"), s.real("stop.max_relax_time"), feedStallTime(s));
  return m;
}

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

TimeStepAdvice timeStepAdvice(const SceneConfig& s) {
  checkDerivedQuantities(s);
  const World w = worldForScene(s);
  const Shape& rod = w.shapes.back();
  const AreaMoments am = areaMoments(rod);
  const double d = s.real("particles.aspect_ratio"), g = s.real("model.gravity");
  ContactScales c;
  c.mass = w.params.density * am.area;
  c.inertia = w.params.density * am.second_moment;
  c.lever = rod.boundingRadius();
  // Fall from the top of the insertion band (drop mode: drop height plus the one-length spread).
  const double fall = s.text("feed.mode") == "drop" ? insertionHeightAboveFloor(s)
                                                    : insertionHeightAboveFloor(s) + 2.0 * d;
  c.impact_speed = s.real("feed.max_speed") + std::sqrt(2.0 * g * fall);
  // The whole deposit (as loose as area fraction 0.5) resting on one rod length: no Janssen
  // screening, so an upper bound.
  const double height = s.integer("particles.count") * am.area / (boxWidth(s) * 0.5);
  c.column_force = w.params.density * g * height * d;
  return adviseTimeStep(w.params, w.integrator, w.gear_c0, c);
}

double bulkAreaFraction(const World& w, double box_width) {
  // The analysis's own measure (clipped rod areas over its bulk region), on this state.
  const ParticleStore& p = w.particles;
  analysis::Packing rods;
  rods.box_width = box_width;
  for (int i = p.first_mobile; i < p.size(); ++i) {
    const double d = w.shapes[p.shape[i]].aspectRatio();
    rods.x.push_back(p.x[0][i]);
    rods.y.push_back(p.y[0][i]);
    rods.theta.push_back(p.th[0][i]);
    rods.aspect_ratio.push_back(d);
    rods.area.push_back(analysis::rodArea(d));
  }
  if (rods.rodCount() == 0) return 0;
  return analysis::areaFraction(rods, analysis::bulkRegion(rods));
}

namespace {

std::string newRunId() {
  std::random_device rd;
  Hash64 h;
  h.word(rd());
  h.word(rd());
  h.word(static_cast<std::uint64_t>(std::chrono::system_clock::now().time_since_epoch().count()));
  return hex64(h.finish());
}

// One deposition in progress: what a checkpoint restores.
struct Session {
  SceneConfig scene;
  World world;
  Feeder feeder;
  RunProgress progress;
  std::string out_dir;
};

Feeder feederFor(const SceneConfig& scene, const World& w) {
  // The rod is the last shape, after the walls'.
  return Feeder(feedSpec(scene, boxWidth(scene), boxHeight(scene)), static_cast<std::uint32_t>(w.shapes.size() - 1));
}

void finishOutputs(const Session& s, RunFile& out, DepositionResult& res) {
  writeXdmf(res.xdmf_file, std::filesystem::path(res.run_file).filename().string(), out.xdmfIndex());
  if (!s.scene.flag("output.picture")) {
    res.picture_file.clear();
    return;
  }
  SvgOptions so;
  char title[160];
  std::snprintf(title, sizeof title, "d = %g, Bo = %g, N = %d, t = %.2f s", s.scene.real("particles.aspect_ratio"),
                s.scene.real("model.bond_number"), s.feeder.inserted(), s.world.time);
  so.title = title;
  writePackingSvg(s.world, res.picture_file, so);
}

// Decades the KE per rod fell below its peak since the relaxation clock started.
double keDecades(const RunProgress& pr) { return pr.ke_ref > 0 && pr.ke > 0 ? std::log10(pr.ke_ref / pr.ke) : 0.0; }

// Kinetic plus gravitational potential energy of particle i (potential zero at the origin).
double mechanicalEnergy(const World& w, int i) {
  const ParticleStore& p = w.particles;
  return p.kineticEnergy(i, w.params.dt) - p.mass[i] * w.params.gravity.dot(p.position(i));
}

// With fixed walls, KE + PE can only exceed the energy put in by the cohesive work (at most F_c
// times d_c plus the overlap per contact); elastic energy and dissipation only lower it. 0.1 % of
// the input is left for integration error.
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

// The deepest contact, described for the overlap guard.
std::string deepestContact(World& w, GraphStepper& stepper, double limit) {
  stepper.syncWorld();
  const Contact* deepest = nullptr;
  for (const Contact& c : w.contacts)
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

// The kinetic-energy rule: KE/rod fell stop.ke_orders decades below its peak since the landing.
bool keRuleMet(const SceneConfig& scene, const RunProgress& pr) {
  return pr.ke_ref > 0 && pr.ke < pr.ke_ref * std::pow(10.0, -scene.real("stop.ke_orders"));
}

// The relaxation's end in this state under these settings (empty: not yet), judged on the
// progress of the last series row: the kinetic-energy rule or the relaxation cap, both counted
// from when the last rod landed.
std::string relaxationStop(const SceneConfig& scene, const RunProgress& pr, const World& w) {
  if (pr.landed_time < 0) return {};
  const double orders = scene.real("stop.ke_orders"), relax_cap = scene.real("stop.max_relax_time");
  char why[200];
  if (keRuleMet(scene, pr)) {
    std::snprintf(why, sizeof why, "kinetic energy fell %g decades below its peak after the last rod landed", orders);
    return why;
  }
  if (w.time - pr.landed_time >= relax_cap) {
    std::snprintf(why, sizeof why, "relaxation time cap of %g s after the last rod landed reached (KE fell %.2f of %g decades)",
                  relax_cap, keDecades(pr), orders);
    return why;
  }
  return {};
}

// The feed's stall guard (empty: not blocked), judged at series rows: no rod could be inserted
// for stop.feed_stall_time while some were due. In a fixed-mode cohesive run, rods that stick to
// the side walls at the insertion height can roof the box over; nothing then falls out of the
// band, and without this guard the run would step on forever.
std::string feedStallStop(const SceneConfig& scene, const RunProgress& pr, const World& w, int inserted) {
  if (pr.feed_end_time >= 0) return {};
  const double stall = feedStallTime(scene);
  if (w.time - pr.last_insertion_time < stall) return {};
  char why[400];
  std::snprintf(why, sizeof why,
                "feed blocked: no rod could be inserted for %.2f s (stop.feed_stall_time %g s), %d of %lld rods in; "
                "the insertion band stays covered (by a deposit grown up to the insertion line, or by rods stuck to the walls there: cohesive rods can roof the box)",
                w.time - pr.last_insertion_time, stall, inserted,
                static_cast<long long>(scene.integer("particles.count")));
  return why;
}

std::string stepLimitStop(const SceneConfig& scene, const World& w) {
  const auto max_steps = static_cast<std::uint64_t>(scene.integer("stop.max_steps"));
  if (max_steps > 0 && w.step >= max_steps) return "step limit stop.max_steps = " + std::to_string(max_steps) + " reached";
  return {};
}

std::uint64_t stepsOf(double seconds, double dt) {
  return std::max<std::uint64_t>(1, static_cast<std::uint64_t>(std::llround(seconds / dt)));
}

std::uint64_t seriesEvery(const SceneConfig& scene) {
  return stepsOf(scene.real("output.series_interval"), scene.real("integration.dt"));
}

// Why a run in this state stops under these settings (empty: it goes on), judged as the loop
// judges it: the relaxation rules at series rows only, the step limit at every step. (A checkpoint
// is taken after the step's series row, so its progress is that row's.)
std::string stopReasonAt(const SceneConfig& scene, const RunProgress& pr, const World& w) {
  std::string r;
  if (w.step % seriesEvery(scene) == 0) {
    r = feedStallStop(scene, pr, w, pr.feeder_inserted);
    if (r.empty()) r = relaxationStop(scene, pr, w);
  }
  return r.empty() ? stepLimitStop(scene, w) : r;
}

// Whether the final state is a packing: no rod in flight, and the KE rule met or at least half of
// its decades reached (a cohesive packing that still rings counts; a deposit still falling not).
Settlement settlementOf(const SceneConfig& scene, const RunProgress& pr, const World& w) {
  Settlement st;
  st.rods_in_flight = rodsInFlightAtEnd(w);  // a rod between micro-bounces is not in flight
  st.ke_decades = keDecades(pr);
  st.ke_orders = scene.real("stop.ke_orders");
  st.settled = pr.landed_time >= 0 && st.rods_in_flight == 0 &&
               (keRuleMet(scene, pr) || st.ke_decades >= 0.5 * st.ke_orders);
  return st;
}

// The deposition loop, from a fresh start or a checkpoint.
DepositionResult continueRun(Session& s, RunFile& out, const DepositionOptions& opt, bool fresh) {
  World& w = s.world;
  Feeder& feeder = s.feeder;
  RunProgress& pr = s.progress;
  const SceneConfig& scene = s.scene;
  DepositionResult res;
  res.run_file = out.path();
  res.xdmf_file = s.out_dir + "/run.xmf";
  res.picture_file = s.out_dir + "/packing.svg";

  GraphOptions go;
  go.threads = opt.threads >= 0 ? opt.threads : static_cast<int>(scene.integer("run.threads"));
  go.analysis = scene.flag("output.in_situ");  // the analysis node exists only when asked for
  GraphStepper stepper(w, go);

  const int total = static_cast<int>(scene.integer("particles.count"));
  const double dt = w.params.dt;
  const std::uint64_t series_every = seriesEvery(scene);
  const std::uint64_t snapshot_every = stepsOf(scene.real("output.snapshot_interval"), dt);
  const double progress_every = scene.real("output.progress_interval");
  const double orders = scene.real("stop.ke_orders");
  const double landing_deadline = landingDeadline(scene);
  // Rods inserted per simulated second so far, or over the whole feed once it is done.
  const auto achievedRate = [&] {
    const double t = pr.feed_end_time >= 0 ? pr.feed_end_time : w.time;
    return t > 0 ? double(feeder.inserted()) / t : 0.0;
  };
  // The feed rate is judged after a tenth of the requested feed time (at least 0.1 s).
  const double rate_check_time = std::max(0.1, 0.1 * double(total) / scene.real("feed.rate"));
  bool rate_warned = false;
  const auto checkpoint_steps = static_cast<std::uint64_t>(scene.integer("checkpoint.every_steps"));
  const double checkpoint_wall = 60.0 * scene.real("checkpoint.every_minutes");
  const int keep = static_cast<int>(scene.integer("checkpoint.keep"));
  const std::string scene_toml = scene.toToml();
  const bool tty = isatty(fileno(stdout));
  CheckpointFolder checkpoints(s.out_dir);

  const auto t0 = std::chrono::steady_clock::now();
  const double wall_before = pr.wall_seconds, time_before = w.time;
  const auto wall_now = [&] { return wall_before + std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(); };
  auto last_progress = t0, last_checkpoint = t0;
  std::uint64_t steps_at_last_series = w.step;
  const std::uint64_t steps_at_start = w.step;
  auto time_at_last_series = t0;
  double steps_per_s = 0;
  // The progress as of now, with world.contacts synced: what a checkpoint of w records.
  const auto currentProgress = [&] {
    stepper.syncWorld();
    pr.feeder_inserted = feeder.inserted();
    pr.feeder_random = feeder.randomState();
    pr.wall_seconds = wall_now();
    pr.series_rows = out.seriesRows();
    pr.snapshots = out.snapshots().size();
    return pr;
  };
  // A run file written on a full disk is damaged (HDF5 leaves half-written metadata), so the run
  // stops while a snapshot, the series and two checkpoints still fit beside it.
  const auto lowOnRoom = [&]() -> std::string {
    const std::uint64_t snapshot = 64 * std::uint64_t(w.particles.size()) + 65536, margin = 262144;
    const std::uint64_t checkpoint_size = checkpointBytes(w);
    const std::uint64_t needed = 2 * checkpoint_size + snapshot + margin;
    const std::uint64_t free = freeSpace(s.out_dir);
    if (free < needed)
      return "the disk holding " + s.out_dir + " is nearly full: " + megabytes(free) + " free, less than the " +
             megabytes(needed) + " the run needs to keep writing safely";
    // A file size limit (ulimit -f) caps each file: the run file must still grow by a snapshot.
    const std::uint64_t limit = fileSizeLimit();
    std::error_code ec;
    const std::uint64_t run_size = std::filesystem::file_size(out.path(), ec);
    if (limit != UINT64_MAX && (run_size + snapshot + margin > limit || checkpoint_size + margin > limit))
      return "the run file " + out.path() + " (" + megabytes(run_size) + ") is near this process's file size "
             "limit (ulimit -f) of " + megabytes(limit);
    return {};
  };
  const auto checkpoint = [&] {
    out.flush();
    res.checkpoint_file = checkpoints.write(w, currentProgress(), scene_toml, keep);
    last_checkpoint = std::chrono::steady_clock::now();
  };

  // Guards: the last state that passed them is kept (at every series row) for the checkpoint
  // written when one trips.
  const double overlap_limit = scene.real("stop.max_overlap");
  World good_world;
  RunProgress good_progress;
  const auto keepGood = [&] {
    good_progress = currentProgress();
    good_world = w;
  };
  const auto unstable = [&](const std::string& why) {
    char where[96];
    std::snprintf(where, sizeof where, " at step %llu (t = %.6f s)", static_cast<unsigned long long>(w.step), w.time);
    good_progress.wall_seconds = wall_now();
    const std::string saved = checkpoints.write(good_world, good_progress, scene_toml, keep);
    const std::string msg = "run unstable" + std::string(where) + ": " + why + "; the last good state (step " +
                            std::to_string(good_world.step) + ") is saved in " + saved;
    out.markUnstable(msg);
    return RunUnstable(msg);
  };

  // A resumed run may already be at its stop (a checkpoint taken at the stop step, then a crash
  // before the final state was written; or a step limit it reached): no step is taken.
  std::string stop = stopReasonAt(scene, pr, w);
  if (fresh) out.writeSnapshot(w);
  keepGood();
  const StopSignals signals;
  while (stop.empty()) {
    if (signals.received()) {
      res.signal = signals.received();
      break;
    }
    const int before = w.particles.size();
    if (!feeder.done() && feeder.feed(w, w.time) > 0) {
      pr.last_insertion_time = w.time;
      for (int i = before; i < w.particles.size(); ++i) pr.energy_in += mechanicalEnergy(w, i);
      stepper.particlesChanged();
    }
    try {
      stepper.step();
    } catch (const std::runtime_error& e) {
      throw unstable(e.what());
    }
    if (pr.feed_end_time < 0 && feeder.done()) pr.feed_end_time = w.time;
    if (stepper.lastStats().max_overlap > overlap_limit) throw unstable(deepestContact(w, stepper, overlap_limit));

    if (w.step % series_every == 0) {
      const auto now = std::chrono::steady_clock::now();
      const double wall = std::chrono::duration<double>(now - time_at_last_series).count();
      steps_per_s = wall > 0 ? double(w.step - steps_at_last_series) / wall : 0;
      steps_at_last_series = w.step;
      time_at_last_series = now;
      const int n = w.particles.mobileCount();
      pr.ke = n > 0 ? w.kineticEnergy() / n : 0;
      if (const std::string why = energyProblem(w, pr, stepper.lastStats()); !why.empty()) throw unstable(why);
      SeriesRow row{w.time, double(feeder.inserted()), pr.ke, double(stepper.lastStats().contacts),
                    stepper.lastStats().max_overlap, steps_per_s};
      if (go.analysis) {
        const InSituAnalysis& an = stepper.lastAnalysis();
        row.coordination = an.coordination(n);
        row.kinetic_rotational = n > 0 ? an.kinetic_rotational / n : 0;
      }
      out.appendSeries(row);
      if (!rate_warned && pr.feed_end_time < 0 && w.time >= rate_check_time &&
          achievedRate() < 0.9 * scene.real("feed.rate")) {
        rate_warned = true;  // once per process: the band keeps limiting it
        std::fprintf(stderr,
                     "rods: warning: the feed is behind its schedule: %.0f rods/s of the %g requested (feed.rate) after "
                     "%.2f s; the insertion band (one rod length above the insertion line) is full and rods wait for "
                     "room. The feed takes longer; lower feed.rate to what the band admits\n",
                     achievedRate(), scene.real("feed.rate"), w.time);
      }
      stop = feedStallStop(scene, pr, w, feeder.inserted());
      if (pr.feed_end_time >= 0 && pr.landed_time < 0) {
        // The clock starts when the deposit has received the last rod (or at the deadline, for
        // rods that never come to touch anything).
        stepper.syncWorld();
        if (rodsInFlight(w) == 0 || w.time - pr.feed_end_time >= landing_deadline) pr.landed_time = w.time;
      }
      if (pr.landed_time >= 0) {
        pr.ke_ref = std::max(pr.ke_ref, pr.ke);  // the peak since the last rod landed
        stop = relaxationStop(scene, pr, w);    // the step limit is judged below, at every step
      }
    }
    if (w.step % snapshot_every == 0) out.writeSnapshot(w);
    if (w.step % series_every == 0) {
      keepGood();
      if (const std::string why = lowOnRoom(); !why.empty() && stop.empty()) {
        checkpoint();  // while it still fits: the run file stays whole, the run resumes from here
        throw NoSpace(why + "; stopped at step " + std::to_string(w.step) + " with checkpoint " +
                      res.checkpoint_file + ". Free some space (or raise the limit), then: rods resume " + s.out_dir);
      }
    }
    if (stop.empty()) stop = stepLimitStop(scene, w);
    if (checkpoint_steps > 0 && w.step % checkpoint_steps == 0 && stop.empty()) checkpoint();

    if ((w.step & 255) == 0) {
      const auto now = std::chrono::steady_clock::now();
      if (checkpoint_wall > 0 && std::chrono::duration<double>(now - last_checkpoint).count() >= checkpoint_wall)
        checkpoint();
      if (!opt.quiet && std::chrono::duration<double>(now - last_progress).count() >= progress_every) {
        last_progress = now;
        const double wall = std::chrono::duration<double>(now - t0).count();
        const double sim_rate = (w.time - time_before) / std::max(wall, 1e-9);  // simulated s per wall s
        char line[256];
        if (pr.landed_time < 0) stepper.syncWorld();  // for the rods in flight
        if (pr.feed_end_time < 0) {
          const double rate = achievedRate(), left = double(total - feeder.inserted());
          const double eta = (left / (rate > 0 ? rate : scene.real("feed.rate"))) / sim_rate;
          std::snprintf(line, sizeof line,
                        "feeding %d/%d rods at %.0f of %g rods/s (%d in flight)  t = %.3f s  %.0f steps/s  feed ETA %s  "
                        "KE/rod %.2e  max overlap/w %.1e",
                        feeder.inserted(), total, rate, scene.real("feed.rate"), rodsInFlight(w), w.time, steps_per_s,
                        clock(eta).c_str(), pr.ke, stepper.lastStats().max_overlap);
        } else if (pr.landed_time < 0) {
          std::snprintf(line, sizeof line,
                        "landing: %d of %d rods in flight  t = %.3f s (%.2f s after the last insertion, deadline %.2f s)"
                        "  %.0f steps/s  KE/rod %.2e",
                        rodsInFlight(w), feeder.inserted(), w.time, w.time - pr.feed_end_time, landing_deadline,
                        steps_per_s, pr.ke);
        } else {
          std::snprintf(line, sizeof line,
                        "relaxing %d rods  t = %.3f s  %.0f steps/s  KE/rod %.2e (%.2f of %g decades)  max overlap/w %.1e",
                        feeder.inserted(), w.time, steps_per_s, pr.ke, keDecades(pr), orders,
                        stepper.lastStats().max_overlap);
        }
        std::printf(tty ? "\r%s\033[K" : "%s\n", line);
        std::fflush(stdout);
      }
    }
  }
  if (!opt.quiet && tty) std::printf("\n");
  if (res.signal == 0) {
    stepper.syncWorld();
    res.settlement = settlementOf(scene, pr, w);
    res.feed_rate = achievedRate();
    res.feed_rate_requested = scene.real("feed.rate");
    res.count = total;
    res.feed_seconds = pr.feed_end_time >= 0 ? pr.feed_end_time : w.time;
    out.writeFinal(w, stop, wall_now(), res.settlement);
    out.setFeedRate(scene.real("feed.rate"), res.feed_rate);
  }
  checkpoint();  // the end, or the interruption
  out.close();
  if (res.signal == 0) finishOutputs(s, out, res);
  else res.picture_file.clear();
  res.wall_seconds = wall_now();
  res.stop_reason = res.signal ? "interrupted by signal " + std::to_string(res.signal) : stop;
  res.steps = w.step;
  res.steps_run = w.step - steps_at_start;
  res.pair_findings = stepper.pairFindings();
  res.skin = go.skin;
  res.sim_time = w.time;
  res.inserted = feeder.inserted();
  res.kinetic_energy_per_particle = pr.ke;
  res.area_fraction = bulkAreaFraction(w, boxWidth(scene));
  return res;
}

// What of a run a folder holds (run file, checkpoints, derived outputs), for the refusal to
// replace it and for --overwrite.
std::vector<std::filesystem::path> runFilesIn(const std::string& dir) {
  namespace fs = std::filesystem;
  std::vector<fs::path> found;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(dir, ec)) {
    const std::string n = e.path().filename().string();
    if (n.rfind("run.h5", 0) == 0 || n == "run.xmf" || n == "packing.svg" || n == "checkpoints" || n == "analysis")
      found.push_back(e.path());
  }
  std::sort(found.begin(), found.end());
  return found;
}

void clearForNewRun(const std::string& dir, bool overwrite) {
  namespace fs = std::filesystem;
  const std::vector<fs::path> old = runFilesIn(dir);
  if (old.empty()) return;
  if (!overwrite) {
    std::string names;
    for (const fs::path& p : old) names += (names.empty() ? "" : ", ") + p.filename().string();
    throw ConfigError("output folder '" + dir + "' already holds a run (" + names + "); rods deposit does not "
                      "replace it. Continue it with: rods resume " + dir + "; or choose another --out; or pass "
                      "--overwrite to delete that run first");
  }
  for (const fs::path& p : old) {
    std::error_code ec;
    fs::remove_all(p, ec);
    if (ec) throw std::runtime_error("--overwrite: cannot remove " + p.string() + ": " + ec.message());
  }
}

std::string joined(const std::vector<std::string>& items, const std::string& sep) {
  std::string out;
  for (const std::string& s : items) out += (out.empty() ? "" : sep) + s;
  return out;
}

}  // namespace

DepositionResult runDeposition(const SceneConfig& scene, const DepositionOptions& opt) {
  scene.validate();
  const TimeStepAdvice advice = timeStepAdvice(scene);
  const double dt = scene.real("integration.dt");
  if (dt > advice.safe_dt && !opt.allow_unsafe_dt) {
    char m[512];
    std::snprintf(m, sizeof m,
                  "integration.dt = %g s is above the safe time step %.3g s of this scene (%s); use a smaller "
                  "integration.dt, --dt auto (%g s) or --allow-unsafe-dt",
                  dt, advice.safe_dt, advice.summary().c_str(), advice.auto_dt);
    throw ConfigError(m);
  }
  const double max_overlap = scene.real("stop.max_overlap");
  if (!(advice.overlap <= max_overlap) && !opt.allow_unsafe_dt) {
    char m[640];
    std::snprintf(m, sizeof m,
                  "this scene's expected largest overlap, %.3g w (%s), is above stop.max_overlap = %g: the run "
                  "would stop on its own overlap guard. Soften the impact (feed.max_speed, feed.drop_height or "
                  "feed.insert_height) or the load (model.density, model.gravity, model.bond_number), stiffen "
                  "model.k_n, or raise stop.max_overlap; --allow-unsafe-dt runs it anyway",
                  advice.overlap, advice.overlap_cause.c_str(), max_overlap);
    throw ConfigError(m);
  }
  prepareOutputDir(opt.out_dir);
  const RunLock lock(opt.out_dir, "deposit");
  clearForNewRun(opt.out_dir, opt.overwrite);
  World w = worldForScene(scene);
  Session s{scene, w, feederFor(scene, w), RunProgress{}, opt.out_dir};
  s.progress.run_id = newRunId();
  s.feeder.feed(s.world, 0.0);
  for (int i = s.world.particles.first_mobile; i < s.world.particles.size(); ++i)
    s.progress.energy_in += mechanicalEnergy(s.world, i);
  RunFile out(opt.out_dir + "/run.h5", scene, s.progress.run_id);
  return continueRun(s, out, opt, true);
}

DepositionResult resumeDeposition(const std::string& path, const std::vector<std::string>& sets,
                                  const DepositionOptions& opt) {
  namespace fs = std::filesystem;
  std::string run_dir;
  if (fs::is_directory(path)) {
    run_dir = path;
  } else if (fs::is_regular_file(path)) {
    run_dir = fs::path(path).parent_path().parent_path().string();  // RUN_DIR/checkpoints/FILE
    if (run_dir.empty()) run_dir = ".";
  } else {
    throw ConfigError("resume: '" + path + "' is neither a run folder nor a checkpoint file");
  }
  const RunLock lock(run_dir, "resume");  // before reading anything: a live run may be writing
  std::vector<std::string> candidates = {path};
  if (fs::is_directory(path)) {
    candidates = CheckpointFolder(run_dir).newestFirst();
    if (candidates.empty())
      throw ConfigError("resume: '" + path + "' holds no checkpoints (looked for " + path + "/checkpoints/step_*.h5)");
  }
  const std::string run_path = run_dir + "/run.h5";
  std::string run_id, run_problem, run_version, final_hash;
  Settlement final_settlement;
  try {
    const h5::File f(run_path, h5::File::ReadOnly);
    run_id = f.attributeText("/", "run_id");
    run_version = f.attributeText("/", "version");
    if (f.exists("/final")) {
      final_hash = f.attributeText("/final", "state_hash");
      final_settlement = Settlement::of(f);
    }
  } catch (const std::exception& e) {
    run_problem = e.what();
  }
  if (!run_version.empty() && run_version != kRodsVersion)
    std::fprintf(stderr,
                 "rods: warning: %s was started by rods %s and is continued by rods %s; where their physics "
                 "differs (docs/model.md), the continuation is not what either version alone would give\n",
                 run_path.c_str(), run_version.c_str(), kRodsVersion);

  std::optional<Checkpoint> ck;
  std::string used;
  std::vector<std::string> problems;
  for (const std::string& c : candidates) {
    try {
      Checkpoint k = readCheckpoint(c);
      if (!run_id.empty() && k.progress.run_id != run_id)
        throw CheckpointError("checkpoint '" + c + "': belongs to another run (run id " + k.progress.run_id +
                              ", " + run_path + " has " + run_id + ")");
      ck = std::move(k);
      used = c;
      break;
    } catch (const CheckpointError& e) {
      problems.push_back(e.what());
      std::fprintf(stderr, "rods: warning: %s; trying an older checkpoint\n", e.what());
    }
  }
  if (!ck) throw CheckpointError("resume: no usable checkpoint for '" + path + "':\n  " + joined(problems, "\n  "));

  const SceneConfig stored = SceneConfig::fromString(ck->scene_toml, used + " (its stored scene)");
  SceneConfig scene = stored;
  for (const std::string& a : sets) scene.set(a);
  const std::vector<std::string> diff = fixedKeyDifferences(stored, scene);
  if (!diff.empty())
    throw ConfigError("resume: physics settings cannot change on resume (only output.*, stop.*, checkpoint.* and "
                      "run.threads may): " + joined(diff, "; "));
  const auto max_steps = static_cast<std::uint64_t>(scene.integer("stop.max_steps"));
  if (max_steps > 0 && max_steps < ck->world.step)
    throw ConfigError("resume: stop.max_steps = " + std::to_string(max_steps) + " is below the step the run has "
                      "reached, " + std::to_string(ck->world.step) + " (" + used + "); a run cannot be cut back. "
                      "Use a larger value or 0 (no limit)");

  // A finished run (its final state is this checkpoint's) continues only if a stop setting now
  // lets it; otherwise nothing is touched.
  if (!final_hash.empty() && final_hash == hex64(stateHash(ck->world))) {
    const std::string why = stopReasonAt(scene, ck->progress, ck->world);
    if (!why.empty()) {
      DepositionResult res;
      res.already_finished = true;
      res.settlement = final_settlement;
      res.stop_reason = why;
      res.checkpoint_file = used;
      res.steps = ck->world.step;
      res.sim_time = ck->world.time;
      res.inserted = ck->progress.feeder_inserted;
      res.run_file = run_path;
      return res;
    }
  }

  Session s{scene, std::move(ck->world), Feeder(FeedSpec{}, 0), ck->progress, run_dir};
  s.feeder = feederFor(scene, s.world);
  s.feeder.restore(s.progress.feeder_inserted, s.progress.feeder_random);
  std::unique_ptr<RunFile> out;
  if (run_problem.empty()) {
    // A file that cannot be read is set aside below; a copy that cannot be written (a full disk)
    // stops the resume with the old file untouched.
    try {
      requireRoomToRewrite(run_path, 0);  // the copy holds at most what the old file holds
      const std::string lost = RunFile::rebuildForResume(run_path, s.progress.series_rows, s.progress.snapshots);
      if (!lost.empty())
        std::fprintf(stderr, "rods: warning: %s was damaged by the interruption; not recovered: %s\n",
                     run_path.c_str(), lost.c_str());
    } catch (const RunFileUnreadable& e) {
      run_problem = e.what();
    }
    if (run_problem.empty()) out = std::make_unique<RunFile>(run_path, scene);
  }
  if (!out) {
    // The simulation state is safe in the checkpoint; the damaged file keeps what it holds.
    std::string moved;
    if (fs::exists(run_path)) {
      const std::string aside = unusedName(run_path + ".damaged-step" + std::to_string(s.world.step));
      std::error_code ec;
      fs::rename(run_path, aside, ec);
      if (ec)
        throw std::runtime_error("run file " + run_path + " is unusable (" + run_problem + ") and cannot be moved "
                                 "aside to " + aside + " (" + ec.message() + "); nothing was changed");
      moved = "; moved to " + aside;
    }
    std::fprintf(stderr, "rods: warning: run file unusable (%s)%s; a new run file continues from step %llu\n",
                 run_problem.c_str(), moved.c_str(), static_cast<unsigned long long>(s.world.step));
    s.progress.series_rows = s.progress.snapshots = 0;
    out = std::make_unique<RunFile>(run_path, scene, s.progress.run_id);
  }
  if (!opt.quiet)
    std::printf("resuming from %s: step %llu, t = %.4f s, %d of %d rods inserted\n", used.c_str(),
                static_cast<unsigned long long>(s.world.step), s.world.time, s.progress.feeder_inserted,
                static_cast<int>(scene.integer("particles.count")));
  return continueRun(s, *out, opt, !run_problem.empty());
}

}  // namespace rods
