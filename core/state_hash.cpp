#include "state_hash.hpp"

#include <bit>

namespace rods {

namespace {

// FNV-1a over 64-bit words followed by a final avalanche (splitmix64).
struct Hasher {
  std::uint64_t h = 0xcbf29ce484222325ull;
  void word(std::uint64_t v) {
    h ^= v;
    h *= 0x100000001b3ull;
  }
  void real(double v) { word(std::bit_cast<std::uint64_t>(v)); }
  std::uint64_t finish() const {
    std::uint64_t z = h + 0x9e3779b97f4a7c15ull;
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
    return z ^ (z >> 31);
  }
};

}  // namespace

std::uint64_t stateHash(const World& w) {
  Hasher h;
  h.word(w.step);
  h.real(w.time);
  const ParticleStore& p = w.particles;
  h.word(static_cast<std::uint64_t>(p.size()));
  for (int i = 0; i < p.size(); ++i) {
    h.word(p.id[i]);
    h.word(p.shape[i]);
    for (int k = 0; k < kGearOrder; ++k) {
      h.real(p.x[k][i]);
      h.real(p.y[k][i]);
      h.real(p.th[k][i]);
    }
  }
  h.word(w.contacts.size());
  for (const Contact& c : w.contacts) {
    h.word(c.key);
    h.real(c.xi_x);
    h.real(c.xi_y);
  }
  return h.finish();
}

}  // namespace rods
