#include "stability.hpp"

#include <Eigen/Dense>
#include <cmath>
#include <cstdio>
#include <numbers>

namespace rods {

double amplification(IntegratorKind kind, double c0, double h, double gdt) {
  // Scaled values r_k = dt^k x^(k) / k!; the corrector's Delta = (dt^2/2) a - r_2 with
  // (dt^2/2) a = -(h^2/2) r_0 - (g dt/2) r_1.
  if (kind == IntegratorKind::Verlet) {
    Eigen::Matrix3d predict;
    predict << 1, 1, 1, 0, 1, 1, 0, 0, 1;
    Eigen::Matrix3d correct;  // r1 += a dt^2/2, r2 = a dt^2/2, a from the predicted r0, r1
    correct << 1, 0, 0, -h * h / 2, 1 - gdt / 2, 0, -h * h / 2, -gdt / 2, 0;
    return (correct * predict).eigenvalues().cwiseAbs().maxCoeff();
  }
  Eigen::Matrix<double, 6, 6> predict = Eigen::Matrix<double, 6, 6>::Zero();
  for (int i = 0; i < 6; ++i)
    for (int j = i; j < 6; ++j) predict(i, j) = std::tgamma(j + 1) / (std::tgamma(i + 1) * std::tgamma(j - i + 1));
  Eigen::Matrix<double, 6, 1> c;
  c << c0, 251.0 / 360.0, 1.0, 11.0 / 18.0, 1.0 / 6.0, 1.0 / 60.0;
  Eigen::Matrix<double, 1, 6> delta = Eigen::Matrix<double, 1, 6>::Zero();
  delta(0) = -h * h / 2;
  delta(1) = -gdt / 2;
  delta(2) = -1;
  const Eigen::Matrix<double, 6, 6> step = (Eigen::Matrix<double, 6, 6>::Identity() + c * delta) * predict;
  return step.eigenvalues().cwiseAbs().maxCoeff();
}

double stabilityLimit(IntegratorKind kind, double c0, double omega, double g) {
  if (!(omega > 0)) return INFINITY;
  // Stable here means: a mode grows by less than 1e-4 per oscillation period (2 pi / h steps).
  // (The undamped Gear matrices sit a hair above |lambda| = 1 over a wide range, growth a
  // resting contact would feel only over thousands of periods.) This criterion reproduces the
  // limits measured in docs/accuracy.md: omega dt = 0.35 (Gear 3/16), 0.31 (3/20), 1.9 (Verlet).
  const auto stable = [&](double h) {
    return std::log(amplification(kind, c0, h, g / omega * h)) * (2.0 * std::numbers::pi / h) <= std::log1p(1e-4);
  };
  double h = 0.01;
  while (h < 10 && stable(h * 1.01)) h *= 1.01;
  return h / omega;
}

TimeStepAdvice adviseTimeStep(const ModelParams& p, IntegratorKind kind, double c0, const ContactScales& s) {
  TimeStepAdvice a;
  const double m_translational = 0.5 * s.mass;  // two equal particles: what the dashpots multiply
  // Smallest mass a contact point sees: both particles touched at the lever arm, normal to it.
  const double m_contact = 1.0 / (2.0 * (1.0 / s.mass + s.lever * s.lever / s.inertia));
  const double impact = std::pow(5.0 * m_translational * s.impact_speed * s.impact_speed / (4.0 * p.k_n), 0.4);
  const double statical = std::pow((s.column_force + p.cohesion_force) / p.k_n, 2.0 / 3.0);
  a.overlap = std::max(impact, statical);
  a.overlap_cause = impact >= statical ? "impact" : (p.cohesion_force > s.column_force ? "cohesion + weight" : "weight of the column");
  const double k_normal = 1.5 * p.k_n * std::sqrt(a.overlap);  // dF/ddelta of Hertz
  a.omega_normal = std::sqrt(k_normal / m_contact);
  a.damping_normal = p.gamma_n * m_translational / m_contact;
  a.omega_tangential = std::sqrt(p.k_t / m_contact);
  a.damping_tangential = p.gamma_t * m_translational / m_contact;
  a.period = 2.0 * std::numbers::pi / a.omega_normal;
  a.critical_dt = std::min(stabilityLimit(kind, c0, a.omega_normal, a.damping_normal),
                           stabilityLimit(kind, c0, a.omega_tangential, a.damping_tangential));
  a.safe_dt = 0.5 * a.critical_dt;
  const double decade = std::pow(10.0, std::floor(std::log10(a.safe_dt)));
  for (double f : {5.0, 2.0, 1.0})
    if (f * decade <= a.safe_dt * (1 + 1e-12)) {
      a.auto_dt = f * decade;
      break;
    }
  return a;
}

std::string TimeStepAdvice::summary() const {
  char s[320];
  std::snprintf(s, sizeof s,
                "stiffest contact: overlap %.2e w (%s), period %.3g s; stability limit dt %.3g s, safe dt <= %.3g s",
                overlap, overlap_cause.c_str(), period, critical_dt, safe_dt);
  return s;
}

}  // namespace rods
