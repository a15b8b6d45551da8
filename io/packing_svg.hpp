#pragma once
// Standalone SVG picture of a packing (the paper's Figure 1 style): every particle to scale,
// mobile ones coloured by orientation, walls in gray.
#include <string>

#include "world.hpp"

namespace rods {

struct SvgOptions {
  // Picture scale: pixels per grain width (grain width = the largest mobile sweep diameter 2 r).
  double pixels_per_width = 4.0;
  bool draw_walls = true;
  std::string title;  // drawn above the packing when not empty
};

// Writes one SVG element per particle: a rod is a <line> between its world-frame core vertices
// (stroke-width 2 r, round caps), a disk a <circle>, a polygon a <path> of its core (stroke-width
// 2 r, round joins, same fill). Hue = (theta mod pi) / pi * 360 at full saturation and 45%
// lightness; y points up. The view is the walls' bounding box (all particles' if there are no
// walls) plus one grain width, with a hue legend below and the title above.
// Throws std::invalid_argument for a non-positive scale, std::runtime_error naming `path` if the
// file cannot be written.
void writePackingSvg(const World& w, const std::string& path, const SvgOptions& o = {});

}  // namespace rods
