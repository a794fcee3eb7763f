#include "scenes/tool_scenes.hpp"

#include <numbers>

#include "scenes/tool_meshes.hpp"

namespace dem::scenes {

std::shared_ptr<Model> toolModel(bool friction, bool rolling, bool gravity, double kn, double e) {
  auto m = beadsAndWallModel({"glass", kGlassDensity}, "steel",
                             pairParams(kn, 0.25 * kn, e, 0.3, 0.03));
  m->effects.friction = friction;
  m->effects.rolling = rolling;
  m->effects.rotation = friction || rolling;
  m->effects.gravity = gravity;
  m->gravity = gravity ? Vec3(0, 0, -9.81) : Vec3::Zero();
  m->timeStep.dt = 1e-6;
  return m;
}

double glassSphereMass(double r) {
  return 4.0 / 3.0 * std::numbers::pi * r * r * r * kGlassDensity;
}

ToolSpec toolSpecFrom(const ToolMeshData& d, int material) {
  ToolSpec s;
  s.meshData = d;
  s.material = material;
  return s;
}

ToolSpec rampingSheet() {
  ToolSpec a = toolSpecFrom(planeMesh(-0.02, 0.02, -0.02, 0.02, 8, 8));
  a.name = "sheet";
  a.orientation = Quat(Eigen::AngleAxisd(0.2, Vec3::UnitX()));
  a.motion.kind = ToolMotionSpec::Kind::Ramp;
  a.motion.velocity = Vec3(0.05, 0, 0.02);
  a.motion.accelTime = 0.002;
  return a;
}

}  // namespace dem::scenes
