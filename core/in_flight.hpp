#pragma once
// Which rods are still in flight: not resting on the walls through a chain of other particles.
#include "world.hpp"

namespace rods {

// Rods not joined to the walls through a chain of contacts that touch (or lie within the cohesion
// range), judged by the state's `contacts`: the landing test during a run. A rod between two of
// its micro-bounces on the deposit counts, for that instant, as in flight.
int rodsInFlight(const World& w, const ContactList& contacts);

// Gaps up to this (in w) still join a rod to what lies under it in the verdict on a final state.
inline constexpr double kRestingGap = 0.01;

// The verdict on a final state: as rodsInFlight, but a rod slower than a hop of kRestingGap
// (|v| < sqrt(2 g kRestingGap)) is also joined to every particle whose core lies within kRestingGap
// of its own (surfaces apart). A rod resting on the deposit between micro-bounces is then not in
// flight (seen at the end of a d = 10 run whose KE had fallen 4 decades: 0.05 w/s up, no contact);
// a falling rod is. Rods are tested by their core segment, other shapes by their centre (so a
// resting polygon may count as in flight).
int rodsInFlightAtEnd(const World& w, const ContactList& contacts);

}  // namespace rods
