#pragma once
// Checkpoints: everything a deposition needs to continue as if it had never stopped, in one HDF5
// file (layout in docs/output.md). The small object graph (model, shapes, clock, feeder and output
// bookkeeping) is a cereal portable-binary blob; the bulk arrays (every Gear value, the contact
// cache with its springs) are plain HDF5 datasets, so h5py reads them too. A 64-bit checksum over
// all of it is verified on load. Files are written to FILE.tmp, fsynced and renamed, so a crash
// at any moment leaves either the old or the new checkpoint, never a half-written one.
#include <cstdint>
#include <functional>
#include <stdexcept>
#include <string>
#include <vector>

#include "run_progress.hpp"
#include "world.hpp"

namespace rods {

// 2: RunProgress gained landed_time (format 1 files are read with landed_time = feed_end_time).
inline constexpr std::int64_t kCheckpointFormat = 3;

struct Checkpoint {
  std::string scene_toml;
  World world;
  ContactList contacts;  // the state's, key-ordered, with their springs
  RunProgress progress;
};

// A checkpoint that cannot be used; the message names the file and the problem.
struct CheckpointError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// What tests inject into checkpoint writing (production code leaves it empty).
struct CheckpointHooks {
  // Called with the file written but still open: a crash test holds it here so that its kill
  // lands mid-write.
  std::function<void()> before_close;
};

// The state is w and its contacts (the stepper's). Writes PATH.tmp (every write and the close
// checked), reopens it to check that every dataset is whole, fsyncs and renames it into place;
// throws CheckpointError (with nothing replaced) when any step fails.
void writeCheckpoint(const std::string& path, const World& w, const ContactList& contacts, const RunProgress& progress,
                     const std::string& scene_toml, const CheckpointHooks& hooks = {});
// About how many bytes the checkpoint of the state takes.
std::uint64_t checkpointBytes(const World& w, const ContactList& contacts);
// Reads and verifies format, version and checksum; throws CheckpointError.
Checkpoint readCheckpoint(const std::string& path);

// The checkpoints of a run folder: RUN_DIR/checkpoints/step_<step>.h5, the newest `keep` kept.
class CheckpointFolder {
 public:
  explicit CheckpointFolder(const std::string& run_dir, CheckpointHooks hooks = {});
  // Checks the room (CheckpointError naming it), writes the checkpoint of w.step, deletes the oldest beyond `keep` (never the new one) and
  // stale temporary files (left by a killed write); returns the path.
  std::string write(const World& w, const ContactList& contacts, const RunProgress& progress,
                    const std::string& scene_toml, int keep);
  // Checkpoint files, newest (highest step) first.
  std::vector<std::string> newestFirst() const;
  const std::string& dir() const { return dir_; }

 private:
  std::string dir_;
  CheckpointHooks hooks_;
};

}  // namespace rods
