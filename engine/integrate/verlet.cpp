#include "core/parallel.hpp"
#include "integrate/verlet.hpp"

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

namespace dem {

namespace {

// Plain restrict pointers and an omp simd loop, like kickDrift: through the vectors'
// operator[] the compiler cannot tell the arrays apart, and the loop stayed scalar, with
// every store reloading what followed it (5.7% of a 2-thread plate drag's samples against
// kickDrift's 2.3%, which does more; docs/performance.md#kick-loops).
template <bool kGravity, bool kRotation>
void kickRange(ParticleState& p, double h, const Vec3& g, int64_t i0, int64_t i1) {
  const double gx = g.x(), gy = g.y(), gz = g.z();
  double* __restrict vx = p.vx.data();
  double* __restrict vy = p.vy.data();
  double* __restrict vz = p.vz.data();
  double* __restrict wx = p.wx.data();
  double* __restrict wy = p.wy.data();
  double* __restrict wz = p.wz.data();
  const double* __restrict fx = p.fx.data();
  const double* __restrict fy = p.fy.data();
  const double* __restrict fz = p.fz.data();
  const double* __restrict tx = p.tx.data();
  const double* __restrict ty = p.ty.data();
  const double* __restrict tz = p.tz.data();
  const double* __restrict im = p.invMass.data();
  const double* __restrict rad = p.radius.data();
#pragma omp simd
  for (int64_t i = i0; i < i1; ++i) {
    const double s = h * im[i];
    double ux = vx[i] + s * fx[i], uy = vy[i] + s * fy[i], uz = vz[i] + s * fz[i];
    if constexpr (kGravity) {
      ux += h * gx;
      uy += h * gy;
      uz += h * gz;
    }
    vx[i] = ux;
    vy[i] = uy;
    vz[i] = uz;
    if constexpr (kRotation) {
      const double q = h * ParticleState::invInertiaOf(im[i], rad[i]);
      wx[i] += q * tx[i];
      wy[i] += q * ty[i];
      wz[i] += q * tz[i];
    }
  }
}

template <bool kGravity, bool kRotation>
void halfKick(ParticleState& p, double h, const Vec3& g, const ThreadSplit& split) {
  const int64_t n = int64_t(p.size());
#pragma omp parallel if (n > kParallelMin)
  {
    const auto [i0, i1] = split.range(omp_get_thread_num(), omp_get_num_threads(), n);
    kickRange<kGravity, kRotation>(p, h, g, i0, i1);
  }
}

// The first half of a step on particles [i0, i1): half-kick, drift, and the largest squared
// displacement since ref (NaN when a position is not finite); with kTwice, the closing
// half-kick of the step before first, with the same force (kickKickDrift). Its kick is
// halfKick's, written out again over the same restrict pointers (it must give the same
// numbers as a kick then a drift): one kick body shared through a struct of pointers made a
// whole plate drag 6-9% slower on 1 and 2 threads, the compiler no longer telling the arrays
// apart (docs/performance.md#kick-loops).
template <bool kGravity, bool kRotation, bool kTwice>
double kickDriftRange(ParticleState& p, double h, double dt, const Vec3& g,
                      const ReferencePositions& ref, int64_t i0, int64_t i1) {
  const double gx = g.x(), gy = g.y(), gz = g.z();
  double* __restrict x = p.x.data();
  double* __restrict y = p.y.data();
  double* __restrict z = p.z.data();
  double* __restrict vx = p.vx.data();
  double* __restrict vy = p.vy.data();
  double* __restrict vz = p.vz.data();
  double* __restrict wx = p.wx.data();
  double* __restrict wy = p.wy.data();
  double* __restrict wz = p.wz.data();
  const double* __restrict fx = p.fx.data();
  const double* __restrict fy = p.fy.data();
  const double* __restrict fz = p.fz.data();
  const double* __restrict tx = p.tx.data();
  const double* __restrict ty = p.ty.data();
  const double* __restrict tz = p.tz.data();
  const double* __restrict im = p.invMass.data();
  const double* __restrict rad = p.radius.data();
  const float* __restrict rx = ref.x;
  const float* __restrict ry = ref.y;
  const float* __restrict rz = ref.z;
  const double ox = ref.origin[0], oy = ref.origin[1], oz = ref.origin[2];
  double m = 0.0;
  int bad = 0;  // a max reduction drops NaN, so non-finite positions are counted apart
#pragma omp simd reduction(max : m) reduction(| : bad)
  for (int64_t i = i0; i < i1; ++i) {
    const double s = h * im[i];
    double ux = vx[i], uy = vy[i], uz = vz[i];
    for (int k = 0; k < (kTwice ? 2 : 1); ++k) {  // the same operations as separate sweeps
      ux = ux + s * fx[i];
      uy = uy + s * fy[i];
      uz = uz + s * fz[i];
      if constexpr (kGravity) {
        ux += h * gx;
        uy += h * gy;
        uz += h * gz;
      }
    }
    vx[i] = ux;
    vy[i] = uy;
    vz[i] = uz;
    if constexpr (kRotation) {
      const double q = h * ParticleState::invInertiaOf(im[i], rad[i]);
      double sx = wx[i], sy = wy[i], sz = wz[i];
      for (int k = 0; k < (kTwice ? 2 : 1); ++k) {
        sx = sx + q * tx[i];
        sy = sy + q * ty[i];
        sz = sz + q * tz[i];
      }
      wx[i] = sx;
      wy[i] = sy;
      wz[i] = sz;
    }
    const double px = x[i] + dt * ux, py = y[i] + dt * uy, pz = z[i] + dt * uz;
    x[i] = px;
    y[i] = py;
    z[i] = pz;
    const double dx = (px - ox) - double(rx[i]), dy = (py - oy) - double(ry[i]),
                 dz = (pz - oz) - double(rz[i]);
    const double d2 = dx * dx + dy * dy + dz * dz;
    bad |= !(d2 <= std::numeric_limits<double>::max());  // NaN or inf
    m = std::max(m, d2);
  }
  return bad ? std::numeric_limits<double>::quiet_NaN() : m;
}

// The first half of a step over all particles, each thread on its run of the split.
template <bool kGravity, bool kRotation>
double kickDrift(ParticleState& p, double h, double dt, const Vec3& g,
                 const ReferencePositions& ref, const ThreadSplit& split) {
  const int64_t n = int64_t(p.size());
  double m = 0.0;
  int bad = 0;
#pragma omp parallel if (n > kParallelMin) reduction(max : m) reduction(| : bad)
  {
    const auto [i0, i1] = split.range(omp_get_thread_num(), omp_get_num_threads(), n);
    const double r = kickDriftRange<kGravity, kRotation, false>(p, h, dt, g, ref, i0, i1);
    bad |= std::isnan(r);
    m = std::max(m, std::isnan(r) ? 0.0 : r);
  }
  return bad ? std::numeric_limits<double>::quiet_NaN() : m;
}

template <bool kGravity, bool kRotation>
double kickKickDrift(ParticleState& p, double h, double dt, const Vec3& g,
                     const ReferencePositions& ref, int64_t i0, int64_t i1) {
  return kickDriftRange<kGravity, kRotation, true>(p, h, dt, g, ref, i0, i1);
}

}  // namespace

KickKickDriftKernel selectKickKickDrift(bool gravity, bool rotation) {
  static constexpr KickKickDriftKernel kTable[2][2] = {
      {&kickKickDrift<false, false>, &kickKickDrift<false, true>},
      {&kickKickDrift<true, false>, &kickKickDrift<true, true>}};
  return kTable[gravity][rotation];
}

KickDriftKernel selectKickDrift(bool gravity, bool rotation) {
  static constexpr KickDriftKernel kTable[2][2] = {
      {&kickDrift<false, false>, &kickDrift<false, true>},
      {&kickDrift<true, false>, &kickDrift<true, true>}};
  return kTable[gravity][rotation];
}

KickRangeKernel selectKickRange(bool gravity, bool rotation) {
  static constexpr KickRangeKernel kTable[2][2] = {
      {&kickRange<false, false>, &kickRange<false, true>},
      {&kickRange<true, false>, &kickRange<true, true>}};
  return kTable[gravity][rotation];
}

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
