#include "world_archive.hpp"

#include <fstream>
#include <stdexcept>
#include <string>

namespace rods {

void requireIdsAreIndices(const ParticleStore& p, const std::vector<std::int32_t>& index_of_id) {
  if (index_of_id.size() != static_cast<std::size_t>(p.size()))
    throw std::runtime_error("the id -> index map holds " + std::to_string(index_of_id.size()) + " entries for " +
                             std::to_string(p.size()) + " particles");
  for (int i = 0; i < p.size(); ++i)
    if (p.id[i] != static_cast<std::uint32_t>(i) || index_of_id[i] != i)
      throw std::runtime_error("particle " + std::to_string(i) + " has id " + std::to_string(p.id[i]) +
                               " (map entry " + std::to_string(index_of_id[i]) +
                               "); rods keeps every particle's id equal to its index");
}

void saveWorldBinary(const WorldState& s, const std::string& path) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  if (!out) throw std::runtime_error("cannot write " + path);
  cereal::BinaryOutputArchive ar(out);
  ar(s);
}

WorldState loadWorldBinary(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error("cannot read " + path);
  WorldState s;
  cereal::BinaryInputArchive ar(in);
  ar(s);
  return s;
}

}  // namespace rods
