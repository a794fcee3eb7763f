#pragma once
// Helpers shared by the physics tests: code-built models (no YAML), a box of walls, lookup of
// particles by id (slots are re-sorted), and bitwise comparison of particle arrays by id.
#include <cstdint>
#include <cstring>
#include <memory>
#include <random>
#include <vector>

#include "dem/model.hpp"
#include "dem/world.hpp"

namespace dem::test {

inline PairParams pairParams(double kn, double kt, double e, double muS = 0.0,
                             double muR = 0.0) {
  PairParams p;
  p.kn = kn;
  p.kt = kt;
  p.e = e;
  p.muS = muS;
  p.muR = muR;
  return p;
}

// Six inward-facing walls on the faces of box, all of one material.
inline void addBoxWalls(Model& m, const Aabb& box, int material) {
  const char* names[6] = {"x-", "x+", "y-", "y+", "z-", "z+"};
  for (int a = 0; a < 3; ++a)
    for (int s = 0; s < 2; ++s) {
      Wall w;
      w.name = names[2 * a + s];
      w.point = s == 0 ? box.lo : box.hi;
      w.normal = Vec3::Zero();
      w.normal[a] = s == 0 ? 1.0 : -1.0;
      w.material = material;
      m.walls.push_back(w);
    }
  m.container = box;
}

// Glass spheres in a box of walls from the origin to `hi`, every effect on, under a gravity
// g_z (strong, so that a column collapses into a dense, contact-rich bed within a test),
// re-sorted every `sortEvery` builds (so that slot order really changes).
inline std::shared_ptr<Model> glassBoxModel(const Vec3& hi, double gz, int sortEvery) {
  auto m = std::make_shared<Model>();
  const int g = m->materials.add({"glass", 2610});
  const int wm = m->materials.add({"wall", 0.0});
  m->materials.setPair(g, g, pairParams(1e4, 2.5e3, 0.5, 0.3, 0.03));
  m->materials.setPair(g, wm, pairParams(1e4, 2.5e3, 0.5, 0.3, 0.03));
  EffectSet& e = m->effects;
  e.gravity = e.rotation = e.friction = e.rolling = e.walls = true;
  Aabb box;
  box.lo = Vec3::Zero();
  box.hi = hi;
  addBoxWalls(*m, box, wm);
  m->gravity = Vec3(0, 0, gz);
  m->timeStep.fractionOfContactTime = 0.05;
  m->neighbor.sortEvery = sortEvery;
  return m;
}

// Slot of the particle with this id (linear search: tests only).
inline std::size_t slotOf(const ParticleState& p, int64_t id) {
  for (std::size_t i = 0; i < p.size(); ++i)
    if (p.id[i] == id) return i;
  return std::size_t(-1);
}

// Every per-particle array reordered by id, concatenated as raw bytes: two states are bit
// identical (whatever their slot order) exactly when these buffers are memcmp-equal.
inline std::vector<unsigned char> bytesById(const ParticleState& p) {
  std::vector<std::size_t> byId(p.size());
  for (std::size_t i = 0; i < p.size(); ++i) byId[std::size_t(p.id[i])] = i;
  std::vector<unsigned char> out;
  auto put = [&](const auto& a) {
    for (std::size_t k : byId) {
      const unsigned char* b = reinterpret_cast<const unsigned char*>(&a[k]);
      out.insert(out.end(), b, b + sizeof(a[k]));
    }
  };
  put(p.x); put(p.y); put(p.z);
  put(p.vx); put(p.vy); put(p.vz);
  put(p.wx); put(p.wy); put(p.wz);
  put(p.fx); put(p.fy); put(p.fz);
  put(p.tx); put(p.ty); put(p.tz);
  put(p.radius); put(p.invMass);
  put(p.material); put(p.id);
  return out;
}

// Every per-particle array in slot order, concatenated as raw bytes: two states whose slot
// order is the same are bit identical exactly when these buffers are memcmp-equal (ids need
// not be contiguous, as after a removal).
inline std::vector<unsigned char> bytesBySlot(const ParticleState& p) {
  std::vector<unsigned char> out;
  auto put = [&](const auto& a) {
    const unsigned char* b = reinterpret_cast<const unsigned char*>(a.data());
    out.insert(out.end(), b, b + a.size() * sizeof(a[0]));
  };
  put(p.x); put(p.y); put(p.z);
  put(p.vx); put(p.vy); put(p.vz);
  put(p.wx); put(p.wy); put(p.wz);
  put(p.fx); put(p.fy); put(p.fz);
  put(p.tx); put(p.ty); put(p.tz);
  put(p.id);
  return out;
}

// 2000 spheres (d = 0.9-1.1 mm) on a jittered lattice (10 x 10 x 20, `spacing` apart, the
// first at `offset` spacings from the origin) with random velocities (up to 0.1 m/s) and,
// with `spins`, random spins (up to 200 rad/s): a column that falls onto the floor of a
// 13 x 13 mm box (glassBoxModel) and onto itself; below a spacing of 1 mm, about a third of
// the neighbours touch from the start. Call it on a World with no particles yet (slot == id).
inline void fillFallingColumn(World& w, uint64_t seed, bool spins, double spacing = 1.12e-3,
                              double offset = 0.55) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int k = 0; k < 20; ++k)
    for (int j = 0; j < 10; ++j)
      for (int i = 0; i < 10; ++i) {
        const Vec3 x = (Vec3(i, j, k) + Vec3::Constant(offset)) * spacing +
                       0.005e-3 * Vec3(u(rng), u(rng), u(rng));
        const int64_t id = w.addParticle(x, 0.5e-3 * (1 + 0.1 * u(rng)), 0,
                                         0.1 * Vec3(u(rng), u(rng), u(rng)));
        if (!spins) continue;
        ParticleState& p = w.editParticles();
        p.wx[std::size_t(id)] = 200 * u(rng);
        p.wy[std::size_t(id)] = 200 * u(rng);
        p.wz[std::size_t(id)] = 200 * u(rng);
      }
}

}  // namespace dem::test
