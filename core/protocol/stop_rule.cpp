#include "stop_rule.hpp"

#include <cmath>
#include <cstdio>

#include "in_flight.hpp"

namespace rods {

double keDecades(const RunProgress& pr) { return pr.ke_ref > 0 && pr.ke > 0 ? std::log10(pr.ke_ref / pr.ke) : 0.0; }

bool StopRule::keRuleMet(const RunProgress& pr) const {
  return pr.ke_ref > 0 && pr.ke < pr.ke_ref * std::pow(10.0, -ke_orders);
}

std::string StopRule::relaxation(const RunProgress& pr, const World& w) const {
  if (pr.landed_time < 0) return {};
  char why[200];
  if (keRuleMet(pr)) {
    std::snprintf(why, sizeof why, "kinetic energy fell %g decades below its peak after the last rod landed", ke_orders);
    return why;
  }
  if (w.time - pr.landed_time >= max_relax_time) {
    std::snprintf(why, sizeof why, "relaxation time cap of %g s after the last rod landed reached (KE fell %.2f of %g decades)",
                  max_relax_time, keDecades(pr), ke_orders);
    return why;
  }
  return {};
}

std::string StopRule::feedStall(const RunProgress& pr, const World& w, int inserted) const {
  if (pr.feed_end_time >= 0) return {};
  if (w.time - pr.last_insertion_time < feed_stall_time) return {};
  char why[400];
  std::snprintf(why, sizeof why,
                "feed blocked: no rod could be inserted for %.2f s (stop.feed_stall_time %g s), %d of %lld rods in; "
                "the insertion band stays covered (by a deposit grown up to the insertion line, or by rods stuck to the walls there: cohesive rods can roof the box)",
                w.time - pr.last_insertion_time, feed_stall_time, inserted, static_cast<long long>(count));
  return why;
}

std::string StopRule::stepLimit(const World& w) const {
  if (max_steps > 0 && w.step >= max_steps) return "step limit stop.max_steps = " + std::to_string(max_steps) + " reached";
  return {};
}

std::string StopRule::reasonAt(const RunProgress& pr, const World& w) const {
  std::string r;
  if (w.step % series_every == 0) {
    r = feedStall(pr, w, pr.feeder_inserted);
    if (r.empty()) r = relaxation(pr, w);
  }
  return r.empty() ? stepLimit(w) : r;
}

Settlement StopRule::settlementOf(const RunProgress& pr, const World& w, const ContactList& contacts) const {
  Settlement st;
  st.rods_in_flight = rodsInFlightAtEnd(w, contacts);  // a rod between micro-bounces is not in flight
  st.ke_decades = keDecades(pr);
  st.ke_orders = ke_orders;
  st.settled = pr.landed_time >= 0 && st.rods_in_flight == 0 &&
               (keRuleMet(pr) || st.ke_decades >= 0.5 * st.ke_orders);
  return st;
}

}  // namespace rods
