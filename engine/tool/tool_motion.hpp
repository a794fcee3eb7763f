#pragma once
// Prescribed tool motion: pose and twist as exact functions of time (ToolMotionSpec).
#include "dem/tool.hpp"

namespace dem {

// The pose at tau seconds after the motion's start (tau < 0: before it), for the Fixed,
// Ramp and Waypoints kinds; `start` is the spec pose. Velocities are the time derivatives of
// the path.
ToolPose evaluateMotion(const ToolMotionSpec& m, const ToolPose& start, double tau);

// Linear interpolation of position and slerp of orientation from a to b at fraction f, with
// the constant twist that covers the way in `duration` seconds.
ToolPose interpolatePose(const Vec3& xa, const Quat& qa, const Vec3& xb, const Quat& qb,
                         double f, double duration);

// q advanced by the constant angular velocity w (world frame) for t seconds.
Quat rotateBy(const Quat& q, const Vec3& w, double t);

// Rotation angle (rad, in [0, pi]) from a to b.
double rotationAngle(const Quat& a, const Quat& b);

}  // namespace dem
