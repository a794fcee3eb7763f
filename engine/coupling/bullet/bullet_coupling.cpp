// Two-way coupling of mesh tools with Bullet rigid bodies (dem/bullet_coupling.hpp). Only the
// public tool API is used: the coupling is a host of the engine like any other.
#include "dem/bullet_coupling.hpp"

#include <string>

namespace dem {

namespace {

// q turned by the constant angular velocity w (world frame) for t seconds: exp(w t) q.
Quat advanceOrientation(const Quat& q, const Vec3& w, double t) {
  const double a = w.norm() * t;
  if (a == 0.0) return q;
  return (Quat(Eigen::AngleAxisd(a, w.normalized())) * q).normalized();
}

}  // namespace

ToolPose poseFromBullet(const btTransform& t) {
  ToolPose p;
  p.position = fromBullet(t.getOrigin());
  p.orientation = fromBullet(t.getRotation());
  return p;
}

btTransform transformToBullet(const Vec3& position, const Quat& orientation) {
  return btTransform(toBullet(orientation.normalized()), toBullet(position));
}

ToolMeshData boxToolMesh(const Vec3& h) {
  ToolMeshData d;
  for (int k = 0; k < 8; ++k)
    d.vertices.emplace_back(k & 1 ? h.x() : -h.x(), k & 2 ? h.y() : -h.y(), k & 4 ? h.z() : -h.z());
  // quads wound counter-clockwise seen from outside: -z, +z, -y, +y, -x, +x
  const int f[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4}, {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
  for (const auto& q : f) {
    d.triangles.push_back({q[0], q[1], q[2]});
    d.triangles.push_back({q[0], q[2], q[3]});
  }
  return d;
}

BulletCoupling::BulletCoupling(World& dem, btDiscreteDynamicsWorld& bullet)
    : dem_(&dem), bullet_(&bullet) {}

Result<ToolId> BulletCoupling::addTool(ToolSpec spec, btRigidBody* body,
                                       const btTransform& toolInBody) {
  if (!body) return Error{"BulletCoupling::addTool: null btRigidBody"};
  const ToolPose com = poseFromBullet(body->getCenterOfMassTransform());
  const ToolPose off = poseFromBullet(toolInBody);
  spec.position = com.position + com.orientation * off.position;
  spec.orientation = (com.orientation * off.orientation).normalized();
  spec.motion = ToolMotionSpec{};
  spec.motion.kind = ToolMotionSpec::Kind::Host;
  // the centre of mass in the tool frame: the inverse of toolInBody applied to the COM origin
  spec.report.point = -(off.orientation.conjugate() * off.position);
  Result<ToolId> id = dem::addTool(*dem_, spec);
  if (!id) return id.error();
  if (Status s = bind(*id, body, toolInBody); !s) return s.error();
  return *id;
}

Status BulletCoupling::bind(ToolId tool, btRigidBody* body, const btTransform& toolInBody) {
  if (!body) return Error{"BulletCoupling::bind: null btRigidBody"};
  if (!toolSpec(*dem_, tool))
    return Error{"BulletCoupling::bind: tool id " + std::to_string(tool.index) +
                 ": no such tool in the DEM world"};
  for (const Link& l : links_)
    if (l.tool.index == tool.index) return Error{"BulletCoupling::bind: tool already bound"};
  Link l;
  l.tool = tool;
  l.body = body;
  const ToolPose off = poseFromBullet(toolInBody);
  l.offsetX = off.position;
  l.offsetQ = off.orientation;
  l.comInTool = -(off.orientation.conjugate() * off.position);
  // a sleeping body ignores applied forces
  if (!body->isStaticOrKinematicObject()) body->setActivationState(DISABLE_DEACTIVATION);
  links_.push_back(l);
  return {};
}

double BulletCoupling::hostStep(int64_t substeps) {
  if (!(dem_->dt() > 0.0)) (void)dem_->resolveTimeStep();
  return double(substeps) * dem_->dt();
}

Status BulletCoupling::advance(int64_t substeps) {
  if (substeps < 1) return Error{"BulletCoupling::advance: substeps must be >= 1"};
  if (!(dem_->dt() > 0.0))
    if (Status s = dem_->resolveTimeStep(); !s) return s;
  const double H = double(substeps) * dem_->dt();
  // 1. targets: each body's pose at t + H with its present twist (centre of mass)
  for (const Link& l : links_) {
    const ToolPose com = poseFromBullet(l.body->getCenterOfMassTransform());
    const Vec3 v = fromBullet(l.body->getLinearVelocity());
    const Vec3 w = fromBullet(l.body->getAngularVelocity());
    const Vec3 x = com.position + H * v;
    const Quat q = advanceOrientation(com.orientation, w, H);
    if (Status s = setToolTarget(*dem_, l.tool, x + q * l.offsetX, (q * l.offsetQ).normalized(),
                                 substeps);
        !s)
      return s;
  }
  // 2. the DEM substeps
  if (Status s = dem_->step(substeps); !s) return s;
  // 3. the mean wrench since the targets were set, moved to the centre of mass, to the bodies
  for (Link& l : links_) {
    const ToolWrench m = toolMeanWrench(*dem_, l.tool);
    const ToolPose p = toolPose(*dem_, l.tool);
    const Vec3 com = p.position + p.orientation * l.comInTool;
    l.wrench.force = m.world.force;
    // zero when the report point is the centre of mass (addTool); bind() of another tool
    l.wrench.torque = m.world.torque + (m.point - com).cross(m.world.force);
    if (!l.body->isStaticOrKinematicObject()) {
      l.body->applyCentralForce(toBullet(l.wrench.force));
      l.body->applyTorque(toBullet(l.wrench.torque));
    }
  }
  return {};
}

Status BulletCoupling::step(int64_t substeps) {
  if (Status s = advance(substeps); !s) return s;
  // maxSubSteps 0: exactly one Bullet step of H, however small
  bullet_->stepSimulation(btScalar(hostStep(substeps)), 0);
  return {};
}

Vec3 BulletCoupling::toolCenterOfMass(std::size_t k) const {
  const ToolPose p = toolPose(*dem_, links_[k].tool);
  return p.position + p.orientation * links_[k].comInTool;
}

}  // namespace dem
