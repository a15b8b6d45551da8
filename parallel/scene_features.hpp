#pragma once
// What a scene needs from the step graph; stages the scene does not need are not built.
#include "world.hpp"

namespace rods {

struct SceneFeatures {
  bool friction = false;  // mu > 0: spring history (springs node) and the Coulomb branch
  bool cohesion = false;  // Bo > 0: cohesion node
  bool walls = false;     // fixed particles take part in the broadphase
  bool analysis = false;  // in-situ measurements: analysis node

  static SceneFeatures of(const World& w, bool analysis) {
    return SceneFeatures{w.params.hasFriction(), w.params.hasCohesion(),
                         w.particles.first_mobile > 0, analysis};
  }
};

}  // namespace rods
