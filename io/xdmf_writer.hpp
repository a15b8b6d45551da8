#pragma once
// XDMF (version 2.0, read by ParaView's XDMF and Xdmf3 readers and by VisIt) index of particle
// snapshots stored in an HDF5 file, so a run opens in ParaView as one time series of points.
//
// For each snapshot, with G the group name (a leading '/' is added when missing) and N = count,
// the file references exactly these HDF5 datasets of `h5_file_name`:
//   G/position      N x 2  float64   -> Geometry XY
//   G/velocity      N x 2  float64   -> Attribute "velocity", AttributeType Matrix (XDMF vectors
//                                       need 3 components; a 2-column matrix shows as a
//                                       2-component array)
//   G/theta         N      float64   -> Attribute "theta"
//   G/omega         N      float64   -> Attribute "omega"
//   G/aspect_ratio  N      float64   -> Attribute "aspect_ratio"
//   G/id            N      uint32    -> Attribute "id"
// All attributes are node-centred on a Polyvertex topology of N points.
#include <cstddef>
#include <string>
#include <vector>

namespace rods {

struct XdmfSnapshot {
  std::string group;  // HDF5 group holding the snapshot's datasets, e.g. "/step_00001000"
  double time;        // simulation time shown by ParaView's time control
  std::size_t count;  // number of particles (rows) in each dataset
};

// Writes a temporal collection with one uniform grid per snapshot, in the given order.
// `h5_file_name` is written as given; make it relative to the .xdmf file's folder so the pair
// can be moved together. Writes `xdmf_path + ".tmp"` and renames it over `xdmf_path`, so readers
// never see a partial file. Throws std::invalid_argument for an empty group name and
// std::runtime_error naming the path if the file cannot be written.
void writeXdmf(const std::string& xdmf_path, const std::string& h5_file_name,
               const std::vector<XdmfSnapshot>& snapshots);

// Dataset paths (the part after "file:") of every HDF DataItem in an XDMF file, in file order,
// e.g. "/step_00001000/position". Throws std::runtime_error if the file cannot be read.
std::vector<std::string> xdmfReferencedDatasets(const std::string& xdmf_path);

}  // namespace rods
