#pragma once
// Hertzian normal repulsion with a linear dashpot on m_eff (model.md, "Forces").
#include <algorithm>
#include <cmath>

namespace rods::laws {

struct HertzNormal {
  double k_n;
  double gamma_n;
  // Elastic part k_n delta^{3/2}; zero without overlap.
  double elastic(double delta) const { return delta > 0.0 ? k_n * delta * std::sqrt(delta) : 0.0; }
  // Repulsion max(0, F_el + gamma_n m_eff ddelta/dt): damping never makes the contact pull.
  double repulsive(double delta, double f_elastic, double m_eff, double delta_rate) const {
    if (delta <= 0.0) return 0.0;
    return std::max(0.0, f_elastic + gamma_n * m_eff * delta_rate);
  }
};

}  // namespace rods::laws
