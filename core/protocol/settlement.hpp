#pragma once
// Whether a run's final state is a packing (docs/output.md, "The protocol"): the run file keeps
// it as /final's attributes settled, rods_in_flight, ke_decades and ke_orders.
#include <string>

namespace rods {

struct Settlement {
  bool settled = true;
  int rods_in_flight = 0;  // rods not resting on the walls at the end (core/in_flight.hpp)
  double ke_decades = 0;   // decades KE/rod fell below its peak after the landing
  double ke_orders = 0;    // decades the stop rule asked for
  std::string describe() const;  // "not settled: 661 rods in flight, KE fell 0.06 of 3 decades"
};

}  // namespace rods
