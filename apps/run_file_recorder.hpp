#pragma once
// The deposition loop's run file: its series rows, snapshots and final state (io/run_file.hpp).
#include "deposition_observer.hpp"
#include "run_file.hpp"

namespace rods {

class RunFileRecorder final : public DepositionObserver {
 public:
  // `feed_rate_requested`: feed.rate, recorded beside the rate achieved.
  RunFileRecorder(RunFile& out, double feed_rate_requested) : out_(out), feed_rate_requested_(feed_rate_requested) {}
  void started(const World& w, const ContactList&, const RunProgress&, bool fresh) override {
    if (fresh) out_.writeSnapshot(w);
  }
  void seriesRow(const SeriesRow& row) override { out_.appendSeries(row); }
  void snapshotDue(const World& w) override { out_.writeSnapshot(w); }
  void finished(const World& w, const ContactList& contacts, const RunProgress& pr, const LoopOutcome& end) override {
    if (end.kind != LoopOutcome::Kind::Stopped) return;
    out_.writeFinal(w, contacts, end.reason, pr.wall_seconds, end.settlement);
    out_.setFeedRate(feed_rate_requested_, end.feed_rate);
  }

 private:
  RunFile& out_;
  double feed_rate_requested_;
};

}  // namespace rods
