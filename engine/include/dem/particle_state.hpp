#pragma once
// Particle storage: structure of arrays, one array per scalar component, so the hot loops
// stream plain double arrays (vectorisable, GPU-ready) and gathers by index are cheap.
// A particle's slot (local index) changes when the engine re-sorts particles along a
// space-filling curve; its id never does. Everything that must survive a re-sort (contact
// history, output order, checkpoints) is keyed by id, which also makes the layout ready for
// MPI ghosts and migration: a rank's local slots are a subset, ids stay global.
#include <cstdint>
#include <vector>

namespace dem {

struct ParticleState {
  // kinematics, metres, m/s, rad/s
  std::vector<double> x, y, z;
  std::vector<double> vx, vy, vz;
  std::vector<double> wx, wy, wz;
  // accumulated force (N) and torque (N m) of the current step
  std::vector<double> fx, fy, fz;
  std::vector<double> tx, ty, tz;
  // per-particle constants
  std::vector<double> radius, invMass;
  std::vector<int32_t> material;
  std::vector<int64_t> id;

  std::size_t size() const { return x.size(); }
  // 1 / I of a solid sphere, I = 2/5 m r^2: derived, not stored (8 bytes per particle less,
  // and the integrator reads the radius instead, so its traffic is the same)
  double invInertia(std::size_t i) const { return invInertiaOf(invMass[i], radius[i]); }
  static double invInertiaOf(double invMass, double r) { return 2.5 * invMass / (r * r); }

  // Appends one particle at rest; returns its local index.
  std::size_t add(int64_t pid, double px, double py, double pz, double r, double density,
                  int32_t mat);
  void resize(std::size_t n);
  // Reorders every array: slot k receives the particle that was in slot order[k].
  void permute(const std::vector<int32_t>& order);
  // Removes the particles whose flag is set, keeping the others' relative order.
  void removeIf(const std::vector<char>& remove);
  std::size_t bytesPerParticle() const;
  // The slots in ascending id order. A sum over particles taken in this order is the same,
  // bit for bit, whatever the slot order (which a re-sort or a restart changes).
  std::vector<int32_t> slotsInIdOrder() const;
  // The indices k of a list of entries that name particle slots[k] (wall or tool contact
  // candidates), ordered by the particles' ids; a particle's entries keep their order, and
  // an entry whose slot names no particle goes last. A sum over the entries in this order
  // is independent of the slot order too.
  std::vector<int32_t> entriesInIdOrder(const std::vector<int32_t>& slots) const;
  // The mean diameter, summed in id order (0 for no particles).
  double meanDiameter() const;
};

}  // namespace dem
