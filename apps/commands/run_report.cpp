#include "run_report.hpp"

#include <algorithm>
#include <cstdio>

namespace rods {

int reportRun(const DepositionResult& r, const std::string& run) {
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

}  // namespace rods
