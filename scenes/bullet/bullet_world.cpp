#include "scenes/bullet/bullet_world.hpp"

#include "dem/bullet_coupling.hpp"

namespace dem::scenes {

BulletWorld::BulletWorld(const Vec3& gravity) { world.setGravity(toBullet(gravity)); }

BulletWorld::~BulletWorld() {
  for (auto& c : constraints) world.removeConstraint(c.get());
  for (auto& b : bodies) world.removeRigidBody(b.get());
}

btRigidBody* BulletWorld::addBody(std::unique_ptr<btCollisionShape> shape, double mass,
                                  const btVector3& inertia, const btTransform& pose) {
  shapes.push_back(std::move(shape));
  states.push_back(std::make_unique<btDefaultMotionState>(pose));
  btRigidBody::btRigidBodyConstructionInfo info(btScalar(mass), states.back().get(),
                                                shapes.back().get(), inertia);
  bodies.push_back(std::make_unique<btRigidBody>(info));
  world.addRigidBody(bodies.back().get());
  return bodies.back().get();
}

btRigidBody* BulletWorld::addBox(const Vec3& half, double mass, const btTransform& pose) {
  auto shape = std::make_unique<btBoxShape>(toBullet(half));
  btVector3 inertia(0, 0, 0);
  shape->calculateLocalInertia(btScalar(mass), inertia);
  return addBody(std::move(shape), mass, inertia, pose);
}

void BulletWorld::addConstraint(std::unique_ptr<btTypedConstraint> c,
                                bool noCollisionBetweenLinked) {
  world.addConstraint(c.get(), noCollisionBetweenLinked);
  constraints.push_back(std::move(c));
}

}  // namespace dem::scenes
