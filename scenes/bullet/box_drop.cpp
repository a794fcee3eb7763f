#include "scenes/bullet/box_drop.hpp"

#include "dem/bullet_coupling.hpp"
#include "dem/packing.hpp"

namespace dem::scenes {

double bedSurfaceUnder(const World& w, const Aabb& container, double cx, double cy, double hx,
                       double hy) {
  Aabb foot = container;
  foot.lo.x() = cx - hx;
  foot.hi.x() = cx + hx;
  foot.lo.y() = cy - hy;
  foot.hi.y() = cy + hy;
  return measureSurface(w.particles(), foot, 4, 4).mean();
}

btRigidBody* addDropBox(BulletWorld& bullet, const Model& model, double surface) {
  const Vec3 c = 0.5 * (model.container.lo + model.container.hi);
  const Vec3 start(c.x(), c.y(), surface + kDropBoxGap + kDropBoxHalf.z());
  return bullet.addBox(kDropBoxHalf, kDropBoxMass, transformToBullet(start, Quat::Identity()));
}

ToolSpec dropBoxTool(const Model& model) {
  ToolSpec spec;
  spec.name = "box";
  spec.meshData = boxToolMesh(kDropBoxHalf);
  spec.material = model.materials.find("steel");
  return spec;
}

}  // namespace dem::scenes
