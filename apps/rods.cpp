// rods: the command-line program. `rods deposit SCENE.toml` runs the paper's deposition protocol;
// `rods resume RUN_DIR` continues it from a checkpoint; `rods analyze RUN.h5` measures the final
// packing; `rods info RUN.h5` summarises a run file.
#include <CLI/CLI.hpp>

#include <chrono>
#include <cmath>
#include <cstdlib>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>
#include <optional>

#include "analyze_run.hpp"
#include "campaign.hpp"
#include "campaign_status.hpp"
#include "checkpoint.hpp"
#include "deposition_run.hpp"
#include "durable_file.hpp"
#include "hdf5_file.hpp"
#include "run_file.hpp"
#include "scaling_bench.hpp"
#include "scene_config.hpp"
#include "slurm_launcher.hpp"
#include "stop_signals.hpp"
#include "test_hooks.hpp"

namespace {

// Prints the outcome; an interrupted run exits with 128 + the signal, as shells expect.
int report(const rods::DepositionResult& r, const std::string& run) {
  if (r.already_finished) {
    std::printf("%s is finished (step %llu, t = %.4f s, %d rods): %s; %snothing was changed. To continue it, raise "
                "the stop setting that ended it (for example --set stop.max_relax_time=..., stop.ke_orders=... or "
                "stop.max_steps=...)\n",
                run.c_str(), static_cast<unsigned long long>(r.steps), r.sim_time, r.inserted, r.stop_reason.c_str(),
                r.settlement.settled ? "" : (r.settlement.describe() + "; ").c_str());
    return r.settlement.settled ? 0 : rods::kExitNotSettled;
  }
  if (r.signal) {
    std::printf("interrupted (signal %d) at step %llu, t = %.4f s: checkpoint %s\n"
                "continue with: rods resume %s\n",
                r.signal, static_cast<unsigned long long>(r.steps), r.sim_time, r.checkpoint_file.c_str(), run.c_str());
    return 128 + r.signal;
  }
  std::printf("stopped: %s\n", r.stop_reason.c_str());
  if (!r.settlement.settled && r.inserted < r.count)
    std::printf("the feed stopped at %d of %d rods: the final state is a partial deposit\n", r.inserted, r.count);
  if (!r.settlement.settled)
    std::printf("NOT SETTLED: %d rods in flight, KE fell %.2f of %g decades: the final state is not a packing "
                "(raise stop.max_relax_time and continue with: rods resume %s)\n",
                r.settlement.rods_in_flight, r.settlement.ke_decades, r.settlement.ke_orders, run.c_str());
  std::printf("feed: %d of %d rods in %.3f s, %.0f rods/s (feed.rate asks %g)\n", r.inserted, r.count, r.feed_seconds,
              r.feed_rate, r.feed_rate_requested);
  std::printf("%d rods, %llu steps, %.3f s simulated in %.1f s wall (%.3g particle-steps/s on average)\n",
              r.inserted, static_cast<unsigned long long>(r.steps), r.sim_time, r.wall_seconds,
              double(r.steps) * r.inserted / 2 / std::max(r.wall_seconds, 1e-9));
  if (r.steps_run > 0)
    std::printf("candidate pairs found at %llu of the %llu steps run (the others reused them: Verlet skin %g sweep "
                "diameters)\n",
                static_cast<unsigned long long>(r.pair_findings), static_cast<unsigned long long>(r.steps_run), r.skin);
  std::printf("final KE/rod %.3e, bulk area fraction %.4f (of the final state; rods analyze measures it on the "
              "time-averaged state)\n",
              r.kinetic_energy_per_particle, r.area_fraction);
  std::printf("wrote %s, %s%s%s; checkpoint %s\n", r.run_file.c_str(), r.xdmf_file.c_str(),
              r.picture_file.empty() ? "" : ", ", r.picture_file.c_str(), r.checkpoint_file.c_str());
  return r.settlement.settled ? 0 : rods::kExitNotSettled;
}

int deposit(const std::optional<std::string>& scene_path, const std::vector<std::string>& sets, int threads,
            const std::string& out, bool quiet, const std::string& dt, bool allow_unsafe_dt, bool overwrite) {
  rods::SceneConfig scene = scene_path ? rods::SceneConfig::fromFile(*scene_path) : rods::SceneConfig();
  for (const std::string& s : sets) scene.set(s);
  rods::DepositionSpec spec = rods::DepositionSpec::from(scene);
  const rods::TimeStepAdvice advice = spec.timeStepAdvice();
  if (dt == "auto") {
    char a[64];
    if (!(advice.auto_dt >= 1e-12) || !std::isfinite(advice.auto_dt)) {
      char m[512];
      std::snprintf(m, sizeof m,
                    "--dt auto: this scene's safe time step is %.3g s (%s), too small to run; the fastest impact "
                    "comes from feed.max_speed = %g and the fall from the feed height (feed.drop_height, "
                    "feed.insert_height), the stiffest contact from model.k_n = %g and model.bond_number = %g",
                    advice.safe_dt, advice.summary().c_str(), spec.feed.max_speed, spec.params.k_n,
                    spec.bond_number);
      throw rods::ConfigError(m);
    }
    std::snprintf(a, sizeof a, "integration.dt=%.17g", advice.auto_dt);
    scene.set(a);
  } else if (!dt.empty()) {
    scene.set("integration.dt=" + dt);
  }
  spec = rods::DepositionSpec::from(scene);  // with the time step
  rods::DepositionOptions o;
  o.out_dir = out;
  o.threads = threads;
  o.quiet = quiet;
  o.allow_unsafe_dt = allow_unsafe_dt;
  o.overwrite = overwrite;
  o.checkpoint_hooks = rods::checkpointHooksFromEnvironment();
  std::printf("rods %s: deposit %d rods, d = %g, Bo = %g, mu = %g, dt = %g, feed %s at %g rods/s -> %s\n",
              rods::kRodsVersion, spec.count, spec.aspect_ratio, spec.bond_number, spec.params.mu, spec.params.dt,
              scene.text("feed.mode").c_str(), spec.feed.rate, out.c_str());
  std::printf("time step %g s (%.0f steps per contact period); %s\n", spec.params.dt, advice.period / spec.params.dt,
              advice.summary().c_str());
  std::printf("%s\n", spec.stopRuleSummary().c_str());
  if (const std::string e = spec.largeRunEstimate(); !e.empty()) std::printf("%s\n", e.c_str());
  std::fflush(stdout);
  return report(rods::runDeposition(scene, o), out);
}

int resume(const std::string& path, const std::vector<std::string>& sets, int threads, bool quiet) {
  rods::DepositionOptions o;
  o.threads = threads;
  o.quiet = quiet;
  o.checkpoint_hooks = rods::checkpointHooksFromEnvironment();
  return report(rods::resumeDeposition(path, sets, o), path);
}

// "sigma_m = .. +- .. rho g W, h_s/W = .. +- .." for a converged fit.
std::string describe(const rods::analysis::JanssenFit& fit) {
  if (!fit.converged) return "did not converge";
  char b[160];
  std::snprintf(b, sizeof b, "sigma_m = %.4g +- %.2g rho g W, h_s/W = %.3g +- %.2g", fit.sigma_m, fit.sigma_m_error,
                fit.h_s, fit.h_s_error);
  return b;
}

int analyze(const std::vector<std::string>& paths, const std::string& average, int threads) {
  rods::AveragingRequest request = rods::parseAveraging(average, threads);
  std::chrono::steady_clock::time_point started;  // of the run being analysed
  request.on_window = [&](int window, const rods::AveragingReport& r) {
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
    std::printf("  window %d: %g s (%llu steps), force balance %.2g m g (target %g), %.0f s of wall time so far\n",
                window, r.seconds, static_cast<unsigned long long>(r.steps), r.residual_median,
                rods::kAveragingTolerance, wall);
    std::fflush(stdout);
  };
  const rods::StopSignals signals;  // the averaging stops at once on SIGINT/SIGTERM, nothing written
  for (const std::string& given : paths) {
    const std::string path = std::filesystem::is_directory(given) ? given + "/run.h5" : given;
    if (request.seconds > 0) {
      std::printf("%s: averaging the final state over %g s (Hann window)%s...\n", path.c_str(), request.seconds,
                  request.automatic ? ", doubling until the averaged network balances" : "");
      std::fflush(stdout);
    }
    started = std::chrono::steady_clock::now();
    if (const int sig = signals.received())
      throw rods::Interrupted(sig, "stopped before " + path + "; the runs before it are analysed");
    const rods::AnalyzeSummary s = rods::analyzeRunFile(path, {}, request);
    if (!s.not_settled.empty())
      std::fprintf(stderr, "rods: warning: %s did not settle (%s): its measurements describe a deposit still in "
                   "motion\n", path.c_str(), s.not_settled.c_str());
    if (s.averaged)
      std::printf("  last window %g s (%llu steps; %d window(s), %g s simulated); KE/rod %.2e -> %.2e; force "
                  "balance, median over rods of |sum F + m g|: %.2g m g instantaneous, %.2g m g averaged (90th "
                  "percentile %.2g m g); rods moved %.2g w (median) from the final state\n",
                  s.averaging.seconds, static_cast<unsigned long long>(s.averaging.steps), s.averaging.windows,
                  s.averaging.total_seconds, s.averaging.ke_start, s.averaging.ke_end,
                  s.averaging.residual_start_median, s.averaging.residual_median, s.averaging.residual_p90,
                  s.averaging.displacement_median);
    std::printf("%s: %d rods, d = %g, Bo = %g: bulk area fraction %.4f; Janssen fit of the RVE pressure: %s; "
                "of the vertical load: %s; wrote /analysis and %s/*.csv\n",
                path.c_str(), s.rods, s.aspect_ratio, s.bond_number, s.bulk_fraction, describe(s.janssen).c_str(),
                describe(s.janssen_load).c_str(), s.csv_dir.c_str());
  }
  return 0;
}

// A checkpoint file: what it holds and how to continue from it.
int checkpointInfo(const rods::h5::File& f, const std::string& path) {
  std::printf("%s: rods checkpoint (format %lld) written by rods %s, run id %s\n", path.c_str(),
              static_cast<long long>(f.attributeInt("/", "format_version")), f.attributeText("/", "rods_version").c_str(),
              f.attributeText("/", "run_id").c_str());
  std::printf("step %lld, t = %g s, %lld particles (walls included), %lld feature contacts, state hash %s\n",
              static_cast<long long>(f.attributeInt("/", "step")), f.attributeReal("/", "time"),
              static_cast<long long>(f.attributeInt("/", "particles")),
              static_cast<long long>(f.attributeInt("/", "contacts")), f.attributeText("/", "state_hash").c_str());
  std::printf("continue from it with: rods resume %s\nscene:\n%s", path.c_str(),
              f.attributeText("/", "scene_toml").c_str());
  return 0;
}

int info(const std::string& path) {
  if (!std::filesystem::is_regular_file(path))
    throw rods::ConfigError("rods info: '" + path + "' is not a file (give a run file, RUN/run.h5, or a checkpoint)");
  std::unique_ptr<rods::h5::File> file;
  try {
    file = std::make_unique<rods::h5::File>(path, rods::h5::File::ReadOnly);
  } catch (const std::exception& e) {
    throw rods::ConfigError(std::string("rods info: ") + e.what());
  }
  const rods::h5::File& f = *file;
  const auto textOr = [&](const char* name) {
    try {
      return f.attributeText("/", name);
    } catch (const std::exception&) {
      return std::string();
    }
  };
  if (textOr("format") == "rods-checkpoint") return checkpointInfo(f, path);
  if (textOr("program") != "rods")
    throw rods::ConfigError("rods info: '" + path + "' is an HDF5 file but not a rods run file or checkpoint");
  std::printf("%s: %s %s, created %s\n", path.c_str(), f.attributeText("/", "program").c_str(),
              f.attributeText("/", "version").c_str(), f.attributeText("/", "created").c_str());
  const auto snaps = f.exists("/snapshots") ? f.children("/snapshots") : std::vector<std::string>{};
  std::printf("snapshots: %zu", snaps.size());
  if (!snaps.empty())
    std::printf(" (t = %g .. %g s)", f.attributeReal("/snapshots/" + snaps.front(), "time"),
                f.attributeReal("/snapshots/" + snaps.back(), "time"));
  std::printf("\nseries rows: %zu\n", f.exists("/series/time") ? f.length("/series/time") : 0);
  if (f.exists("/final")) {
    std::printf("final: %lld rods at t = %g s, %zu feature contacts, stopped: %s, wall %.1f s\n",
                static_cast<long long>(f.attributeInt("/final", "count")), f.attributeReal("/final", "time"),
                f.length("/final/contacts/key"), f.attributeText("/final", "stop_reason").c_str(),
                f.attributeReal("/final", "wall_seconds"));
    try {
      std::printf("final step %lld, state hash %s\n", static_cast<long long>(f.attributeInt("/final", "step")),
                  f.attributeText("/final", "state_hash").c_str());
    } catch (const std::exception&) {
      // files written before 0.3.0 have no state hash
    }
  } else {
    std::printf("final: none (the run did not finish)\n");
  }
  std::printf("scene:\n%s", f.attributeText("/", "scene_toml").c_str());
  return 0;
}

// Runs a command and maps its failure to the exit status: 2 bad input or a busy folder, 3 no
// usable checkpoint, 4 a guard stopped the run, 128 + signal interrupted, 1 anything else (5, a
// run that did not settle, comes from report()).
template <class Command>
int run(const Command& command) {
  const auto error = [](const std::exception& e, int status) {
    std::cerr << "rods: error: " << e.what() << "\n";
    return status;
  };
  try {
    return command();
  } catch (const rods::Interrupted& e) {
    std::cerr << "rods: interrupted (signal " << e.signal << "): " << e.what() << "\n";
    return 128 + e.signal;
  } catch (const rods::RunUnstable& e) {
    return error(e, 4);
  } catch (const rods::CheckpointError& e) {
    return error(e, 3);
  } catch (const rods::ConfigError& e) {
    return error(e, 2);
  } catch (const std::exception& e) {
    return error(e, 1);
  }
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"rods: 2D DEM of cohesive elongated grains (Hidalgo, Kadau, Kanzaki & Herrmann)"};
  app.require_subcommand(1);

  std::string scene_path, out = "out";
  bool overwrite = false;
  std::vector<std::string> sets;
  int threads = -1;
  bool print_defaults = false, quiet = false, allow_unsafe_dt = false;
  std::string dt;
  CLI::App* dep = app.add_subcommand("deposit", "deposit rods into the paper's box from a scene file");
  dep->add_option("scene", scene_path, "scene file (TOML); omitted: all defaults");
  dep->add_option("--set", sets, "override a scene key: section.key=value (repeatable)");
  dep->add_option("--threads", threads, "worker threads (0: all cores; default: the scene's run.threads)")
      ->check(CLI::Range(0, 4096));
  dep->add_option("--out", out, "output folder (created)")->capture_default_str();
  dep->add_flag("--print-defaults", print_defaults, "print a complete annotated scene file and exit");
  dep->add_flag("--quiet", quiet, "no progress lines");
  dep->add_option("--dt", dt, "time step in s, or 'auto': the safe step of this scene rounded down to 1, 2 or 5 x 10^k");
  dep->add_flag("--allow-unsafe-dt", allow_unsafe_dt, "run even if the time step is above the safe one");
  dep->add_flag("--overwrite", overwrite, "delete the run the output folder holds first (otherwise deposit refuses)");

  std::string resume_path;
  std::vector<std::string> resume_sets;
  int resume_threads = -1;
  bool resume_quiet = false;
  CLI::App* res = app.add_subcommand("resume", "continue an interrupted (or finished) run from its newest good checkpoint");
  res->add_option("run", resume_path, "run folder (its checkpoints/) or one checkpoint file")->required();
  res->add_option("--set", resume_sets, "change an output, stop or checkpoint key: section.key=value (repeatable)");
  res->add_option("--threads", resume_threads, "worker threads (0: all cores; default: the scene's run.threads)")
      ->check(CLI::Range(0, 4096));
  res->add_flag("--quiet", resume_quiet, "no progress lines");

  std::vector<std::string> analyze_paths;
  CLI::App* ana = app.add_subcommand("analyze", "the paper's measurements of finished runs: /analysis in run.h5 and CSV files");
  ana->add_option("runs", analyze_paths, "run files or run folders")->required();
  std::string analyze_average = "auto";
  int analyze_threads = 0;
  ana->add_option("--average", analyze_average,
                  "continue the final state (its checkpoint) and analyse its time average: auto (windows of "
                  "0.2 s, doubling up to 1.6 s until the averaged network balances to 0.05 m g per rod), "
                  "SECONDS (one window), stored (the averaged packing an earlier analysis kept in "
                  "/averaged_packing: new measurements without simulating), or 0 (analyse /final as it is)")
      ->capture_default_str();
  ana->add_option("--threads", analyze_threads, "worker threads for the averaging (0: all cores)")
      ->check(CLI::Range(0, 4096));

  std::string campaign_path;
  bool campaign_dry = false, campaign_quiet = false;
  CLI::App* cam = app.add_subcommand("campaign", "a grid of depositions (d x Bo x seeds), resumable, then summary and figures");
  cam->add_option("file", campaign_path, "campaign file (TOML)")->required();
  cam->add_flag("--dry-run", campaign_dry, "print the runs and their commands only");
  cam->add_flag("--quiet", campaign_quiet, "no per-run start/finish lines");
  bool campaign_reanalyze = false;
  cam->add_flag("--reanalyze", campaign_reanalyze,
                "analyse finished runs again (from their stored averaged packing where they have one)");
  std::string campaign_scheduler = "local";
  cam->add_option("--scheduler", campaign_scheduler,
                  "local: the runs as child processes here; slurm: a Slurm job array script per campaign "
                  "(OUT/slurm/), one task per run, checkpointing before its time limit and requeued")
      ->check(CLI::IsMember({"local", "slurm"}))
      ->capture_default_str();
  bool campaign_submit = false;
  cam->add_flag("--submit", campaign_submit, "with --scheduler slurm: submit the scripts (sbatch) and print the job ids");
  rods::SlurmOptions slurm_opt;
  cam->add_option("--sbatch-option", slurm_opt.sbatch_options,
                  "with --scheduler slurm: an extra sbatch option for the jobs, written as "
                  "--sbatch-option=--time=12:00:00 (repeatable)");
  cam->add_option("--signal-before", slurm_opt.signal_seconds,
                  "with --scheduler slurm: seconds before a task's time limit at which it checkpoints and requeues")
      ->capture_default_str()
      ->check(CLI::Range(1, 65535));
  bool campaign_status = false, campaign_summary = false;
  std::string campaign_run;
  auto* status_flag = cam->add_flag("--status", campaign_status,
                                    "print what each run is doing: done, running, waiting, stopped, failed, not started");
  auto* run_opt = cam->add_option("--run", campaign_run,
                                  "run one run of the campaign in the foreground (deposit or resume, then analyze), "
                                  "as a Slurm task does");
  auto* summary_flag = cam->add_flag("--summary", campaign_summary,
                                     "only the summary and figures of the runs analysed so far (the Slurm job after the array)");
  status_flag->excludes(run_opt)->excludes(summary_flag);
  run_opt->excludes(summary_flag);

  rods::ScalingBenchOptions bench_opt;
  std::string bench_json;
  bool bench_quiet = false;
  CLI::App* ben = app.add_subcommand("bench", "the step's speed on a settled bed at 1, 2, 4, ... threads (scaling)");
  ben->add_option("--n", bench_opt.count, "rods in the bed")->capture_default_str()->check(CLI::Range(1, 10000000));
  ben->add_option("--d", bench_opt.aspect_ratio, "aspect ratio")->capture_default_str()->check(CLI::Range(1.0, 50.0));
  ben->add_option("--bo", bench_opt.bond_number, "Bond number")->capture_default_str()->check(CLI::NonNegativeNumber);
  ben->add_option("--threads", bench_opt.threads, "thread counts, comma-separated (default: 1, 2, 4, ... up to the cores)")
      ->delimiter(',')
      ->check(CLI::Range(1, 4096));
  ben->add_option("--seconds", bench_opt.seconds, "timed seconds per thread count")
      ->capture_default_str()
      ->check(CLI::Range(0.001, 3600.0));
  ben->add_option("--json", bench_json, "also write the results as JSON to this file");
  ben->add_option("--cache", bench_opt.cache_dir, "folder of the cached beds (default: $RODS_BED_CACHE or ~/.cache/rods/beds)");
  ben->add_flag("--quiet", bench_quiet, "no progress lines");

  std::string info_path;
  CLI::App* inf = app.add_subcommand("info", "summarise a run file");
  inf->add_option("file", info_path, "run file (HDF5)")->required();

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);  // prints the help or the error
    return code == 0 ? 0 : 2;      // every usage error: 2, like a bad scene
  }
  const int code = run([&] {
    if (*dep) {
      if (print_defaults) {
        std::fputs(rods::annotatedDefaults().c_str(), stdout);
        return 0;
      }
      std::optional<std::string> scene;
      if (dep->count("scene")) scene = scene_path;
      return deposit(scene, sets, threads, out, quiet, dt, allow_unsafe_dt, overwrite);
    }
    if (*res) return resume(resume_path, resume_sets, resume_threads, resume_quiet);
    if (*ana) return analyze(analyze_paths, analyze_average, analyze_threads);
    if (*cam) {
      const std::string self = std::filesystem::canonical("/proc/self/exe").string();
      if (campaign_scheduler != "slurm")
        for (const char* o : {"--submit", "--sbatch-option", "--signal-before"})
          if (cam->count(o)) throw rods::ConfigError(std::string(o) + ": only with --scheduler slurm");
      if (campaign_status) return rods::printCampaignStatus(campaign_path);
      if (cam->count("--run")) return rods::runCampaignRun(campaign_path, campaign_run, self);
      if (campaign_summary) return rods::summarizeCampaign(campaign_path, self);
      if (campaign_scheduler == "slurm") {
        if (campaign_dry || campaign_reanalyze)
          throw rods::ConfigError("--scheduler slurm: --dry-run and --reanalyze are for the local campaign (without "
                                  "--submit the scripts are only written, for you to read and submit)");
        return rods::launchOnSlurm(campaign_path, self, slurm_opt, campaign_submit);
      }
      return rods::runCampaign(campaign_path, self, {campaign_quiet, campaign_dry, campaign_reanalyze});
    }
    if (*inf) return info(info_path);
    if (*ben) {
      bench_opt.progress = !bench_quiet;
      const rods::ScalingResult r = rods::runScalingBench(bench_opt);
      std::fputs(rods::scalingTable(r).c_str(), stdout);
      if (!bench_json.empty()) {
        rods::writeFileAtomically(bench_json, rods::scalingJson(r));
        std::printf("wrote %s\n", bench_json.c_str());
      }
      return 0;
    }
    return 0;
  });
  return code;
}
