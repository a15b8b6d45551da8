#include "progress_printer.hpp"

#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <string>

namespace rods {

namespace {

std::string clock(double seconds) {
  if (!std::isfinite(seconds) || seconds < 0) return "--:--:--";
  const long s = static_cast<long>(seconds);
  char buf[32];
  std::snprintf(buf, sizeof buf, "%02ld:%02ld:%02ld", s / 3600, (s / 60) % 60, s % 60);
  return buf;
}

}  // namespace

ProgressPrinter::ProgressPrinter(bool quiet) : quiet_(quiet), tty_(isatty(fileno(stdout))) {}

void ProgressPrinter::progress(const LoopStatus& st) {
  if (quiet_) return;
  char line[256];
  switch (st.phase) {
    case LoopStatus::Phase::Feeding: {
      const double left = double(st.count - st.inserted);
      const double eta = (left / (st.feed_rate > 0 ? st.feed_rate : st.feed_rate_requested)) / st.sim_rate;
      std::snprintf(line, sizeof line,
                    "feeding %d/%d rods at %.0f of %g rods/s (%d in flight)  t = %.3f s  %.0f steps/s  feed ETA %s  "
                    "KE/rod %.2e  max overlap/w %.1e",
                    st.inserted, st.count, st.feed_rate, st.feed_rate_requested, st.rods_in_flight, st.time,
                    st.steps_per_second, clock(eta).c_str(), st.ke, st.max_overlap);
      break;
    }
    case LoopStatus::Phase::Landing:
      std::snprintf(line, sizeof line,
                    "landing: %d of %d rods in flight  t = %.3f s (%.2f s after the last insertion, deadline %.2f s)"
                    "  %.0f steps/s  KE/rod %.2e",
                    st.rods_in_flight, st.inserted, st.time, st.since_last_insertion, st.landing_deadline,
                    st.steps_per_second, st.ke);
      break;
    case LoopStatus::Phase::Relaxing:
      std::snprintf(line, sizeof line,
                    "relaxing %d rods  t = %.3f s  %.0f steps/s  KE/rod %.2e (%.2f of %g decades)  max overlap/w %.1e",
                    st.inserted, st.time, st.steps_per_second, st.ke, st.ke_decades, st.ke_orders, st.max_overlap);
      break;
  }
  std::printf(tty_ ? "\r%s\033[K" : "%s\n", line);
  std::fflush(stdout);
}

void ProgressPrinter::feedBehind(double achieved, double requested, double time) {
  std::fprintf(stderr,
               "rods: warning: the feed is behind its schedule: %.0f rods/s of the %g requested (feed.rate) after "
               "%.2f s; the insertion band (one rod length above the insertion line) is full and rods wait for "
               "room. The feed takes longer; lower feed.rate to what the band admits\n",
               achieved, requested, time);
}

void ProgressPrinter::finished(const World&, const ContactList&, const RunProgress&, const LoopOutcome& end) {
  if (!quiet_ && tty_ && end.kind != LoopOutcome::Kind::Unstable) std::printf("\n");
}

}  // namespace rods
