#pragma once
// A closed box of plane walls around a scene.
#include "dem/math.hpp"
#include "dem/model.hpp"

namespace dem::scenes {

// Six inward-facing walls on the faces of `box`, named and ordered x-, x+, y-, y+, z-, z+, all
// of `material`; the box becomes the model's container (glassBoxModel, beadModel, and the
// tests and benchmarks with a box of their own).
void addBoxWalls(Model& m, const Aabb& box, int material);

}  // namespace dem::scenes
