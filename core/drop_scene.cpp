#include "drop_scene.hpp"

#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

#include "random.hpp"

namespace rods {

World makeDropScene(const DropSceneSpec& spec, const ModelParams& params) {
  if (spec.count < 1) throw std::invalid_argument("count must be >= 1, got " + std::to_string(spec.count));
  if (!(spec.aspect_ratio >= 1.0) || !std::isfinite(spec.aspect_ratio))
    throw std::invalid_argument("aspect ratio d must be finite and >= 1, got " +
                                std::to_string(spec.aspect_ratio));
  if (!(spec.bond_number >= 0.0) || !std::isfinite(spec.bond_number))
    throw std::invalid_argument("Bond number must be finite and >= 0, got " +
                                std::to_string(spec.bond_number));
  const double d = spec.aspect_ratio;
  const double width = spec.box_width > 0.0 ? spec.box_width : 20.0 * d;
  if (width < d)
    throw std::invalid_argument("box width " + std::to_string(width) +
                                " is narrower than a rod of length " + std::to_string(d));
  World w;
  w.params = params;
  const double pitch = spec.spacing * d;  // a rod of any angle fits in a disk of diameter d
  const int cols = std::max(1, static_cast<int>(std::floor(width / pitch)));
  const int rows = (spec.count + cols - 1) / cols;
  const double top = (rows + 1) * pitch;
  addBox(w, width, 2.0 * top + 10.0 * d);
  const std::uint32_t rod = w.addShape(makeRod(d));
  Random rng(spec.seed);
  const double dx = width / cols;
  for (int k = 0; k < spec.count; ++k) {
    const int r = k / cols, c = k % cols;
    const Vec2 pos((c + 0.5) * dx, 0.5 * pitch + r * pitch);
    const double angle = rng.uniform(0.0, std::numbers::pi);
    const double dir = rng.uniform(0.0, 2.0 * std::numbers::pi);
    const double speed = spec.speed * rng.uniform();
    w.addParticle(rod, pos, angle, speed * Vec2(std::cos(dir), std::sin(dir)));
  }
  w.params.cohesion_force = spec.bond_number * w.meanMobileMass() * w.params.gravity.norm();
  return w;
}

}  // namespace rods
