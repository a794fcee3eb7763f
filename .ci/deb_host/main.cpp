// A host of the installed Debian package: loads a scene through the public API (yaml-cpp),
// adds its tools (the plate's mesh through assimp), binds the plate to a static Bullet body
// (dem::bullet), drops one particle above the plate and steps once. Exit 0 when the step ran
// and gravity pulled the particle down; 1 with one line naming what failed otherwise.
//   deb_host SCENE.yaml      (the installed /usr/share/dem/configs/plate_drag_small.yaml)
#include <btBulletDynamicsCommon.h>

#include <cmath>
#include <cstdio>
#include <string>

#include "dem/bullet_coupling.hpp"
#include "dem/model.hpp"
#include "dem/tool.hpp"
#include "dem/world.hpp"

namespace {
int fail(const std::string& msg) {
  std::fprintf(stderr, "deb_host: %s\n", msg.c_str());
  return 1;
}
}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) return fail("expected one argument, a scene file");
  auto model = dem::loadModel(argv[1]);
  if (!model) return fail(model.error().message);
  dem::World world(*model);
  if (const dem::Status s = dem::addModelTools(world); !s) return fail(s.error().message);
  if (dem::toolCount(world) < 1) return fail(std::string(argv[1]) + " has no tool");
  const dem::ToolId plate{0};
  if (dem::toolTriangleCount(world, plate) == 0) return fail("the plate's mesh has no triangles");
  const int glass = (*model)->materials.find("glass");
  if (glass < 0) return fail(std::string(argv[1]) + " has no material 'glass'");

  btDefaultCollisionConfiguration config;
  btCollisionDispatcher dispatcher(&config);
  btDbvtBroadphase broadphase;
  btSequentialImpulseConstraintSolver solver;
  btDiscreteDynamicsWorld bullet(&dispatcher, &broadphase, &solver, &config);
  // the plate (5 x 15 x 40 mm, its mesh's origin at the centre of its lower edge) as a static
  // body, whose frame is the box's centre
  btBoxShape shape(btVector3(0.0025f, 0.0075f, 0.02f));
  const dem::ToolPose pose = dem::toolPose(world, plate);
  const dem::Vec3 up(0, 0, 0.02);
  btDefaultMotionState state(dem::transformToBullet(pose.position + up, pose.orientation));
  btRigidBody body(btRigidBody::btRigidBodyConstructionInfo(0, &state, &shape));
  bullet.addRigidBody(&body);
  dem::BulletCoupling coupling(world, bullet);
  const btTransform toolInBody = dem::transformToBullet(-up, dem::Quat::Identity());
  if (const dem::Status s = coupling.bind(plate, &body, toolInBody); !s)
    return fail(s.error().message);

  // 5 mm above the plate's top face (its mesh spans 40 mm up from its origin)
  const dem::Vec3 at = pose.position + dem::Vec3(0, 0, 0.045);
  world.addParticle(at, 0.0015, glass);
  if (const dem::Status s = coupling.step(1); !s) return fail(s.error().message);
  bullet.removeRigidBody(&body);
  const double vz = world.particles().vz[0];
  std::printf("deb_host: %zu triangles, one step of %.3g s, particle vz %.3g m/s\n",
              dem::toolTriangleCount(world, plate), world.dt(), vz);
  if (world.stepCount() != 1) return fail("expected 1 step, the world counts " +
                                          std::to_string(world.stepCount()));
  if (!(vz < 0 && std::isfinite(vz))) return fail("gravity did not pull the particle down");
  return 0;
}
