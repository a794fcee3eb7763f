// Prescribed tool motion (tool_motion.hpp).
#include "tool/tool_motion.hpp"

#include <algorithm>
#include <cmath>

namespace dem {

Quat rotateBy(const Quat& q, const Vec3& w, double t) {
  const double a = w.norm() * t;
  if (a == 0.0) return q;
  return (Quat(Eigen::AngleAxisd(a, w.normalized())) * q).normalized();
}

double rotationAngle(const Quat& a, const Quat& b) {
  return a.angularDistance(b);
}

ToolPose interpolatePose(const Vec3& xa, const Quat& qa, const Vec3& xb, const Quat& qb,
                         double f, double duration) {
  ToolPose p;
  p.position = xa + f * (xb - xa);
  // shortest way round: q and -q are the same rotation
  const Quat qbs = qa.dot(qb) < 0.0 ? Quat(-qb.coeffs()) : qb;
  p.orientation = qa.slerp(f, qbs).normalized();
  if (duration > 0.0) {
    p.velocity = (xb - xa) / duration;
    // the world-frame rotation qb qa^-1 as axis * angle, covered at a constant rate
    const Eigen::AngleAxisd d(qbs * qa.conjugate());
    double ang = d.angle();
    Vec3 axis = d.axis();
    if (ang > M_PI) ang -= 2.0 * M_PI;
    p.angularVelocity = ang == 0.0 ? Vec3::Zero() : Vec3(axis * (ang / duration));
  }
  return p;
}

ToolPose evaluateMotion(const ToolMotionSpec& m, const ToolPose& start, double tau) {
  ToolPose p;
  p.position = start.position;
  p.orientation = start.orientation;
  switch (m.kind) {
    case ToolMotionSpec::Kind::Fixed:
    case ToolMotionSpec::Kind::Host:
      return p;
    case ToolMotionSpec::Kind::Ramp: {
      // uniform acceleration V/t_a from rest over t_a, then constant V (paper §3)
      if (tau <= 0.0) return p;
      const double ta = m.accelTime;
      if (tau < ta) {
        p.position += (0.5 * tau * tau / ta) * m.velocity;
        p.velocity = (tau / ta) * m.velocity;
      } else {
        p.position += (tau - 0.5 * ta) * m.velocity;
        p.velocity = m.velocity;
      }
      return p;
    }
    case ToolMotionSpec::Kind::Waypoints: {
      const auto& w = m.waypoints;
      if (w.empty()) return p;
      if (tau <= w.front().time) {
        p.position = w.front().position;
        p.orientation = w.front().orientation;
        return p;
      }
      if (tau >= w.back().time) {
        p.position = w.back().position;
        p.orientation = w.back().orientation;
        return p;
      }
      const auto it = std::upper_bound(w.begin(), w.end(), tau,
                                       [](double t, const ToolWaypoint& a) { return t < a.time; });
      const ToolWaypoint& b = *it;
      const ToolWaypoint& a = *(it - 1);
      const double dur = b.time - a.time;
      return interpolatePose(a.position, a.orientation, b.position, b.orientation,
                             (tau - a.time) / dur, dur);
    }
  }
  return p;
}

}  // namespace dem
