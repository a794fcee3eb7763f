#pragma once
// The simulation state and its step. A World is built from a Model (shared, immutable), owns
// its particles, contacts and effects, and is stepped by the host: no globals, any number of
// Worlds per process, results independent of the OpenMP thread count.
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "dem/effect.hpp"
#include "dem/error.hpp"
#include "dem/math.hpp"
#include "dem/model.hpp"
#include "dem/particle_state.hpp"

namespace dem {

class WorldCore;

// Instantaneous diagnostics (computed on request; the step itself measures nothing).
struct WorldStats {
  double time = 0.0;
  int64_t step = 0;
  std::size_t particles = 0;
  double kineticTranslational = 0.0;  // J
  double kineticRotational = 0.0;     // J
  double potentialGravity = 0.0;      // J, m g . x summed (relative to the origin)
  double elasticContact = 0.0;        // J, normal springs (1/2 k_n delta^2)
  std::size_t contacts = 0;           // touching particle pairs
  std::size_t wallContacts = 0;
  double maxOverlap = 0.0;            // m
  double maxOverlapRelative = 0.0;    // max overlap / (diameter of the smaller particle)
  double maxSpeed = 0.0;              // m/s
};

class World {
 public:
  // The World keeps the model alive. Effects the model lists (gravity, walls, ...) are
  // created here; tools and analyses the host adds come through addEffect.
  explicit World(std::shared_ptr<const Model> model);
  ~World();
  World(World&&) noexcept;
  World& operator=(World&&) noexcept;

  const Model& model() const;

  // Adds a particle of a material from the model's table; returns its id. Velocity in m/s.
  int64_t addParticle(const Vec3& position, double radius, int material,
                      const Vec3& velocity = Vec3::Zero());
  std::size_t particleCount() const;
  // This rank's particles: slots [0, ownedCount()) of particles(); the rest are ghosts,
  // copies of particles other ranks own (a World decomposed over MPI ranks, dem/mpi.hpp).
  // Without a decomposition, every particle.
  std::size_t ownedCount() const;
  // Read-only view of the particle arrays, in the engine's current slot order (it changes
  // when particles are re-sorted; use id[] to follow a particle). Valid until the next call
  // that steps or adds particles.
  const ParticleState& particles() const;
  // The particle arrays to change between steps (positions, velocities, spins; not their
  // number: addParticle, removeParticles). The World takes them as new: the forces and the
  // neighbour list are made again before the next step.
  ParticleState& editParticles();

  // Resolves the time step from the model (seconds, or a fraction of the contact time) for
  // the particles present. Refuses a step above the stability limit, stating the limit.
  Status resolveTimeStep();
  // Sets the step in seconds, with the same check.
  Status setTimeStep(double dt);
  // Sets the step without the stability check, refusing only a step that is not a positive
  // number: for stability studies and hard-case tests that drive a bed past the limit on
  // purpose (a watchdog is then what stops the blow-up).
  Status setTimeStepUnchecked(double dt);
  double dt() const;
  double contactTime() const;      // shortest binary contact duration, s
  double stableStepLimit() const;  // largest step accepted, s

  // Advances n steps. Resolves the time step first if needed. Returns an error (and stops)
  // when the state is no longer finite.
  Status step(int64_t n = 1);
  double time() const;
  int64_t stepCount() const;

  // Friction of every particle-particle and particle-wall/tool row (bed preparation uses
  // this to switch from packing friction mu_s0, mu_r0 to the run's mu_s, mu_r).
  void setFriction(double muS, double muR);
  // Restores the model's friction.
  void restoreFriction();

  // Evaluates the forces of the current state without stepping (the neighbour list is built
  // if it is not valid; the time step is resolved first if it is not set): particles()'
  // forces and torques, and stats(), then describe this configuration.
  Status evaluateForces();

  WorldStats stats() const;
  // The neighbour search as it stands: rebuilds of the list so far, pairs in it (within
  // r_i + r_j + skin), the edge of the cells it was built from and the skin, m. A question of
  // speed only: a larger cell or more rebuilds cost time, never change a result.
  struct NeighborStats {
    int64_t rebuilds = 0;
    std::size_t pairs = 0;
    double cell = 0.0;
    double skin = 0.0;
  };
  NeighborStats neighborStats() const;
  // The largest particle-particle or particle-wall overlap now, m (stats().maxOverlap without
  // the energies: a parallel max, for sampling during a run).
  double maxOverlap() const;

  // Binary checkpoint, written atomically (temporary file, then rename). A World loaded from
  // it continues bit-identically.
  Status saveCheckpoint(const std::string& path) const;
  static Result<World> loadCheckpoint(std::shared_ptr<const Model> model,
                                      const std::string& path);
  // The same, for a world that had host effects (tools, output) when it was saved:
  // addEffects receives the world being loaded and adds them, in the order they were added
  // before saving, just before their saved state is restored.
  static Result<World> loadCheckpoint(std::shared_ptr<const Model> model,
                                      const std::string& path,
                                      const std::function<void(World&)>& addEffects);

  // Registers an effect for the phases it declares. Effects run in the order added.
  void addEffect(std::unique_ptr<Effect> effect);
  // The effects, in the order added (the model's own first), and the first of type T.
  const std::vector<std::unique_ptr<Effect>>& effects() const;
  template <class T>
  T* findEffect() const {
    for (const auto& e : effects())
      if (auto* t = dynamic_cast<T*>(e.get())) return t;
    return nullptr;
  }
  // How the steps ran so far: steps whose first half the step before did in its parallel
  // region (fused: no effect looked at the particles between them), and steps whose forces
  // ran in the region of the step before (chained). A question of speed only.
  struct StepCounts {
    int64_t fused = 0;
    int64_t chained = 0;
  };
  StepCounts stepCounts() const;

  // (engine code reaches the implementation through coreOf, an engine internal)
  friend WorldCore& coreOf(World& w);
  friend const WorldCore& coreOf(const World& w);

 private:
  std::unique_ptr<WorldCore> core_;
};

}  // namespace dem
