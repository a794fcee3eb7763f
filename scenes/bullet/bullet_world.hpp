#pragma once
// A Bullet dynamics world and everything added to it, owned together.
#include <memory>
#include <vector>

#include <btBulletDynamicsCommon.h>

#include "dem/math.hpp"

namespace dem::scenes {

// Bullet's world with the configuration, dispatcher, broadphase and solver it is built on,
// and the shapes, motion states, bodies and constraints added to it: Bullet's objects do not
// own each other, so they live and die here together, constraints and bodies leaving the
// world first (bullet_coupling_test, dem_bullet_examples).
struct BulletWorld {
  btDefaultCollisionConfiguration config;
  btCollisionDispatcher dispatcher{&config};
  btDbvtBroadphase broadphase;
  btSequentialImpulseConstraintSolver solver;
  btDiscreteDynamicsWorld world{&dispatcher, &broadphase, &solver, &config};
  std::vector<std::unique_ptr<btCollisionShape>> shapes;
  std::vector<std::unique_ptr<btDefaultMotionState>> states;
  std::vector<std::unique_ptr<btRigidBody>> bodies;
  std::vector<std::unique_ptr<btTypedConstraint>> constraints;

  explicit BulletWorld(const Vec3& gravity);
  ~BulletWorld();
  BulletWorld(const BulletWorld&) = delete;
  BulletWorld& operator=(const BulletWorld&) = delete;

  // A rigid body of `shape`, `mass` (kg) and principal moments `inertia` (kg m^2) at `pose`
  // (its centre of mass frame), added to the world; it lives as long as this.
  btRigidBody* addBody(std::unique_ptr<btCollisionShape> shape, double mass,
                       const btVector3& inertia, const btTransform& pose);
  // A solid box of half extents `half` (m) and `mass` (kg) at `pose`, added to the world.
  btRigidBody* addBox(const Vec3& half, double mass, const btTransform& pose);
  // Adds `c` to the world (with no collisions between the bodies it links when asked).
  void addConstraint(std::unique_ptr<btTypedConstraint> c, bool noCollisionBetweenLinked);
};

}  // namespace dem::scenes
