// Whether running several steps in one sweep over the particles (time skewing) makes the cost
// per particle-step of a bed larger than the caches that of a bed inside them: the question
// behind a flat cost from 1e4 to 1e6 particles (docs/performance.md#step-model).
//
// A stand-alone model of the engine's step, not the engine: a jittered cubic lattice of
// spheres, each touching its 6 face neighbours (3 pairs a particle in a half list, about the
// engine's beds at rest), the engine's contact law (contact/contact_law.hpp: normal, tangential
// and rolling spring-dashpot-sliders with history) on structure-of-arrays state, chunks of 512
// particles as in the engine: a chunk's pairs in one vectorisable loop (results in single
// precision), its particles' own rows summed, their in-pairs gathered, and their kick-drift
// at once (each particle's pairs are all done after its own chunk: the half list's owner is
// the lower slot). Every pair of the list is evaluated; all touch at the start, and the law's
// springs keep the lattice together over a timing's few hundred steps.
//
// HISTORY "inplace" updates each pair's history where it is; "two" reads it from one array
// and writes it to the other, by the step's parity (the engine's last and next blocks).
// KICK "chunk" kick-drifts a chunk's particles right after their sums; "sweep" does all of
// them after the step's chunk loop (what the engine did before its owned part moved into the
// loop: docs/performance.md#owned-part), at depth 1 only.
//
// Depth D > 1 runs D steps in one sweep: step n + d works on chunk s - d L while step n works
// on chunk s, where L chunks cover the farthest partner. Then step n + d reads only particles
// that step n + d - 1 has finished, step n + d - 1 never reads a particle that step n + d has
// moved, and the data step n + d needs was touched L chunks earlier (in the L3, not in memory).
// Every pair and every particle does the same operations in the same order at any depth, so
// the final state is the same bit for bit (the checksum printed says so).
//
// Orders: "slab" sorts by lattice x first (a plane of the bed a slab; partners lie within one
// plane ahead), "morton" interleaves the three lattice indices (the engine's sort; there the
// farthest partner is half the bed away, so only depth 1 is meaningful).
//
//   g++ -O3 -march=native -ffp-contract=off -fno-math-errno -std=c++20 -Iengine -Iengine/include
//       bench/diagnostics/time_skew.cpp -o /tmp/time_skew
//   taskset -c 0 /tmp/time_skew NX NY NZ STEPS ORDER DEPTH HISTORY KICK [REPS]
//   e.g. /tmp/time_skew 200 200 25 24 slab 2 inplace chunk
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <random>
#include <string>
#include <vector>

#include "contact/contact_law.hpp"
#include "neighbor/spatial_sort.hpp"  // (spread3, header only)

namespace {

constexpr int64_t kChunk = 512;

struct Bed {
  int64_t n = 0, np = 0;
  std::vector<double> x, y, z, vx, vy, vz, wx, wy, wz, rad, im, iI;
  std::vector<double> fx, fy, fz, tx, ty, tz;
  std::vector<int32_t> rowStart, partner, inStart, inPair;  // half list, owner = lower slot
  // 6 components x np: in place (hist[0] only), or read from one and written to the other
  std::vector<double> hist[2];
  bool twoHistories = false;
  std::vector<float> res[2];                                 // 6 components x np, by parity
};

Bed makeBed(int nx, int ny, int nz, bool slab) {
  Bed b;
  b.n = int64_t(nx) * ny * nz;
  const double r = 0.4e-3, a = 2.0 * r * (1.0 - 1e-4), density = 2500.0;
  // the slot of each lattice site
  std::vector<std::pair<uint64_t, int64_t>> key(std::size_t(b.n));
  const auto site = [&](int ix, int iy, int iz) { return (int64_t(ix) * ny + iy) * nz + iz; };
  for (int ix = 0; ix < nx; ++ix)
    for (int iy = 0; iy < ny; ++iy)
      for (int iz = 0; iz < nz; ++iz) {
        const uint64_t yz = dem::spread3(iy) << 1 | dem::spread3(iz);
        const uint64_t m = slab ? uint64_t(ix) << 42 | yz : dem::spread3(ix) << 2 | yz;
        key[std::size_t(site(ix, iy, iz))] = {m, site(ix, iy, iz)};
      }
  std::sort(key.begin(), key.end());
  std::vector<int32_t> slotOf(std::size_t(b.n));
  for (int64_t s = 0; s < b.n; ++s) slotOf[std::size_t(key[std::size_t(s)].second)] = int32_t(s);
  for (auto* v : {&b.x, &b.y, &b.z, &b.vx, &b.vy, &b.vz, &b.wx, &b.wy, &b.wz, &b.rad, &b.im, &b.iI,
                  &b.fx, &b.fy, &b.fz, &b.tx, &b.ty, &b.tz})
    v->assign(std::size_t(b.n), 0.0);
  std::mt19937_64 rng(42);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int ix = 0; ix < nx; ++ix)
    for (int iy = 0; iy < ny; ++iy)
      for (int iz = 0; iz < nz; ++iz) {
        const std::size_t s = std::size_t(slotOf[std::size_t(site(ix, iy, iz))]);
        b.x[s] = ix * a + 1e-8 * u(rng);
        b.y[s] = iy * a + 1e-8 * u(rng);
        b.z[s] = iz * a + 1e-8 * u(rng);
        b.vx[s] = 1e-4 * u(rng);
        b.vy[s] = 1e-4 * u(rng);
        b.vz[s] = 1e-4 * u(rng);
        b.wx[s] = 0.1 * u(rng);
        b.wy[s] = 0.1 * u(rng);
        b.wz[s] = 0.1 * u(rng);
        b.rad[s] = r * (1.0 + 1e-5 * u(rng));
        const double m = density * 4.0 / 3.0 * M_PI * std::pow(b.rad[s], 3);
        b.im[s] = 1.0 / m;
        b.iI[s] = 1.0 / (0.4 * m * b.rad[s] * b.rad[s]);
      }
  // rows: each slot's face neighbours of higher slot, ascending
  std::vector<std::vector<int32_t>> rows(std::size_t(b.n));
  for (int ix = 0; ix < nx; ++ix)
    for (int iy = 0; iy < ny; ++iy)
      for (int iz = 0; iz < nz; ++iz) {
        const int32_t s = slotOf[std::size_t(site(ix, iy, iz))];
        const int d[6][3] = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}};
        for (const auto& e : d) {
          const int jx = ix + e[0], jy = iy + e[1], jz = iz + e[2];
          if (jx < 0 || jy < 0 || jz < 0 || jx >= nx || jy >= ny || jz >= nz) continue;
          const int32_t t = slotOf[std::size_t(site(jx, jy, jz))];
          if (t > s) rows[std::size_t(s)].push_back(t);
        }
        std::sort(rows[std::size_t(s)].begin(), rows[std::size_t(s)].end());
      }
  b.rowStart.assign(std::size_t(b.n) + 1, 0);
  for (int64_t i = 0; i < b.n; ++i)
    b.rowStart[std::size_t(i) + 1] = b.rowStart[std::size_t(i)] + int32_t(rows[std::size_t(i)].size());
  b.np = b.rowStart.back();
  b.partner.reserve(std::size_t(b.np));
  for (const auto& row : rows) b.partner.insert(b.partner.end(), row.begin(), row.end());
  // in-pairs: for each slot, the pairs where it is the partner, by ascending owner
  b.inStart.assign(std::size_t(b.n) + 1, 0);
  for (int32_t j : b.partner) ++b.inStart[std::size_t(j) + 1];
  for (int64_t i = 0; i < b.n; ++i) b.inStart[std::size_t(i) + 1] += b.inStart[std::size_t(i)];
  b.inPair.resize(std::size_t(b.np));
  std::vector<int32_t> fill(b.inStart.begin(), b.inStart.end() - 1);
  for (int64_t i = 0; i < b.n; ++i)
    for (int32_t k = b.rowStart[std::size_t(i)]; k < b.rowStart[std::size_t(i) + 1]; ++k)
      b.inPair[std::size_t(fill[std::size_t(b.partner[std::size_t(k)])]++)] = k;
  for (auto& v : b.hist) v.assign(std::size_t(6 * b.np), 0.0);
  for (auto& v : b.res) v.assign(std::size_t(6 * b.np), 0.0f);
  return b;
}

// Per-thread scratch of one chunk: the pairs' owners and the owners' torque directions.
struct Scratch {
  std::vector<int32_t> owner;
  std::vector<float> to;
};

// One chunk of one step: the law of its pairs, its particles' sums, their kick-drift.
void kickDrift(Bed& b, int64_t i0, int64_t i1, double dt);

void chunkStep(Bed& b, int64_t c, int parity, const dem::PairParams& pp, double dt, Scratch& s,
               bool kick) {
  const int64_t i0 = c * kChunk, i1 = std::min(b.n, i0 + kChunk);
  const int64_t k0 = b.rowStart[std::size_t(i0)], k1 = b.rowStart[std::size_t(i1)], m = k1 - k0;
  int32_t* __restrict own = s.owner.data();
  for (int64_t i = i0; i < i1; ++i)
    for (int32_t k = b.rowStart[std::size_t(i)]; k < b.rowStart[std::size_t(i) + 1]; ++k)
      own[k - k0] = int32_t(i);
  const double *__restrict x = b.x.data(), *__restrict y = b.y.data(), *__restrict z = b.z.data();
  const double *__restrict vx = b.vx.data(), *__restrict vy = b.vy.data(),
               *__restrict vz = b.vz.data();
  const double *__restrict wx = b.wx.data(), *__restrict wy = b.wy.data(),
               *__restrict wz = b.wz.data();
  const double *__restrict rad = b.rad.data(), *__restrict im = b.im.data();
  const int32_t* __restrict par = b.partner.data();
  const double* __restrict hin = b.hist[b.twoHistories ? parity ^ 1 : 0].data();
  double* __restrict h = b.hist[b.twoHistories ? parity : 0].data();
  float* __restrict out = b.res[parity].data();
  float* __restrict to = s.to.data();
  const int64_t np = b.np;
#pragma GCC ivdep
  for (int64_t q = 0; q < m; ++q) {
    const int64_t k = k0 + q;
    const int32_t i = own[q], j = par[k];
    const double dx = x[i] - x[j], dy = y[i] - y[j], dz = z[i] - z[j];
    const double ri = rad[i], rj = rad[j], rs = ri + rj;
    const double d = std::sqrt(dx * dx + dy * dy + dz * dz), inv = 1.0 / d;
    dem::ContactGeometry g;
    g.nx = dx * inv;
    g.ny = dy * inv;
    g.nz = dz * inv;
    g.overlap = rs - d;
    double ux = vx[i] - vx[j], uy = vy[i] - vy[j], uz = vz[i] - vz[j];
    const double sx = ri * wx[i] + rj * wx[j], sy = ri * wy[i] + rj * wy[j],
                 sz = ri * wz[i] + rj * wz[j];
    ux -= sy * g.nz - sz * g.ny;
    uy -= sz * g.nx - sx * g.nz;
    uz -= sx * g.ny - sy * g.nx;
    g.vx = ux;
    g.vy = uy;
    g.vz = uz;
    g.dwx = wx[i] - wx[j];
    g.dwy = wy[i] - wy[j];
    g.dwz = wz[i] - wz[j];
    g.sqrtMass = 1.0 / std::sqrt(im[i] + im[j]);
    g.rollRadius = ri * rj / rs;
    double hl[6];
    for (int e = 0; e < 6; ++e) hl[e] = hin[e * np + k];
    const dem::ContactForce f = dem::contactLaw<true, true>(pp, dt, g, hl, hl + 3);
    for (int e = 0; e < 6; ++e) h[e * np + k] = hl[e];
    out[k] = float(f.fx);
    out[np + k] = float(f.fy);
    out[2 * np + k] = float(f.fz);
    out[3 * np + k] = float(f.utx - f.urx);
    out[4 * np + k] = float(f.uty - f.ury);
    out[5 * np + k] = float(f.utz - f.urz);
    to[q] = float(f.utx + f.urx);
    to[m + q] = float(f.uty + f.ury);
    to[2 * m + q] = float(f.utz + f.urz);
  }
  // each particle: own row (ascending partner), in-pairs (ascending owner), then kick-drift
  for (int64_t i = i0; i < i1; ++i) {
    double fx = 0, fy = 0, fz = 0, tx = 0, ty = 0, tz = 0;
    for (int32_t k = b.rowStart[std::size_t(i)]; k < b.rowStart[std::size_t(i) + 1]; ++k) {
      fx += out[k];
      fy += out[np + k];
      fz += out[2 * np + k];
      tx += to[k - k0];
      ty += to[m + k - k0];
      tz += to[2 * m + k - k0];
    }
    for (int32_t e = b.inStart[std::size_t(i)]; e < b.inStart[std::size_t(i) + 1]; ++e) {
      const int32_t k = b.inPair[std::size_t(e)];
      fx -= out[k];
      fy -= out[np + k];
      fz -= out[2 * np + k];
      tx += out[3 * np + k];
      ty += out[4 * np + k];
      tz += out[5 * np + k];
    }
    const double r = b.rad[std::size_t(i)];
    b.fx[std::size_t(i)] = fx;
    b.fy[std::size_t(i)] = fy;
    b.fz[std::size_t(i)] = fz;
    b.tx[std::size_t(i)] = r * tx;
    b.ty[std::size_t(i)] = r * ty;
    b.tz[std::size_t(i)] = r * tz;
  }
  if (kick) kickDrift(b, i0, i1, dt);
}

// leapfrog kick-drift of particles [i0, i1)
void kickDrift(Bed& b, int64_t i0, int64_t i1, double dt) {
  for (int64_t i = i0; i < i1; ++i) {
    const double a = b.im[std::size_t(i)] * dt, w = b.iI[std::size_t(i)] * dt;
    b.vx[std::size_t(i)] += a * b.fx[std::size_t(i)];
    b.vy[std::size_t(i)] += a * b.fy[std::size_t(i)];
    b.vz[std::size_t(i)] += a * b.fz[std::size_t(i)];
    b.wx[std::size_t(i)] += w * b.tx[std::size_t(i)];
    b.wy[std::size_t(i)] += w * b.ty[std::size_t(i)];
    b.wz[std::size_t(i)] += w * b.tz[std::size_t(i)];
    b.x[std::size_t(i)] += dt * b.vx[std::size_t(i)];
    b.y[std::size_t(i)] += dt * b.vy[std::size_t(i)];
    b.z[std::size_t(i)] += dt * b.vz[std::size_t(i)];
  }
}

uint64_t checksum(const Bed& b, int64_t steps) {
  uint64_t hsh = 1469598103934665603ULL;
  for (const auto* v : {&b.x, &b.y, &b.z, &b.vx, &b.vy, &b.vz, &b.wx, &b.wy, &b.wz,
                        &b.hist[b.twoHistories ? (steps - 1) & 1 : 0]})
    for (double d : *v) {
      uint64_t u;
      std::memcpy(&u, &d, 8);
      hsh = (hsh ^ u) * 1099511628211ULL;
    }
  return hsh;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 9) {
    std::fprintf(stderr,
                 "usage: %s NX NY NZ STEPS slab|morton DEPTH inplace|two chunk|sweep [REPS]\n",
                 argv[0]);
    return 2;
  }
  const int nx = std::atoi(argv[1]), ny = std::atoi(argv[2]), nz = std::atoi(argv[3]);
  const int64_t steps = std::atoll(argv[4]);
  const bool slab = std::string(argv[5]) == "slab";
  const int depth = std::atoi(argv[6]);
  const bool two = std::string(argv[7]) == "two";
  // the kick-drift of a chunk's particles right after its sums, or in a sweep of its own
  // after the step's chunks (the engine's owned part, at depth 1 only)
  const bool kickSweep = std::string(argv[8]) == "sweep";
  const int reps = argc > 9 ? std::atoi(argv[9]) : 3;
  if (kickSweep && depth != 1) {
    std::fprintf(stderr, "a kick sweep needs depth 1\n");
    return 2;
  }
  if (depth < 1 || 12 % depth != 0 || steps % depth != 0) {
    std::fprintf(stderr, "DEPTH must divide 12 and STEPS\n");
    return 2;
  }
  Bed b = makeBed(nx, ny, nz, slab);
  b.twoHistories = two;
  const int64_t nc = (b.n + kChunk - 1) / kChunk;
  // L: chunks from a chunk to the last one holding a partner of its particles, plus one
  int64_t reach = 0;
  for (int64_t i = 0; i < b.n; ++i)
    for (int32_t k = b.rowStart[std::size_t(i)]; k < b.rowStart[std::size_t(i) + 1]; ++k)
      reach = std::max<int64_t>(reach, b.partner[std::size_t(k)] / kChunk - i / kChunk);
  const int64_t lag = reach + 1;
  dem::PairParams pp;
  pp.kn = 1e5;
  pp.kt = 2.0 / 7.0 * 1e5;
  pp.e = 0.5;
  pp.muS = 0.5;
  pp.muR = 0.1;
  const double le = std::log(pp.e), factor = -2.0 * le / std::sqrt(M_PI * M_PI + le * le);
  pp.dampN = factor * std::sqrt(pp.kn);
  pp.dampT = factor * std::sqrt(pp.kt);
  pp.defined = true;
  const double dt = 1e-7;
  Scratch s;
  int64_t most = 0;
  for (int64_t c = 0; c < nc; ++c)
    most = std::max<int64_t>(most, b.rowStart[std::size_t(std::min(b.n, (c + 1) * kChunk))] -
                                       b.rowStart[std::size_t(c * kChunk)]);
  s.owner.resize(std::size_t(most));
  s.to.resize(std::size_t(3 * most));
  int64_t stepDone = 0;
  const auto sweep = [&] {  // depth steps, skewed by lag chunks each
    for (int64_t c = 0; c < nc + (depth - 1) * lag; ++c)
      for (int d = 0; d < depth; ++d) {
        const int64_t cc = c - d * lag;
        if (cc >= 0 && cc < nc)
          chunkStep(b, cc, int((stepDone + d) & 1), pp, dt, s, !kickSweep);
      }
    if (kickSweep) kickDrift(b, 0, b.n, dt);
    stepDone += depth;
  };
  for (int w = 0; w < 12; w += depth) sweep();  // warm-up (first touch), 12 steps at any depth
  double best = 1e300;
  for (int r = 0; r < reps; ++r) {
    const auto t0 = std::chrono::steady_clock::now();
    for (int64_t k = 0; k < steps; k += depth) sweep();
    const double sec = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    best = std::min(best, sec);
  }
  std::printf("n %lld pairs/particle %.2f order %s depth %d history %s kick %s lag %lld chunks: "
              "%.1f ns per particle-step (best of %d), %.1f MB, checksum after %lld steps "
              "%016llx\n",
              (long long)b.n, double(b.np) / double(b.n), slab ? "slab" : "morton", depth,
              two ? "two" : "inplace", kickSweep ? "sweep" : "chunk",
              (long long)lag, best / double(steps * b.n) * 1e9, reps,
              double(b.n) * (18 * 8 + 4 * 2) * 1e-6 + double(b.np) * (4 * 2 + 48 * (two ? 2 : 1) + 48) * 1e-6,
              (long long)stepDone, (unsigned long long)checksum(b, stepDone));
  return 0;
}
