#include "janssen_fit.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include <Eigen/Dense>

namespace rods::analysis {
namespace {

struct Data {
  std::vector<double> x, p;
  double ssr(double sm, double hs) const {
    double s = 0;
    for (std::size_t k = 0; k < x.size(); ++k) {
      const double r = p[k] - janssenPressure(x[k], sm, hs);
      s += r * r;
    }
    return s;
  }
  // J^T J and J^T r at (sm, hs), r = data - model.
  void normalEquations(double sm, double hs, Eigen::Matrix2d& jtj, Eigen::Vector2d& jtr) const {
    jtj.setZero();
    jtr.setZero();
    for (std::size_t k = 0; k < x.size(); ++k) {
      const double e = std::exp(-x[k] / hs);
      const Eigen::Vector2d j(-std::expm1(-x[k] / hs), -sm * x[k] * e / (hs * hs));
      jtj += j * j.transpose();
      jtr += j * (p[k] - sm * -std::expm1(-x[k] / hs));
    }
  }
};

}  // namespace

JanssenFit fitJanssen(const std::vector<double>& xs, const std::vector<double>& ps) {
  if (xs.size() != ps.size()) throw std::invalid_argument("fitJanssen: x and p differ in length");
  Data data;
  for (std::size_t k = 0; k < xs.size(); ++k)
    if (std::isfinite(xs[k]) && std::isfinite(ps[k])) {
      data.x.push_back(xs[k]);
      data.p.push_back(ps[k]);
    }
  JanssenFit fit;
  fit.points = static_cast<int>(data.x.size());
  const double nan = std::numeric_limits<double>::quiet_NaN();
  fit.sigma_m_error = fit.h_s_error = nan;
  const double x_max = data.x.empty() ? 0.0 : *std::max_element(data.x.begin(), data.x.end());
  if (fit.points < 2 || !(x_max > 0)) {
    fit.sigma_m = fit.h_s = nan;
    return fit;
  }

  // Starting values: scan h_s, solving the linear sigma_m exactly for each.
  double best = std::numeric_limits<double>::infinity(), sm = 0, hs = x_max;
  for (int k = 0; k <= 120; ++k) {
    const double h = x_max * std::pow(10.0, -3.0 + 6.0 * k / 120.0);
    double pg = 0, gg = 0;
    for (std::size_t i = 0; i < data.x.size(); ++i) {
      const double g = -std::expm1(-data.x[i] / h);
      pg += data.p[i] * g;
      gg += g * g;
    }
    if (!(gg > 0)) continue;
    const double s = data.ssr(pg / gg, h);
    if (s < best) { best = s; sm = pg / gg; hs = h; }
  }

  // Levenberg-Marquardt with Marquardt's diagonal scaling.
  double lambda = 1e-3, cost = data.ssr(sm, hs);
  Eigen::Matrix2d jtj;
  Eigen::Vector2d jtr;
  const int max_iterations = 200;
  int it = 0;
  for (; it < max_iterations; ++it) {
    data.normalEquations(sm, hs, jtj, jtr);
    bool accepted = false, small_step = false;
    while (lambda < 1e16) {
      Eigen::Matrix2d a = jtj;
      a.diagonal() += lambda * jtj.diagonal();
      const Eigen::Vector2d step = a.ldlt().solve(jtr);
      const double sm_new = sm + step(0), hs_new = hs + step(1);
      const double cost_new = hs_new > 0 ? data.ssr(sm_new, hs_new) : std::numeric_limits<double>::infinity();
      if (cost_new <= cost) {
        small_step = std::abs(step(0)) <= 1e-12 * (std::abs(sm) + 1e-300) &&
                     std::abs(step(1)) <= 1e-12 * hs;
        const bool flat = cost - cost_new <= 1e-15 * cost;
        sm = sm_new; hs = hs_new;
        cost = cost_new;
        lambda = std::max(lambda / 10, 1e-12);
        accepted = true;
        small_step = small_step || flat;
        break;
      }
      lambda *= 10;
    }
    if (!accepted || small_step || cost == 0) { fit.converged = true; break; }
  }
  fit.iterations = it + 1;
  fit.sigma_m = sm;
  fit.h_s = hs;
  fit.rms_residual = std::sqrt(cost / fit.points);
  // A saturation depth far beyond the data is no fit: the data are a straight line.
  if (hs > 100 * x_max) fit.converged = false;
  if (fit.points > 2) {
    data.normalEquations(sm, hs, jtj, jtr);
    const Eigen::Matrix2d cov = (cost / (fit.points - 2)) * jtj.inverse();
    fit.sigma_m_error = std::sqrt(cov(0, 0));
    fit.h_s_error = std::sqrt(cov(1, 1));
  }
  return fit;
}

}  // namespace rods::analysis
