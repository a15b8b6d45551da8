#pragma once
// Constant attraction F_c while the gap is within d_c (the contact list only holds such pairs).
namespace rods::laws {

struct ConstantCohesion {
  static constexpr bool enabled = true;
  double f_c;
  double attraction() const { return f_c; }
};

// The scene has no cohesion: compiles to nothing.
struct NoCohesion {
  static constexpr bool enabled = false;
  static constexpr double attraction() { return 0.0; }
};

}  // namespace rods::laws
