#pragma once
// Packed 64-bit key of a feature contact: (id_a, id_b, vertex owner, vertex, edge), id_a < id_b.
// Keys sort pairs by ids first, so a key-ordered contact list is grouped by particle pair.
#include <cstdint>

namespace rods {

struct FeatureKey {
  static constexpr int kIdBits = 24, kVertexBits = 7, kEdgeBits = 8;
  static constexpr std::uint32_t kMaxId = (1u << kIdBits) - 1;
  static constexpr int kMaxVertices = 1 << kVertexBits;
  static constexpr int kMaxEdges = 1 << kEdgeBits;

  // owner = 0: the vertex belongs to particle a and the edge to b; owner = 1: the reverse.
  static constexpr std::uint64_t pack(std::uint32_t id_a, std::uint32_t id_b, int owner,
                                      int vertex, int edge) {
    return (std::uint64_t(id_a) << 40) | (std::uint64_t(id_b) << 16) |
           (std::uint64_t(owner) << 15) | (std::uint64_t(vertex) << 8) | std::uint64_t(edge);
  }
  static constexpr std::uint32_t idA(std::uint64_t k) { return std::uint32_t(k >> 40) & kMaxId; }
  static constexpr std::uint32_t idB(std::uint64_t k) { return std::uint32_t(k >> 16) & kMaxId; }
  static constexpr int owner(std::uint64_t k) { return int(k >> 15) & 1; }
  static constexpr int vertex(std::uint64_t k) { return int(k >> 8) & 0x7f; }
  static constexpr int edge(std::uint64_t k) { return int(k) & 0xff; }
};

}  // namespace rods
