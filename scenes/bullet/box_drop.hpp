#pragma once
// The box drop of configs/bullet_box_drop.yaml: a free Bullet box let go above the settled
// bed lands and rests on it, the DEM force carrying its weight.
#include "dem/math.hpp"
#include "dem/model.hpp"
#include "dem/tool.hpp"
#include "dem/world.hpp"
#include "scenes/bullet/bullet_world.hpp"

namespace dem::scenes {

// The dropped box: 24 x 24 x 12 mm, 30 g (about 2.5 times the bed's own weight over its
// footprint), let go with its bottom 5 mm above the bed's surface (bullet_coupling_test,
// dem_bullet_examples box).
inline const Vec3 kDropBoxHalf(12e-3, 12e-3, 6e-3);  // m, half extents
constexpr double kDropBoxMass = 0.030;                // kg
constexpr double kDropBoxGap = 5e-3;                  // m, bottom above the bed's surface

// The mean height of the bed's free surface over the footprint [cx - hx, cx + hx] x
// [cy - hy, cy + hy], from 4 x 4 columns' highest particle tops; m (the box drop's surface
// under the box, dem_bullet_examples bucket's under the swing).
double bedSurfaceUnder(const World& w, const Aabb& container, double cx, double cy, double hx,
                       double hy);

// The box as a Bullet body, centred over the container, its bottom kDropBoxGap above
// `surface` (the box drop's test and example).
btRigidBody* addDropBox(BulletWorld& bullet, const Model& model, double surface);

// The box's tool "box": its 12-triangle mesh about the centre of mass, of the scene's steel
// (material -1 where the scene has none) (the box drop's test and example).
ToolSpec dropBoxTool(const Model& model);

}  // namespace dem::scenes
