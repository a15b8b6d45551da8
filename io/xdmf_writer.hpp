#pragma once
// XDMF (version 2.0) index of a run file, so that a run opens in ParaView (its "XDMF Reader") as
// what it is: rods as lines along their cores with their radius, ready for the Tube filter, the
// walls, and the final contact network. Layout of the referenced datasets: docs/output.md.
//
// Grids, with G a snapshot's group (a leading '/' is added when missing), n its particle count
// and P the rows of G/core/points:
//   "particles"  temporal collection, one grid per snapshot with particles:
//     Topology Mixed, n cells   <- G/core/cells (uint32: a rod "2 2 i j", a disk "1 1 i",
//                                  a polygon "3 m i ...")
//     Geometry XY               <- G/core/points (P x 2, float32)
//     Node attribute  radius    <- G/core/radius (P, float32): the Tube filter's radius
//     Cell attributes orientation <- G/core/orientation (n, float32, theta in [0, pi)),
//                     theta, omega, aspect_ratio, id, velocity (2-column Matrix) <- G/...
//     A snapshot without core/ (older run files) is a Polyvertex of its n centres with
//     the same G/... attributes as Node data. Snapshots with no particles are left out: the
//     XDMF 2 reader cannot read an empty grid.
//   "walls"      one grid without time (shown at every time step): Mixed cells, points and
//                radius from W/core/... of the walls' group W.
//   "contacts"   the final contact network, one grid without time: 3-node polylines (centre of
//                a, contact point, centre of b) <- C/network_cells, C/network_points (3m x 2);
//                cell attributes normal_force, tangential_force, cohesive (uint8), overlap,
//                a, b (ids) and force (2-column Matrix) <- C/...
#include <cstddef>
#include <string>
#include <vector>

namespace rods {

struct XdmfSnapshot {
  std::string group;  // HDF5 group holding the snapshot's datasets, e.g. "/snapshots/000003"
  double time;        // simulation time shown by ParaView's time control
  std::size_t count;  // number of particles (rows) in each dataset
  // Rows of G/core/points and values in G/core/cells; 0: the group has no core/.
  std::size_t core_points = 0;
  std::size_t core_cells = 0;
};

// Fixed particles drawn at every time step; count = 0: no walls grid.
struct XdmfWalls {
  std::string group;
  std::size_t count = 0, core_points = 0, core_cells = 0;
};

// The contact network of one state; count = 0 (no contacts): no contacts grid.
struct XdmfNetwork {
  std::string group;
  std::size_t count = 0;
};

struct XdmfIndex {
  std::vector<XdmfSnapshot> snapshots;  // in time order
  XdmfWalls walls;
  XdmfNetwork contacts;
};

// Writes the index. `h5_file_name` is written as given; make it relative to the .xdmf file's
// folder so the pair can be moved together. Writes `xdmf_path + ".tmp"` and renames it over
// `xdmf_path`, so readers never see a partial file. Throws std::invalid_argument for an empty
// group name and std::runtime_error naming the path if the file cannot be written.
void writeXdmf(const std::string& xdmf_path, const std::string& h5_file_name, const XdmfIndex& index);

// Dataset paths (the part after "file:") of every HDF DataItem in an XDMF file, in file order,
// e.g. "/snapshots/000003/core/points". Throws std::runtime_error if the file cannot be read.
std::vector<std::string> xdmfReferencedDatasets(const std::string& xdmf_path);

}  // namespace rods
