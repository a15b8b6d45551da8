#include "world_archive.hpp"

#include <fstream>
#include <stdexcept>

namespace rods {

void saveWorldBinary(const World& w, const std::string& path) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  if (!out) throw std::runtime_error("cannot write " + path);
  cereal::BinaryOutputArchive ar(out);
  ar(w);
}

World loadWorldBinary(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error("cannot read " + path);
  World w;
  cereal::BinaryInputArchive ar(in);
  ar(w);
  return w;
}

}  // namespace rods
