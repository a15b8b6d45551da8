#pragma once
// SIGINT and SIGTERM as requests to stop: while a StopSignals lives, the first of them is recorded
// (the long loops poll it and stop cleanly at a safe point: a deposition checkpoints, an analysis
// leaves the run file as it was); a second one gets the default action, which is safe since every
// file is replaced only by a finished copy.
#include <stdexcept>
#include <string>

namespace rods {

class StopSignals {
 public:
  StopSignals();
  ~StopSignals();
  StopSignals(const StopSignals&) = delete;
  StopSignals& operator=(const StopSignals&) = delete;
  // The signal received (0: none yet).
  int received() const;
};

// The signal received by the innermost live StopSignals, or 0 (none, or no StopSignals alive).
int stopRequested();

// A long computation gave up because a stop signal came; nothing was written.
struct Interrupted : std::runtime_error {
  explicit Interrupted(int sig, const std::string& what) : std::runtime_error(what), signal(sig) {}
  int signal;
};

}  // namespace rods
