#include "integrator.hpp"

#include <stdexcept>
#include <string>

namespace rods {

IntegratorKind parseIntegrator(std::string_view name) {
  if (name == "gear") return IntegratorKind::Gear5;
  if (name == "verlet") return IntegratorKind::Verlet;
  throw std::invalid_argument("integrator: got '" + std::string(name) +
                              "', allowed: gear, verlet");
}

std::string_view integratorName(IntegratorKind k) {
  return k == IntegratorKind::Gear5 ? "gear" : "verlet";
}

}  // namespace rods
