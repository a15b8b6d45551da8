#pragma once
// Janssen-type saturation of pressure with depth, p(x) = sigma_m (1 - exp(-x / h_s)), fitted by
// Levenberg-Marquardt least squares with the analytic Jacobian
//   dp/dsigma_m = 1 - e,   dp/dh_s = -sigma_m x e / h_s^2,   e = exp(-x / h_s).
// Start: for each h_s on a log grid over [x_max / 1000, 1000 x_max] the best sigma_m is linear,
// sum p g / sum g^2 with g = 1 - e; the pair with the least residual starts the iteration.
// Standard errors: sqrt of the diagonal of s^2 (J^T J)^-1 at the optimum, s^2 = SSR / (n - 2).
#include <cmath>
#include <vector>

namespace rods::analysis {

struct JanssenFit {
  double sigma_m = 0, h_s = 0;
  double sigma_m_error = 0, h_s_error = 0;  // NaN with fewer than 3 points
  double rms_residual = 0;
  int points = 0, iterations = 0;
  bool converged = false;  // false also when h_s runs away (data without saturation)
};

// The model itself; expm1 keeps it accurate at small x / h_s.
inline double janssenPressure(double x, double sigma_m, double h_s) {
  return sigma_m * -std::expm1(-x / h_s);
}

// x and p of equal length; points with non-finite values are skipped.
JanssenFit fitJanssen(const std::vector<double>& x, const std::vector<double>& p);

}  // namespace rods::analysis

