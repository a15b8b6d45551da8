#pragma once
// Constant attraction F_c while the gap is within d_c (the contact list only holds such pairs).
namespace rods::laws {

struct ConstantCohesion {
  double f_c;
  double attraction() const { return f_c; }
};

}  // namespace rods::laws
