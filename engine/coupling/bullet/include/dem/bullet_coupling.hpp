#pragma once
// Two-way coupling of mesh tools (dem/tool.hpp) with rigid bodies of a Bullet
// btDiscreteDynamicsWorld (Bullet 3.x). This header and its library (target dem::bullet) are
// the only parts of the engine that know Bullet; the core (dem::engine) never needs it.
//
// A coupled tool is a btRigidBody of the host's dynamics world. One host step of H = k dt
// (k DEM substeps of the DEM world's step dt) goes:
//
//   1. each tool is sent (setToolTarget) toward its body's pose predicted at t + H with the
//      body's present twist (constant linear and angular velocity of the centre of mass);
//   2. the DEM world steps k substeps, the tool pose interpolated across them;
//   3. the impulse-consistent mean force and torque over those substeps (toolMeanWrench,
//      torque about the body's centre of mass, world frame) go to the body through
//      applyCentralForce / applyTorque; Bullet clears applied forces in every stepSimulation,
//      so they are applied anew before each one;
//   4. Bullet steps H once: stepSimulation(H, 0) (with the default maxSubSteps Bullet would
//      accumulate tiny steps toward 1/60 s and not step at all).
//
// Why predict rather than lag: the impulse the particles gave the tool over [t, t + H] goes to
// the body over the same interval (momentum is exchanged in step), and the tool's path differs
// from the body's by (v(t + H) - v(t)) H only, which does not accumulate (each target starts
// from the tool's pose now and aims at the body's). For a contact spring K the force is then
// taken about half a step ahead, which damps (damping ratio about omega H / 4) instead of
// pumping energy in as a force lagged by one host step would.
//
// Frames: Bullet's body transform is its centre-of-mass frame. The tool (mesh) frame sits at
// `toolInBody` in that frame: tool pose = body pose * toolInBody. addTool sets the tool's report
// point (ToolReportSpec::point) to the centre of mass, so the tool's torque is the torque about
// the centre of mass; bind() takes any tool and moves its torque to the centre of mass.
//
// Bodies: dynamic bodies get the forces and are kept awake (DISABLE_DEACTIVATION: a sleeping
// body ignores forces). Static and kinematic bodies (mass 0) drive their tool through their
// pose and velocity but receive nothing; their wrench is still reported.
//
// Precision: Bullet's Debian build is single precision (btScalar = float): poses come back
// rounded to about 1e-7 relative (4 nm at 3 cm from the origin). The DEM side stays in double.
// Results do not depend on the OpenMP thread count (Bullet runs on the calling thread).
//
// Host loop:
//
//   dem::World world(model);  ... bed ...
//   btDiscreteDynamicsWorld bullet(...);  bullet.addRigidBody(box);
//   dem::BulletCoupling coupling(world, bullet);
//   dem::Result<dem::ToolId> id = coupling.addTool(boxSpec, box);   // mesh frame = COM frame
//   for (...) {
//     coupling.step(k);                           // advance(k) + bullet.stepSimulation(k dt, 0)
//     dem::Wrench w = coupling.wrench(0);         // mean over the k substeps, about the COM
//   }
#include <cstdint>
#include <vector>

#include <btBulletDynamicsCommon.h>

#include "dem/error.hpp"
#include "dem/math.hpp"
#include "dem/tool.hpp"
#include "dem/world.hpp"

namespace dem {

inline btVector3 toBullet(const Vec3& v) { return btVector3(btScalar(v.x()), btScalar(v.y()), btScalar(v.z())); }
inline btQuaternion toBullet(const Quat& q) {
  return btQuaternion(btScalar(q.x()), btScalar(q.y()), btScalar(q.z()), btScalar(q.w()));
}
inline Vec3 fromBullet(const btVector3& v) { return Vec3(double(v.x()), double(v.y()), double(v.z())); }
inline Quat fromBullet(const btQuaternion& q) {
  return Quat(double(q.w()), double(q.x()), double(q.y()), double(q.z())).normalized();
}
// A btTransform as a ToolPose (no twist).
ToolPose poseFromBullet(const btTransform& t);
btTransform transformToBullet(const Vec3& position, const Quat& orientation);
// The 12 outward triangles of the box [-h, h] (metres): the tool mesh of a btBoxShape(h),
// whose frame is its centre of mass (use with ToolSpec::scale = 1).
ToolMeshData boxToolMesh(const Vec3& halfExtents);

class BulletCoupling {
 public:
  // Both worlds must outlive the coupling; bodies must stay alive while bound.
  BulletCoupling(World& dem, btDiscreteDynamicsWorld& bullet);

  // Adds `spec` to the DEM world as a host-driven tool bound to `body`: its pose is set to
  // body pose * toolInBody (spec.position, spec.orientation and spec.motion are replaced), its
  // report point to the body's centre of mass. Errors: a null body, or addTool's.
  Result<ToolId> addTool(ToolSpec spec, btRigidBody* body,
                         const btTransform& toolInBody = btTransform::getIdentity());
  // Binds a tool the DEM world already has (its motion becomes host-driven from the next
  // advance; its torque is moved from its report point to the centre of mass). The tool
  // should already sit at body pose * toolInBody: it is not teleported, it moves there over
  // the next host step.
  Status bind(ToolId tool, btRigidBody* body,
              const btTransform& toolInBody = btTransform::getIdentity());

  // Steps 1-3 of the header comment: targets, `substeps` DEM steps, forces applied to the
  // bodies. Call right before bullet.stepSimulation(hostStep(substeps), 0).
  Status advance(int64_t substeps);
  // advance(substeps), then bullet.stepSimulation(hostStep(substeps), 0).
  Status step(int64_t substeps);
  // H = substeps * the DEM step, s (resolving the DEM step first when it is not yet).
  double hostStep(int64_t substeps);

  std::size_t size() const { return links_.size(); }
  ToolId tool(std::size_t k) const { return links_[k].tool; }
  btRigidBody* body(std::size_t k) const { return links_[k].body; }
  // The mean force and torque of the last advance (about the centre of mass, world frame):
  // what was applied to body k.
  const Wrench& wrench(std::size_t k) const { return links_[k].wrench; }
  // The body's centre of mass and the tool frame's pose as the DEM world has them now (the
  // end of the last advance's path), world frame.
  Vec3 toolCenterOfMass(std::size_t k) const;

 private:
  struct Link {
    ToolId tool;
    btRigidBody* body = nullptr;
    Vec3 offsetX = Vec3::Zero();       // tool frame origin in the COM frame
    Quat offsetQ = Quat::Identity();   // tool frame orientation in the COM frame
    Vec3 comInTool = Vec3::Zero();     // centre of mass in the tool frame
    Wrench wrench;
  };
  World* dem_;
  btDiscreteDynamicsWorld* bullet_;
  std::vector<Link> links_;
};

}  // namespace dem
