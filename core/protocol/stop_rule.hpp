#pragma once
// When a deposition ends (docs/output.md, "The protocol"): the relaxation rules (KE fell
// ke_orders decades below its peak after the last rod landed, or the relaxation cap), the feed's
// stall guard and the step limit; and whether the state it ends in is a packing.
#include <cstdint>
#include <string>

#include "run_progress.hpp"
#include "settlement.hpp"
#include "world.hpp"

namespace rods {

// Decades the KE per rod fell below its peak since the relaxation clock started.
double keDecades(const RunProgress& pr);

struct StopRule {
  int count = 0;                 // particles.count
  double ke_orders = 4;          // stop.ke_orders
  double max_relax_time = 5;     // stop.max_relax_time (s after the landing)
  double feed_stall_time = 1;    // s without an insertion, while rods are due (effective value)
  std::uint64_t max_steps = 0;   // stop.max_steps (0: no limit)
  std::uint64_t series_every = 1;  // steps between series rows, where the relaxation is judged

  // The kinetic-energy rule: KE/rod fell ke_orders decades below its peak since the landing.
  bool keRuleMet(const RunProgress& pr) const;
  // The relaxation's end (empty: not yet), judged on the progress of the last series row.
  std::string relaxation(const RunProgress& pr, const World& w) const;
  // The feed's stall guard (empty: not blocked), judged at series rows. In a fixed-mode cohesive
  // run, rods that stick to the side walls at the insertion height can roof the box over;
  // nothing then falls out of the band, and without this guard the run would step on forever.
  std::string feedStall(const RunProgress& pr, const World& w, int inserted) const;
  std::string stepLimit(const World& w) const;
  // Why a run in this state stops (empty: it goes on), judged as the loop judges it: the
  // relaxation rules and the stall guard at series rows only, the step limit at every step. (A
  // checkpoint is taken after the step's series row, so its progress is that row's.)
  std::string reasonAt(const RunProgress& pr, const World& w) const;
  // Whether the final state is a packing: no rod in flight, and the KE rule met or at least half
  // of its decades reached (a cohesive packing that still rings counts; a deposit still falling not).
  Settlement settlementOf(const RunProgress& pr, const World& w, const ContactList& contacts) const;
};

}  // namespace rods
