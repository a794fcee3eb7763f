#pragma once
// YAML scenes that several tests load as text (dem::loadModelFromString).
#include <string>

namespace dem::scenes {

// The smallest valid scene: glass beads in a 50 x 30 x 40 mm open-top box of walls, every
// effect but tools on, no bed (scene_loader_test, bad_input_test). Those tests edit it and
// expect its line numbers in their error messages: a line added or removed here moves them.
inline const std::string kSmallBoxYaml = R"(name: t
materials:
  - {name: glass, density: 2610}
  - {name: wall}
interactions:
  - {pair: [glass, glass], kn: 1.0e5, kt: 2.5e4, e: 0.9, mu_s: 0.3, mu_r: 0.03}
  - {pair: [glass, wall], kn: 1.0e5, kt: 2.5e4, e: 0.9, mu_s: 0.3, mu_r: 0.03}
effects: [gravity, rotation, friction, rolling, walls]
container:
  lo: [0, 0, 0]
  hi: [0.05, 0.03, 0.04]
  faces: [x-, x+, y-, y+, z-]
  material: wall
time_step: {dt: 1.0e-6}
)";

}  // namespace dem::scenes
