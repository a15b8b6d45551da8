#include "settlement.hpp"

#include <cstdio>

namespace rods {

std::string Settlement::describe() const {
  char b[200];
  std::snprintf(b, sizeof b, "%s: %d rods in flight, KE fell %.2f of %g decades", settled ? "settled" : "not settled",
                rods_in_flight, ke_decades, ke_orders);
  return b;
}

}  // namespace rods
