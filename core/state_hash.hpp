#pragma once
// A bit-exact 64-bit hash of the whole dynamic state: clock, every Gear value of every particle,
// and the contact list with its spring history. Equal hashes mean bit-identical runs.
#include <cstdint>

#include "world.hpp"

namespace rods {

std::uint64_t stateHash(const World& w, const ContactList& contacts);

}  // namespace rods
