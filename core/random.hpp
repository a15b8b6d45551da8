#pragma once
// Reproducible random numbers: std::mt19937_64 is fully specified by the standard, the
// std:: distributions are not, so uniform doubles are made from the raw bits here.
#include <cstdint>
#include <random>
#include <sstream>
#include <stdexcept>
#include <string>

namespace rods {

class Random {
 public:
  explicit Random(std::uint64_t seed) : engine_(seed) {}
  // Uniform in [0, 1) with 53 random bits.
  double uniform() { return static_cast<double>(engine_() >> 11) * 0x1.0p-53; }
  double uniform(double lo, double hi) { return lo + (hi - lo) * uniform(); }
  std::mt19937_64& engine() { return engine_; }

  // The engine's full state in the standard's text form (checkpoints).
  std::string state() const {
    std::ostringstream s;
    s << engine_;
    return s.str();
  }
  void setState(const std::string& text) {
    std::istringstream s(text);
    s >> engine_;
    if (!s) throw std::invalid_argument("bad random generator state");
  }

 private:
  std::mt19937_64 engine_;
};

}  // namespace rods
