#include "checkpoint_keeper.hpp"

#include <filesystem>

#include "durable_file.hpp"

namespace rods {

CheckpointKeeper::CheckpointKeeper(const std::string& run_dir, RunFile& out, std::string scene_toml, int keep,
                                   CheckpointHooks hooks)
    : folder_(run_dir, std::move(hooks)),
      out_(out),
      run_dir_(run_dir),
      scene_toml_(std::move(scene_toml)),
      keep_(keep) {}

void CheckpointKeeper::started(const World& w, const ContactList& contacts, const RunProgress& pr, bool) {
  good_world_ = w;
  good_contacts_ = contacts;
  good_progress_ = pr;
  good_progress_.series_rows = out_.seriesRows();
  good_progress_.snapshots = out_.snapshots().size();
}

void CheckpointKeeper::goodState(const World& w, const ContactList& contacts, const RunProgress& pr, bool stopping) {
  started(w, contacts, pr, false);
  if (stopping) return;
  if (const std::string why = lowOnRoom(w, contacts); !why.empty()) {
    write(w, contacts, pr);  // while it still fits: the run file stays whole, the run resumes from here
    throw NoSpace(why + "; stopped at step " + std::to_string(w.step) + " with checkpoint " + last_file_ +
                  ". Free some space (or raise the limit), then: rods resume " + run_dir_);
  }
}

void CheckpointKeeper::finished(const World& w, const ContactList& contacts, const RunProgress& pr,
                                const LoopOutcome& end) {
  if (end.kind != LoopOutcome::Kind::Unstable) {
    write(w, contacts, pr);  // the end, or the interruption
    return;
  }
  good_progress_.wall_seconds = pr.wall_seconds;
  last_file_ = folder_.write(good_world_, good_contacts_, good_progress_, scene_toml_, keep_);
}

void CheckpointKeeper::write(const World& w, const ContactList& contacts, const RunProgress& pr) {
  out_.flush();
  RunProgress counted = pr;
  counted.series_rows = out_.seriesRows();
  counted.snapshots = out_.snapshots().size();
  last_file_ = folder_.write(w, contacts, counted, scene_toml_, keep_);
}

// A run file written on a full disk is damaged (HDF5 leaves half-written metadata), so the run
// stops while a snapshot, the series and two checkpoints still fit beside it.
std::string CheckpointKeeper::lowOnRoom(const World& w, const ContactList& contacts) const {
  const std::uint64_t snapshot = 64 * std::uint64_t(w.particles.size()) + 65536, margin = 262144;
  const std::uint64_t checkpoint_size = checkpointBytes(w, contacts);
  const std::uint64_t needed = 2 * checkpoint_size + snapshot + margin;
  const std::uint64_t free = freeSpace(run_dir_);
  if (free < needed)
    return "the disk holding " + run_dir_ + " is nearly full: " + megabytes(free) + " free, less than the " +
           megabytes(needed) + " the run needs to keep writing safely";
  // A file size limit (ulimit -f) caps each file: the run file must still grow by a snapshot.
  const std::uint64_t limit = fileSizeLimit();
  std::error_code ec;
  const std::uint64_t run_size = std::filesystem::file_size(out_.path(), ec);
  if (limit != UINT64_MAX && (run_size + snapshot + margin > limit || checkpoint_size + margin > limit))
    return "the run file " + out_.path() + " (" + megabytes(run_size) + ") is near this process's file size "
           "limit (ulimit -f) of " + megabytes(limit);
  return {};
}

}  // namespace rods
