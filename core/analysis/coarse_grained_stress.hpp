#pragma once
// Goldhirsch-style coarse-grained contact stress on a grid (beyond the paper, which uses RVEs).
// With the 2D Gaussian kernel phi(r) = exp(-|r|^2 / (2 s^2)) / (2 pi s^2), every contact c of
// rod i adds its share of the per-particle moment spread along the branch line from the centre
// x_i to the contact point x_c:
//   sigma(r) = (1 / (rho g W)) sum_i sum_c M_ic * int_0^1 phi(r - x_i - t (x_c - x_i)) dt,
//   M_ic = -(x_c - x_i) (x) F_ic   (compression positive, as in particle_stress.hpp).
// For a rod-rod contact the two shares lie on the two straight pieces centre_a -> x_c -> centre_b
// and sum to -(x_b - x_a) (x) F_a, Goldhirsch's -F (x) l_ab line term. For a wall contact only the
// rod's piece exists (the wall has no centre). The line integral of the Gaussian along a straight
// piece is done in closed form (Gaussian across times a difference of error functions along), so
// there is no quadrature error; contributions beyond cutoff * s from a piece are dropped, which
// loses at most a fraction exp(-cutoff^2 / 2) of the kernel (3.7e-6 for cutoff 5).
// Since the kernel integrates to 1, the integral of the field over the plane is sum_i M_i, the
// same total the RVE average divides by A_RVE. Near walls the kernel reaches outside the box,
// so the field there is smaller than the RVE value.
#include <vector>

#include "particle_stress.hpp"
#include "rve_stress.hpp"

namespace rods::analysis {

struct FieldGrid {
  double x0 = 0, y0 = 0, spacing = 1;  // node (i, j) at (x0 + (i + 1/2) h, y0 + (j + 1/2) h)
  int nx = 0, ny = 0;
  Vec2 node(int i, int j) const { return Vec2(x0 + (i + 0.5) * spacing, y0 + (j + 0.5) * spacing); }
  int index(int i, int j) const { return j * nx + i; }
};

// Nodes covering [0, W] x [0, y_max] at the given spacing, anchored at x = 0 and at the top
// y = y_max like the RVEs (the last column and row may reach past the wall and the floor).
FieldGrid boxFieldGrid(const Packing& p, double spacing);

struct StressField {
  FieldGrid grid;
  double width = 0;            // kernel s
  std::vector<Tensor2> sigma;  // per node, index j * nx + i, in units of rho g W
};

// int_0^1 phi(r - from - t (to - from)) dt for the Gaussian of width s (closed form).
double segmentKernel(const Vec2& r, const Vec2& from, const Vec2& to, double s);

StressField coarseGrainedStress(const Packing& p, const FieldGrid& grid, double width,
                                double cutoff = 5.0);

// The field averaged over the nodes inside each RVE, next to the RVE's own mean stress.
struct RveComparison {
  std::vector<Tensor2> field_mean;  // per RVE, same indexing as RveGrid; zero when no node
  std::vector<Tensor2> rve;         // RveGrid::sigma
  std::vector<int> nodes;           // field nodes inside the RVE
};

RveComparison compareWithRve(const StressField& field, const RveGrid& rve);

}  // namespace rods::analysis
