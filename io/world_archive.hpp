#pragma once
// cereal serialization of a World with its contacts, and a compact binary file form used for
// cached benchmark beds.
#include <cereal/archives/binary.hpp>
#include <cereal/types/array.hpp>
#include <cereal/types/common.hpp>
#include <cereal/types/string.hpp>
#include <cereal/types/vector.hpp>
#include <string>

#include "world.hpp"

// Eigen's vector lives in namespace Eigen; cereal finds it here.
namespace cereal {
template <class Archive>
void serialize(Archive& ar, rods::Vec2& v) {
  ar(v.x(), v.y());
}
}  // namespace cereal

namespace rods {

template <class Archive>
void serialize(Archive& ar, ModelParams& p) {
  ar(p.gravity, p.k_n, p.k_t, p.gamma_n, p.gamma_t, p.mu, p.cohesion_force, p.cohesion_range,
     p.density, p.dt);
}

template <class Archive>
void serialize(Archive& ar, Shape& s) {
  ar(s.vertices, s.radius);
}

template <class Archive>
void serialize(Archive& ar, ParticleStore& p) {
  ar(p.id, p.shape, p.inv_mass, p.inv_inertia, p.mass, p.x, p.y, p.th, p.first_mobile);
  p.resizeForces();
}

template <class Archive>
void serialize(Archive& ar, Contact& c) {
  ar(c.key, c.a, c.b, c.nx, c.ny, c.px, c.py, c.delta, c.xi_x, c.xi_y, c.fx, c.fy, c.tau_a, c.tau_b);
}

// Earlier rods kept an id -> index map beside the particles. Ids are indices (particles are only
// ever appended), so files keep the map's place, written as the identity, and a file whose ids or
// map are not the identity is refused.
inline std::vector<std::int32_t> identityIndexOfId(const ParticleStore& p) {
  std::vector<std::int32_t> map(p.size());
  for (int i = 0; i < p.size(); ++i) map[i] = i;
  return map;
}
// Throws std::runtime_error unless every id and the map are the identity.
void requireIdsAreIndices(const ParticleStore& p, const std::vector<std::int32_t>& index_of_id);

// The contacts sit between the particles and the clock: the order of the files written when they
// were a member of World.
template <class Archive>
void serialize(Archive& ar, WorldState& s) {
  World& w = s.world;
  std::vector<std::int32_t> index_of_id;
  if constexpr (Archive::is_saving::value) index_of_id = identityIndexOfId(w.particles);
  ar(w.params, w.integrator, w.gear_c0, w.shapes, w.particles, index_of_id, s.contacts, w.step,
     w.time);
  if constexpr (Archive::is_loading::value) requireIdsAreIndices(w.particles, index_of_id);
}

// Whole-state binary files (no checksum: for caches; checkpoints add their own envelope).
void saveWorldBinary(const WorldState& s, const std::string& path);
WorldState loadWorldBinary(const std::string& path);

}  // namespace rods
