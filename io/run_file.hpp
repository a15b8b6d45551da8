#pragma once
// The HDF5 file of one deposition run (layout in docs/output.md):
//   /                 attrs: program, version, created; scene_toml (the effective scene)
//   /scene            attrs: every scene parameter
//   /snapshots/NNNNNN attrs time, step, count; position (n x 2), velocity (n x 2), theta, omega,
//                     aspect_ratio (n), id (n, uint32)
//   /series/<name>    1D extendible: time, inserted, kinetic_energy, contacts, max_overlap,
//                     steps_per_second
//   /final            the last state (as a snapshot) plus /final/contacts: key, a, b (ids),
//                     normal (n x 2), point (n x 2), overlap, force (n x 2)
#include <string>
#include <vector>

#include "hdf5_file.hpp"
#include "scene_config.hpp"
#include "world.hpp"
#include "xdmf_writer.hpp"

namespace rods {

inline constexpr const char* kRodsVersion = "0.2.0";

struct SeriesRow {
  double time, inserted, kinetic_energy, contacts, max_overlap, steps_per_second;
};

class RunFile {
 public:
  // Creates (truncates) the file and writes the scene.
  RunFile(const std::string& path, const SceneConfig& scene);
  void writeSnapshot(const World& w);
  void appendSeries(const SeriesRow& row);
  // The final state with its contacts (world.contacts must be current) and the stop reason.
  void writeFinal(const World& w, const std::string& stop_reason, double wall_seconds);
  void flush() { file_.flush(); }
  const std::vector<XdmfSnapshot>& snapshots() const { return snapshots_; }
  const std::string& path() const { return file_.path(); }

 private:
  void writeParticles(const World& w, const std::string& group);
  h5::File file_;
  std::vector<XdmfSnapshot> snapshots_;
};

}  // namespace rods
