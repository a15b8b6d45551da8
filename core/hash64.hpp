#pragma once
// A fast, well-mixed 64-bit hash: FNV-1a over 64-bit words followed by a splitmix64 avalanche.
// Used for the bit-exact state hash and the checkpoint checksum (not cryptographic).
#include <bit>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <string>

namespace rods {

class Hash64 {
 public:
  void word(std::uint64_t v) {
    h_ ^= v;
    h_ *= 0x100000001b3ull;
  }
  void real(double v) { word(std::bit_cast<std::uint64_t>(v)); }
  // Raw bytes, eight at a time; the length goes in too, so that concatenations differ.
  void bytes(const void* data, std::size_t n) {
    const auto* p = static_cast<const unsigned char*>(data);
    std::size_t k = 0;
    for (; k + 8 <= n; k += 8) {
      std::uint64_t v;
      std::memcpy(&v, p + k, 8);
      word(v);
    }
    std::uint64_t tail = 0;
    if (n > k) std::memcpy(&tail, p + k, n - k);
    word(tail);
    word(n);
  }
  std::uint64_t finish() const {
    std::uint64_t z = h_ + 0x9e3779b97f4a7c15ull;
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
    return z ^ (z >> 31);
  }

 private:
  std::uint64_t h_ = 0xcbf29ce484222325ull;
};

// 16 lower-case hex digits.
inline std::string hex64(std::uint64_t v) {
  static const char* digits = "0123456789abcdef";
  std::string s(16, '0');
  for (int k = 15; k >= 0; --k, v >>= 4) s[k] = digits[v & 15];
  return s;
}

}  // namespace rods
