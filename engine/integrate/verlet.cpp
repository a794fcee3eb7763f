#include "core/parallel.hpp"
#include "integrate/verlet.hpp"

namespace dem {

namespace {

template <bool kGravity, bool kRotation>
void halfKick(ParticleState& p, double h, const Vec3& g) {
  const int64_t n = int64_t(p.size());
  const double gx = g.x(), gy = g.y(), gz = g.z();
#pragma omp parallel for schedule(static) if (n > kParallelMin)
  for (int64_t i = 0; i < n; ++i) {
    const double s = h * p.invMass[i];
    p.vx[i] += s * p.fx[i];
    p.vy[i] += s * p.fy[i];
    p.vz[i] += s * p.fz[i];
    if constexpr (kGravity) {
      p.vx[i] += h * gx;
      p.vy[i] += h * gy;
      p.vz[i] += h * gz;
    }
    if constexpr (kRotation) {
      const double q = h * p.invInertia[i];
      p.wx[i] += q * p.tx[i];
      p.wy[i] += q * p.ty[i];
      p.wz[i] += q * p.tz[i];
    }
  }
}

}  // namespace

KickKernel selectKick(bool gravity, bool rotation) {
  static constexpr KickKernel kTable[2][2] = {
      {&halfKick<false, false>, &halfKick<false, true>},
      {&halfKick<true, false>, &halfKick<true, true>}};
  return kTable[gravity][rotation];
}

void drift(ParticleState& p, double dt) {
  const int64_t n = int64_t(p.size());
#pragma omp parallel for schedule(static) if (n > kParallelMin)
  for (int64_t i = 0; i < n; ++i) {
    p.x[i] += dt * p.vx[i];
    p.y[i] += dt * p.vy[i];
    p.z[i] += dt * p.vz[i];
  }
}

}  // namespace dem
