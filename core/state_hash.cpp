#include "state_hash.hpp"

#include "hash64.hpp"

namespace rods {

std::uint64_t stateHash(const World& w, const ContactList& contacts) {
  Hash64 h;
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
  h.word(contacts.size());
  for (const Contact& c : contacts) {
    h.word(c.key);
    h.real(c.xi_x);
    h.real(c.xi_y);
  }
  return h.finish();
}

}  // namespace rods
