#pragma once
// The deposition loop on the terminal: a progress line per progress interval (rewritten in place
// on a terminal, one per line otherwise) and the warning that the feed is behind its schedule.
#include "deposition_observer.hpp"

namespace rods {

class ProgressPrinter final : public DepositionObserver {
 public:
  // `quiet`: no progress lines (warnings still go to stderr).
  explicit ProgressPrinter(bool quiet);
  void progress(const LoopStatus& st) override;
  void feedBehind(double achieved, double requested, double time) override;
  void finished(const World&, const ContactList&, const RunProgress&, const LoopOutcome& end) override;

 private:
  bool quiet_, tty_;
};

}  // namespace rods
