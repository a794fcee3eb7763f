// Quaternions across the boundary, (w, x, y, z).
#include <cmath>

#include "bindings.hpp"

namespace dem::python {

Quat toQuat(const py::object& o) {
  py::array_t<double, py::array::c_style | py::array::forcecast> a(o);
  if (a.ndim() != 1 || a.shape(0) != 4)
    raise("an orientation is a unit quaternion (w, x, y, z): 4 numbers");
  const double* q = a.data();
  const Quat r(q[0], q[1], q[2], q[3]);
  const double n = r.norm();
  if (!std::isfinite(n) || std::abs(n - 1.0) > 1e-6)
    raise("an orientation is a unit quaternion (w, x, y, z); this one has norm " +
          std::to_string(n));
  return r;
}

py::array_t<double> fromQuat(const Quat& q) {
  py::array_t<double> a(4);
  double* d = a.mutable_data();
  d[0] = q.w();
  d[1] = q.x();
  d[2] = q.y();
  d[3] = q.z();
  return a;
}

}  // namespace dem::python
