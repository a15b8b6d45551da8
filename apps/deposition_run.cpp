#include "deposition_run.hpp"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <random>

#include "checkpoint.hpp"
#include "checkpoint_keeper.hpp"
#include "density_profile.hpp"
#include "deposition_guards.hpp"
#include "deposition_loop.hpp"
#include "durable_file.hpp"
#include "graph_loop_stepper.hpp"
#include "graph_stepper.hpp"
#include "hash64.hpp"
#include "hdf5_file.hpp"
#include "packing_svg.hpp"
#include "progress_printer.hpp"
#include "run_file.hpp"
#include "run_file_recorder.hpp"
#include "run_lock.hpp"
#include "run_schema.hpp"
#include "state_hash.hpp"
#include "stop_signals.hpp"
#include "xdmf_writer.hpp"

namespace rods {

namespace {

void prepareOutputDir(const std::string& dir) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  const std::string probe = dir + "/.rods-write-test";
  std::ofstream f(probe);
  if (ec || !f) throw ConfigError("output folder '" + dir + "' is not writable" + (ec ? ": " + ec.message() : ""));
  f.close();
  std::filesystem::remove(probe, ec);
}

}  // namespace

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
  DepositionSpec spec;
  World world;
  ContactList contacts;  // the state's at the start (a checkpoint's); the stepper owns them after
  Feeder feeder;
  RunProgress progress;
  std::string out_dir;
};

void finishOutputs(const Session& s, RunFile& out, DepositionResult& res) {
  writeXdmf(res.xdmf_file, std::filesystem::path(res.run_file).filename().string(), out.xdmfIndex());
  if (!s.spec.output.picture) {
    res.picture_file.clear();
    return;
  }
  SvgOptions so;
  char title[160];
  std::snprintf(title, sizeof title, "d = %g, Bo = %g, N = %d, t = %.2f s", s.spec.aspect_ratio, s.spec.bond_number,
                s.feeder.inserted(), s.world.time);
  so.title = title;
  writePackingSvg(s.world, res.picture_file, so);
}

// The diagnostic of a guard that tripped, recorded in the run file.
RunUnstable unstable(const LoopOutcome& end, const CheckpointKeeper& checkpoints, RunFile& out) {
  char where[96];
  std::snprintf(where, sizeof where, " at step %llu (t = %.6f s)", static_cast<unsigned long long>(end.step), end.time);
  const std::string msg = "run unstable" + std::string(where) + ": " + end.reason + "; the last good state (step " +
                          std::to_string(checkpoints.goodStep()) + ") is saved in " + checkpoints.lastFile();
  out.markUnstable(msg);
  return RunUnstable(msg);
}

// The deposition loop, from a fresh start or a checkpoint, with its run file, checkpoints and
// progress lines.
DepositionResult continueRun(Session& s, RunFile& out, const DepositionOptions& opt, bool fresh) {
  out.setFlushHook(opt.run_file_flush_hook);
  GraphOptions go;
  go.threads = opt.threads >= 0 ? opt.threads : s.spec.threads;
  // An automatic thread count (0: all cores) also keeps a small scene in fewer bands; a count
  // asked for is taken as it is.
  if (go.threads == 0) go.min_particles_per_band = GraphOptions::kAutoParticlesPerBand;
  go.analysis = s.spec.output.in_situ;  // the analysis node exists only when asked for
  go.forces_on_request = true;          // the loop announces the steps whose contacts it stores
  GraphLoopStepper stepper(s.world, go, std::move(s.contacts));
  DepositionLoop::Settings settings = s.spec.loopSettings();
  if (opt.quiet) settings.progress_every_seconds = 0;
  DepositionLoop loop(settings, s.world, s.feeder, s.progress, stepper);
  RunFileRecorder recorder(out, s.spec.feed.rate);
  CheckpointKeeper checkpoints(s.out_dir, out, s.scene.toToml(), s.spec.checkpoint.keep, opt.checkpoint_hooks);
  ProgressPrinter printer(opt.quiet);
  loop.addObserver(recorder);  // first: the final state is written before the last checkpoint flushes it
  loop.addObserver(checkpoints);
  loop.addObserver(printer);
  const StopSignals signals;
  loop.setInterruptCheck([&] { return signals.received(); });

  const LoopOutcome end = loop.run(fresh);
  if (end.kind == LoopOutcome::Kind::Unstable) throw unstable(end, checkpoints, out);
  out.close();
  DepositionResult res;
  res.run_file = out.path();
  res.xdmf_file = s.out_dir + "/run.xmf";
  res.picture_file = s.out_dir + "/packing.svg";
  res.signal = end.signal;
  if (res.signal == 0) {
    res.settlement = end.settlement;
    res.feed_rate = end.feed_rate;
    res.feed_rate_requested = s.spec.feed.rate;
    res.count = s.spec.count;
    res.feed_seconds = s.progress.feed_end_time >= 0 ? s.progress.feed_end_time : s.world.time;
    finishOutputs(s, out, res);
  } else {
    res.picture_file.clear();
  }
  res.checkpoint_file = checkpoints.lastFile();
  res.wall_seconds = loop.wallSeconds();
  res.stop_reason = res.signal ? "interrupted by signal " + std::to_string(res.signal) : end.reason;
  res.steps = s.world.step;
  res.steps_run = loop.stepsRun();
  res.pair_findings = stepper.graph().pairFindings();
  res.skin = go.skin;
  res.sim_time = s.world.time;
  res.inserted = s.feeder.inserted();
  res.kinetic_energy_per_particle = s.progress.ke;
  res.area_fraction = bulkAreaFraction(s.world, s.spec.box_width);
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

// Refuses a time step above the safe one, and a scene whose expected overlap trips its own guard
// (unless allowed).
void checkTimeStep(const DepositionSpec& spec, const DepositionOptions& opt) {
  if (opt.allow_unsafe_dt) return;
  const TimeStepAdvice advice = spec.timeStepAdvice();
  const double dt = spec.params.dt;
  if (dt > advice.safe_dt) {
    char m[512];
    std::snprintf(m, sizeof m,
                  "integration.dt = %g s is above the safe time step %.3g s of this scene (%s); use a smaller "
                  "integration.dt, --dt auto (%g s) or --allow-unsafe-dt",
                  dt, advice.safe_dt, advice.summary().c_str(), advice.auto_dt);
    throw ConfigError(m);
  }
  const double max_overlap = spec.stop.max_overlap;
  if (!(advice.overlap <= max_overlap)) {
    char m[640];
    std::snprintf(m, sizeof m,
                  "this scene's expected largest overlap, %.3g w (%s), is above stop.max_overlap = %g: the run "
                  "would stop on its own overlap guard. Soften the impact (feed.max_speed, feed.drop_height or "
                  "feed.insert_height) or the load (model.density, model.gravity, model.bond_number), stiffen "
                  "model.k_n, or raise stop.max_overlap; --allow-unsafe-dt runs it anyway",
                  advice.overlap, advice.overlap_cause.c_str(), max_overlap);
    throw ConfigError(m);
  }
}

}  // namespace

DepositionResult runDeposition(const SceneConfig& scene, const DepositionOptions& opt) {
  scene.validate();
  const DepositionSpec spec = DepositionSpec::from(scene);
  checkTimeStep(spec, opt);
  prepareOutputDir(opt.out_dir);
  const RunLock lock(opt.out_dir, "deposit");
  clearForNewRun(opt.out_dir, opt.overwrite);
  World w = spec.world();
  Session s{scene, spec, w, {}, spec.feeder(w), RunProgress{}, opt.out_dir};
  s.progress.run_id = newRunId();
  s.feeder.feed(s.world, 0.0);
  for (int i = s.world.particles.first_mobile; i < s.world.particles.size(); ++i)
    s.progress.energy_in += mechanicalEnergy(s.world, i);
  RunFile out(opt.out_dir + "/run.h5", scene, s.progress.run_id);
  return continueRun(s, out, opt, true);
}

namespace {

// The run folder of `path`: the folder itself, or RUN_DIR of RUN_DIR/checkpoints/FILE.
std::string runDirOf(const std::string& path) {
  namespace fs = std::filesystem;
  if (fs::is_directory(path)) return path;
  if (!fs::is_regular_file(path))
    throw ConfigError("resume: '" + path + "' is neither a run folder nor a checkpoint file");
  const std::string dir = fs::path(path).parent_path().parent_path().string();
  return dir.empty() ? "." : dir;
}

// What the run file of a resumed run says about it (`problem`: why it cannot be read).
struct StoredRun {
  std::string path, id, version, final_hash, problem;
  Settlement final_settlement;
};

StoredRun readStoredRun(const std::string& run_path) {
  StoredRun run;
  run.path = run_path;
  try {
    const h5::File f(run_path, h5::File::ReadOnly);
    run.id = f.attributeText(run_schema::kRoot, run_schema::kRunId);
    run.version = f.attributeText(run_schema::kRoot, run_schema::kVersion);
    if (f.exists(run_schema::kFinal)) {
      run.final_hash = f.attributeText(run_schema::kFinal, run_schema::kStateHash);
      run.final_settlement = readSettlement(f);
    }
  } catch (const std::exception& e) {
    run.problem = e.what();
  }
  if (!run.version.empty() && run.version != kRodsVersion)
    std::fprintf(stderr,
                 "rods: warning: %s was started by rods %s and is continued by rods %s; where their physics "
                 "differs (docs/model.md), the continuation is not what either version alone would give\n",
                 run_path.c_str(), run.version.c_str(), kRodsVersion);
  return run;
}

// The first readable checkpoint of `candidates` (newest first) that belongs to the run; its path
// in `used`. Bad ones are reported and skipped.
Checkpoint newestUsableCheckpoint(const std::vector<std::string>& candidates, const StoredRun& run,
                                  const std::string& path, std::string& used) {
  std::vector<std::string> problems;
  for (const std::string& c : candidates) {
    try {
      Checkpoint k = readCheckpoint(c);
      if (!run.id.empty() && k.progress.run_id != run.id)
        throw CheckpointError("checkpoint '" + c + "': belongs to another run (run id " + k.progress.run_id +
                              ", " + run.path + " has " + run.id + ")");
      used = c;
      return k;
    } catch (const CheckpointError& e) {
      problems.push_back(e.what());
      std::fprintf(stderr, "rods: warning: %s; trying an older checkpoint\n", e.what());
    }
  }
  throw CheckpointError("resume: no usable checkpoint for '" + path + "':\n  " + joined(problems, "\n  "));
}

// The checkpoint's scene with `sets` applied; only output, stop and checkpoint keys may change,
// and the step limit not below the step reached.
SceneConfig resumedScene(const Checkpoint& ck, const std::string& used, const std::vector<std::string>& sets) {
  const SceneConfig stored = SceneConfig::fromString(ck.scene_toml, used + " (its stored scene)");
  SceneConfig scene = stored;
  for (const std::string& a : sets) scene.set(a);
  const std::vector<std::string> diff = fixedKeyDifferences(stored, scene);
  if (!diff.empty())
    throw ConfigError("resume: physics settings cannot change on resume (only output.*, stop.*, checkpoint.* and "
                      "run.threads may): " + joined(diff, "; "));
  const auto max_steps = static_cast<std::uint64_t>(scene.integer("stop.max_steps"));
  if (max_steps > 0 && max_steps < ck.world.step)
    throw ConfigError("resume: stop.max_steps = " + std::to_string(max_steps) + " is below the step the run has "
                      "reached, " + std::to_string(ck.world.step) + " (" + used + "); a run cannot be cut back. "
                      "Use a larger value or 0 (no limit)");
  return scene;
}

// The run file cut back to the checkpoint (`progress`'s rows and snapshots), or, when it cannot
// be read, a new one (the old file moved aside; run.problem set, progress's counts zeroed). A
// copy that cannot be written (a full disk) stops the resume with the old file untouched.
std::unique_ptr<RunFile> reopenRunFile(StoredRun& run, const SceneConfig& scene, RunProgress& progress,
                                       std::uint64_t step) {
  namespace fs = std::filesystem;
  if (run.problem.empty()) {
    try {
      requireRoomToRewrite(run.path, 0);  // the copy holds at most what the old file holds
      const std::string lost = RunFile::rebuildForResume(run.path, progress.series_rows, progress.snapshots);
      if (!lost.empty())
        std::fprintf(stderr, "rods: warning: %s was damaged by the interruption; not recovered: %s\n",
                     run.path.c_str(), lost.c_str());
    } catch (const RunFileUnreadable& e) {
      run.problem = e.what();
    }
    if (run.problem.empty()) return std::make_unique<RunFile>(run.path, scene);
  }
  // The simulation state is safe in the checkpoint; the damaged file keeps what it holds.
  std::string moved;
  if (fs::exists(run.path)) {
    const std::string aside = unusedName(run.path + ".damaged-step" + std::to_string(step));
    std::error_code ec;
    fs::rename(run.path, aside, ec);
    if (ec)
      throw std::runtime_error("run file " + run.path + " is unusable (" + run.problem + ") and cannot be moved "
                               "aside to " + aside + " (" + ec.message() + "); nothing was changed");
    moved = "; moved to " + aside;
  }
  std::fprintf(stderr, "rods: warning: run file unusable (%s)%s; a new run file continues from step %llu\n",
               run.problem.c_str(), moved.c_str(), static_cast<unsigned long long>(step));
  progress.series_rows = progress.snapshots = 0;
  return std::make_unique<RunFile>(run.path, scene, progress.run_id);
}

}  // namespace

DepositionResult resumeDeposition(const std::string& path, const std::vector<std::string>& sets,
                                  const DepositionOptions& opt) {
  const std::string run_dir = runDirOf(path);
  const RunLock lock(run_dir, "resume");  // before reading anything: a live run may be writing
  std::vector<std::string> candidates = {path};
  if (std::filesystem::is_directory(path)) {
    candidates = CheckpointFolder(run_dir).newestFirst();
    if (candidates.empty())
      throw ConfigError("resume: '" + path + "' holds no checkpoints (looked for " + path + "/checkpoints/step_*.h5)");
  }
  StoredRun run = readStoredRun(run_dir + "/run.h5");
  std::string used;
  Checkpoint ck = newestUsableCheckpoint(candidates, run, path, used);
  const SceneConfig scene = resumedScene(ck, used, sets);
  const DepositionSpec spec = DepositionSpec::from(scene);

  // A finished run (its final state is this checkpoint's) continues only if a stop setting now
  // lets it; otherwise nothing is touched.
  if (!run.final_hash.empty() && run.final_hash == hex64(stateHash(ck.world, ck.contacts))) {
    if (const std::string why = spec.loopSettings().stop.reasonAt(ck.progress, ck.world); !why.empty()) {
      DepositionResult res;
      res.already_finished = true;
      res.settlement = run.final_settlement;
      res.stop_reason = why;
      res.checkpoint_file = used;
      res.steps = ck.world.step;
      res.sim_time = ck.world.time;
      res.inserted = ck.progress.feeder_inserted;
      res.run_file = run.path;
      return res;
    }
  }

  Session s{scene, spec, std::move(ck.world), std::move(ck.contacts), Feeder(FeedSpec{}, 0), ck.progress, run_dir};
  s.feeder = spec.feeder(s.world);
  s.feeder.restore(s.progress.feeder_inserted, s.progress.feeder_random);
  const std::unique_ptr<RunFile> out = reopenRunFile(run, scene, s.progress, s.world.step);
  if (!opt.quiet)
    std::printf("resuming from %s: step %llu, t = %.4f s, %d of %d rods inserted\n", used.c_str(),
                static_cast<unsigned long long>(s.world.step), s.world.time, s.progress.feeder_inserted,
                spec.count);
  return continueRun(s, *out, opt, !run.problem.empty());
}

}  // namespace rods