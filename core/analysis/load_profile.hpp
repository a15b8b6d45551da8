#pragma once
// The vertical load a packing carries across horizontal lines, measured without stress
// averaging: Janssen's own quantity, and one that locked-in self-stresses cannot pollute.
//
// Split the rods by a line y = y_k: the set U of rods whose centre lies above it. In static
// equilibrium the forces on U balance:
//   T(y_k) + S(y_k) = G(y_k),
// T = sum of F_y over contacts between a rod of U and a rod below (the force on the U side),
// S = sum of F_y over wall contacts on rods of U (the side walls' frictional support; the lines
//     stay high enough above the floor that no rod of U touches it),
// G = the weight of U. Each contact force enters T once, with its own sign, so the large
// opposing forces of a cohesive network (F_c ~ 1e4 m g pulling, Hertz pushing back) cancel
// exactly instead of being weighted by branch lengths as in sigma_RVE, where a self-stress that
// carries no load still shows up. T / W is the mean vertical normal stress on the line.
// Stresses are in units of rho g W (stressUnit()); depth x = (y_top - y_k) / W.
//
// The walls' own load profile, per band between consecutive lines (contact points in the band,
// both side walls, divided by 2 x band height): the mean wall normal stress sigma_w (compression
// positive: a cohesive contact pulling on the wall counts negative) and the mean wall shear tau_w
// (upward force on the rods positive). Janssen's ratio K = sigma_w /
// (T / W) and the mobilised wall friction tau_w / sigma_w follow from these.
#include <vector>

#include "packing.hpp"

namespace rods::analysis {

struct LoadProfile {
  double y_top = 0, spacing = 0;
  // One entry per line, top first: lines at depth k * spacing, k = 1, 2, ..., while the line lies
  // more than half the longest rod's length above the floor (so S holds no floor contacts).
  std::vector<double> depth;            // x = h / W of the line
  std::vector<double> vertical_stress;  // T / W
  std::vector<double> weight;           // G / W
  std::vector<double> wall_support;     // S / W
  std::vector<int> rods_above;
  // One entry per band, top first: band k lies between line k - 1 (or y_top) and line k.
  std::vector<double> band_depth;         // x of the band centre
  std::vector<double> wall_normal_stress;  // sigma_w
  std::vector<double> wall_shear_stress;   // tau_w
};

// spacing in rod widths. A wall contact belongs to the nearest of floor and side walls; the last
// band reaches down to the floor.
LoadProfile loadProfile(const Packing& p, double spacing);

}  // namespace rods::analysis
