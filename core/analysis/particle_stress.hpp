#pragma once
// Per-particle stress. For rod i with contacts c (point x_c, force F_c on i):
//   M_i = - sum_c l_c (x) F_c,   l_c = x_c - x_i,   (M)_{ab} = - sum_c l_{c,a} F_{c,b},
//   sigma_i = M_i / (A_i rho g W).
// The minus sign makes compression positive (model.md); the paper's eq. (stress) is M_i without
// it. We divide by the rod area A_i so that sigma_i is a stress; the RVE average multiplies it
// back (sum sigma_i A_i / A_RVE), which is the paper's (1/A_RVE) sum of its per-particle tensor.
// Stresses are in units of rho g W (stressUnit()). M_xy - M_yx = -(net torque on i), so the
// tensor is symmetric for a rod in rotational equilibrium.
#include <vector>

#include <Eigen/Core>

#include "angles.hpp"
#include "packing.hpp"

namespace rods::analysis {

using Tensor2 = Eigen::Matrix2d;

// M_i for every rod, in force times length (no area, no unit): the additive quantity.
std::vector<Tensor2> contactMoments(const Packing& p);

// Eigen-decomposition of the symmetric part of a 2x2 tensor: major >= minor, and the direction
// phi in [0, pi) of the major eigenvector (0 when the tensor is isotropic).
struct Principal {
  double major = 0, minor = 0, phi = 0;
};
Principal principal(const Tensor2& t);

struct ParticleStress {
  std::vector<Tensor2> sigma;  // M_i / (A_i rho g W)
  std::vector<Principal> principal;
  std::vector<int> contacts;   // feature contacts touching the rod
};

ParticleStress particleStresses(const Packing& p);

// P(phi): the histogram of the major directions of the rods that have at least one contact
// (a rattler's zero tensor has no direction), normalised to integrate to 1 over [0, pi).
AngleHistogram principalDirectionDistribution(const ParticleStress& s, int bins);

}  // namespace rods::analysis
