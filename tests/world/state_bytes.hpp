#pragma once
// Particles compared bit for bit in the tests: lookup by id (slots are re-sorted), and the
// particle arrays as raw bytes by id or by slot.
#include <cstddef>
#include <cstdint>
#include <vector>

#include "dem/particle_state.hpp"

namespace dem::test {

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

}  // namespace dem::test
