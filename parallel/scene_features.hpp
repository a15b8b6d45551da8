#pragma once
// What a scene needs from the step graph; stages the scene does not need are not built.
#include "world.hpp"

namespace rods {

struct SceneFeatures {
  bool friction = false;  // mu > 0: spring history (springs node) and the Coulomb branch
  bool cohesion = false;  // Bo > 0: cohesion node
  // (the analysis node exists when GraphOptions::analysis asks for it)

  static SceneFeatures of(const World& w) { return SceneFeatures{w.params.hasFriction(), w.params.hasCohesion()}; }
};

}  // namespace rods
