#pragma once
// The deposition loop's checkpoints (OUT/checkpoints): at the loop's cadences and at the end; the
// last state that passed the guards, for the checkpoint written when one trips; and the stop,
// with a checkpoint, while a full disk still leaves room to write the run file whole.
#include <string>

#include "checkpoint.hpp"
#include "deposition_observer.hpp"
#include "run_file.hpp"

namespace rods {

class CheckpointKeeper final : public DepositionObserver {
 public:
  // `out`: the run file (flushed before each checkpoint; its row and snapshot counts go in it).
  CheckpointKeeper(const std::string& run_dir, RunFile& out, std::string scene_toml, int keep,
                   CheckpointHooks hooks = {});
  void started(const World& w, const ContactList& contacts, const RunProgress& pr, bool fresh) override;
  // Keeps the state; throws NoSpace, after a checkpoint of it, when the disk runs low.
  void goodState(const World& w, const ContactList& contacts, const RunProgress& pr, bool stopping) override;
  void checkpointDue(const World& w, const ContactList& contacts, const RunProgress& pr) override {
    write(w, contacts, pr);
  }
  // The last good state when a guard tripped, else this one.
  void finished(const World& w, const ContactList& contacts, const RunProgress& pr, const LoopOutcome& end) override;

  // The newest checkpoint written (empty: none yet).
  const std::string& lastFile() const { return last_file_; }
  // The step of the state kept as good.
  std::uint64_t goodStep() const { return good_world_.step; }

 private:
  void write(const World& w, const ContactList& contacts, const RunProgress& pr);
  // Why the run must stop for room (empty: there is enough).
  std::string lowOnRoom(const World& w, const ContactList& contacts) const;

  CheckpointFolder folder_;
  RunFile& out_;
  std::string run_dir_, scene_toml_;
  int keep_;
  std::string last_file_;
  // Copied at every series row: a guard that trips has no other way back to it. Assignment
  // reuses the copy's storage, so this is a copy of the arrays, not an allocation.
  World good_world_;
  ContactList good_contacts_;
  RunProgress good_progress_;
};

}  // namespace rods
