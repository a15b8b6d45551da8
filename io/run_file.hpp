#pragma once
// The HDF5 file of one deposition run (layout in docs/output.md):
//   /                 attrs: program, version, created, run_id; scene_toml (the effective scene)
//   /scene            attrs: every scene parameter
//   /snapshots/NNNNNN attrs time, step, count; position (n x 2), velocity (n x 2), theta, omega,
//                     aspect_ratio (n), id (n, uint32); core/ points, radius, cells,
//                     orientation: the cores for viewers (core_geometry.hpp, run.xmf)
//   /series/<name>    1D extendible: time, inserted, kinetic_energy, contacts, max_overlap,
//                     steps_per_second [, coordination, kinetic_rotational with output.in_situ]
//   /final            the last state (as a snapshot; attrs stop_reason, wall_seconds, state_hash) plus /final/contacts: key, a, b (ids),
//                     normal (n x 2), point (n x 2), overlap, force (n x 2), and the network
//                     as lines (contact_network.hpp); /final/walls: endpoints, radius, core/
#include <cstdint>
#include <functional>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "core_geometry.hpp"
#include "hdf5_file.hpp"
#include "rods_version.hpp"
#include "scene_config.hpp"
#include "series_row.hpp"
#include "settlement.hpp"
#include "world.hpp"
#include "xdmf_writer.hpp"

namespace rods {

// /final's settlement in a run file (attributes settled, rods_in_flight, ke_decades and
// ke_orders); runs before rods 0.6.0 do not record one: settled.
Settlement readSettlement(const h5::File& run_file);

// The exit status of `rods deposit` / `rods resume` for a run that ran to its stop unsettled.
inline constexpr int kExitNotSettled = 5;

// An existing run file that HDF5 cannot open (killed mid-write, truncated, not HDF5).
struct RunFileUnreadable : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// Whether the file at `path` has that group; a missing or damaged file (a killed run) has none.
bool runFileHasGroup(const std::string& path, const std::string& group);

// `base` if no file has that name, else the first free `base.2`, `base.3`, ...
std::string unusedName(const std::string& base);

// Throws NoSpace unless a copy of the run file plus `extra_bytes` fits beside it.
void requireRoomToRewrite(const std::string& path, std::uint64_t extra_bytes);

class RunFile {
 public:
  // Creates (truncates) the file and writes the scene and the run's id.
  RunFile(const std::string& path, const SceneConfig& scene, const std::string& run_id);
  // Reopens the file of a resumed run (after rebuildForResume). The scene, possibly with new
  // output or stop settings, replaces the stored one.
  RunFile(const std::string& path, const SceneConfig& scene);
  // Cuts the file of a resumed run back to its checkpoint: copies the first `series_rows` series
  // rows and `snapshots` snapshots into a fresh file that replaces it (what came after the
  // checkpoint is written again by the resumed run). A file killed mid-write may have damaged
  // metadata, so nothing is modified in place: the copy is written next to it, checked (every
  // write, the close, its row and snapshot counts), fsynced and only then renamed over it.
  // Returns what could not be copied (empty: all of it; otherwise the old file is kept as
  // PATH.damaged, or PATH.damaged.2, ... if that name is taken: earlier ones are never replaced). Throws RunFileUnreadable if the old file cannot be opened at all, NoSpace or
  // std::runtime_error when the copy cannot be written (then the old file is untouched). The
  // caller checks the room first (requireRoom: the copy takes at most the old file's size).
  static std::string rebuildForResume(const std::string& path, std::size_t series_rows, std::size_t snapshots);
  // Replaces top-level groups of a closed run file without editing it in place: a new file gets
  // every root attribute and every top-level object except `replaced`, `write` adds the new
  // groups, the close is checked, `verify` inspects the reopened copy (throw to reject it), and
  // only a copy that passed is fsynced and renamed over the old file. On any error the old file
  // is untouched (a kill leaves PATH.rewrite, removed by the next rewrite). The caller checks the
  // room first (requireRoomToRewrite).
  static void rewriteGroups(const std::string& path, const std::vector<std::string>& replaced,
                            const std::function<void(h5::File&)>& write,
                            const std::function<void(const h5::File&)>& verify);
  void writeSnapshot(const World& w);
  // Rows are buffered and written with the next snapshot, flush or final state.
  void appendSeries(const SeriesRow& row);
  // The final state (the World and its contacts) and the stop reason.
  void writeFinal(const World& w, const ContactList& contacts, const std::string& stop_reason, double wall_seconds,
                  const Settlement& settlement);
  // The feed rate asked for and the one achieved (rods per simulated second): attributes
  // feed_rate_requested and feed_rate_achieved of /final.
  void setFeedRate(double requested, double achieved);
  void flush();
  // Tests only: runs inside every flush, after the buffered rows and snapshots are written and
  // before HDF5 writes its index of them (a kill there is the worst moment for the file).
  void setFlushHook(std::function<void()> hook) { flush_hook_ = std::move(hook); }
  // Writes what is buffered and closes the file, checking every step; throws naming the problem.
  void close();
  // Records why a guard stopped the run (root attribute `unstable`) and flushes.
  void markUnstable(const std::string& diagnostic);
  std::size_t seriesRows() const { return series_rows_ + pending_.size(); }
  const std::vector<XdmfSnapshot>& snapshots() const { return snapshots_; }
  // What run.xmf shows: the snapshots, then (once writeFinal ran) the final state, the walls and
  // the final contact network.
  XdmfIndex xdmfIndex() const;
  const std::string& path() const { return file_.path(); }

 private:
  XdmfSnapshot writeParticles(const World& w, const std::string& group);
  void writeCores(const CoreGeometry& core, const std::string& group);
  void writeScene(const SceneConfig& scene);
  void writePendingSeries();
  // The parts of writeFinal, in the order they are written: /final's attributes (stop reason,
  // settlement, wall seconds, state hash), /final/contacts, the network beside them, /final/walls.
  void writeFinalAttributes(const World& w, const ContactList& contacts, const std::string& stop_reason,
                            double wall_seconds, const Settlement& settlement);
  void writeFinalContacts(const ContactList& contacts);
  void writeFinalNetwork(const World& w, const ContactList& contacts);
  void writeFinalWalls(const World& w);
  h5::File file_;
  std::vector<XdmfSnapshot> snapshots_;
  std::optional<XdmfSnapshot> final_;  // written by writeFinal
  XdmfWalls walls_;
  XdmfNetwork network_;
  bool in_situ_ = false;            // the in-situ series columns exist
  std::size_t series_rows_ = 0;     // rows in the file
  std::vector<SeriesRow> pending_;  // rows not written yet
  std::function<void()> flush_hook_;
};

}  // namespace rods
