#pragma once
// Effects on demand. A scene lists its effects; only those run. Two mechanisms, both resolved
// when the World is built, so a hot loop never tests a disabled flag:
//  - the contact law's optional sub-models (tangential friction, rolling resistance,
//    rotation) select one compiled kernel from a table (contact/pair_forces.cpp);
//  - everything else (gravity, walls, tools, analysis, output) is an Effect object that
//    registers for the step phases it needs. Its virtual functions are called once per step,
//    never per contact, and an effect the scene does not list is never constructed.
#include <cstdint>
#include <string>
#include <utility>

namespace dem {

struct Model;
struct PairParams;
struct ParticleState;

// What an effect sees of its World during a step: the particles, the clock and the time
// step, the pair table in force, how this step splits the particles between threads, and the
// two requests an effect may make. The World's implementation is a StepContext (engine code
// reaches the rest of it through coreOf, an engine internal); an effect written against this
// class alone needs nothing else of the engine.
class StepContext {
 public:
  ParticleState& particles();
  const ParticleState& particles() const;
  const Model& model() const;
  double dt() const;        // s
  double time() const;      // s: the step's start (at endOfStep, its end)
  int64_t step() const;     // steps done (at endOfStep, including this one)
  double skin() const;      // the neighbour list's skin, m
  // The pair rows in force, n x n for the model's n materials (row a * n + b for materials
  // a and b): model().materials' parameters with the friction World::setFriction may have
  // switched to.
  const PairParams* pairRows() const;
  // The particles [first, second) of thread t of a team of nt in this step: the pair plan's
  // cut (the walls and the integration follow it, so that a particle stays in one core's
  // cache), an even split for a team the plan is not for. An effect's loop over particles
  // that follows it writes what the same thread's pair sums wrote.
  std::pair<int64_t, int64_t> threadRange(int t, int nt) const;
  // A body moved far enough that the neighbour list and every effect's candidates must be
  // rebuilt before the next forces (half the skin).
  void requestRebuild();
  // The particles' forces no longer belong to the state (a body jumped): they are computed
  // again before the next step.
  void invalidateForces();

  // (only the World's implementation is one: never copied, never made alone)
  StepContext(const StepContext&) = delete;
  StepContext& operator=(const StepContext&) = delete;

 protected:
  StepContext() = default;
  ~StepContext() = default;
};

// Step phases an Effect may take part in (LAMMPS fix masks, Jolt step listeners).
enum Phase : uint32_t {
  kPhaseNone = 0,
  kPhaseRebuild = 1u << 0,    // neighbour lists were rebuilt (particles may have moved slot)
  kPhaseForces = 1u << 1,     // add forces/torques to particles (after pair contacts)
  kPhaseEndOfStep = 1u << 2,  // after the second half-kick: measure, write, watch
  kPhaseBeginStep = 1u << 3,  // before the first half-kick: move prescribed bodies
  // add forces/torques to each thread's own particles inside the pair forces' parallel
  // region: their contacts evaluated at the region's start (prepareOwnedForces), added once
  // their pair sums are complete (addOwnedForces), then once on one thread
  // (afterOwnedForces). These effects add before the kPhaseForces ones. When a scene has no
  // kPhaseForces effect, each thread also does the closing half-kick of its particles there:
  // the step has two parallel regions fewer, and each thread integrates forces it just wrote
  // (docs/performance.md#owned-part).
  kPhaseOwnedForces = 1u << 4,
};

// Particles [begin, end) of those that thread `thread` of a team of `threads` owns in a step
// (the pair forces' split, core/thread_split.hpp): all of them for prepareOwnedForces; for
// addOwnedForces a run of them whose pair sums are complete. No other thread writes their
// forces.
struct OwnedParticles {
  int thread, threads;
  int64_t begin, end;
};

// The end of a step as its kPhaseEndOfStep effects see it: StepContext::step and ::time then.
struct StepEnd {
  int64_t step;
  double time;
};

class Effect {
 public:
  virtual ~Effect() = default;
  virtual std::string name() const = 0;
  // Bitwise OR of Phase values this effect needs.
  virtual uint32_t phases() const = 0;
  virtual void beginStep(StepContext&) {}
  virtual void onRebuild(StepContext&) {}
  virtual void addForces(StepContext&) {}
  // kPhaseOwnedForces: called by every thread of the region at once, each with its own
  // particles; an effect adds only to those, and a result must not depend on the split.
  // prepareOwnedForces comes first, before the pair sums, once with the thread's particles:
  // an effect evaluates its contacts there into buffers of its own and writes no particle's
  // force; addOwnedForces then adds them, called on runs of the thread's particles (disjoint,
  // together all of them), each as soon as its pair sums are complete, mostly inside the
  // pair forces' chunk loop while they are still in cache (docs/performance.md#owned-part).
  // The evaluations so run before the barrier that the sums of particles on two threads'
  // chunks wait for, where the pair plan balances them between the threads (same section). An
  // effect may also do all of its work in addOwnedForces; each call's cost should follow its
  // run's particles, not all of the effect's (a call per few chunks).
  virtual void prepareOwnedForces(StepContext&, const OwnedParticles&) {}
  virtual void addOwnedForces(StepContext&, const OwnedParticles&) {}
  virtual void afterOwnedForces(StepContext&) {}
  virtual void endOfStep(StepContext&) {}
  // Whether this effect's endOfStep at `end`, or its beginStep of the step after, reads or
  // changes the particles (positions, velocities, spins, forces, their number). Where no
  // kPhaseEndOfStep or kPhaseBeginStep effect does, World::step does the next step's half-kick
  // and drift inside this step's forces' region, and between the two the particles are half a
  // step ahead (world/step_pipeline.cpp; docs/performance.md#fused-steps and
  // #chained-steps). The default is the safe answer. An effect that looks at the particles every N steps says at
  // which; one that moves only its own body or reads only its own state (a tool) says never.
  // At such a step its endOfStep, and the next step's beginStep, may run on one thread inside
  // the pair forces' region while the other threads wait (chained steps): little work there,
  // and an OpenMP loop in them would run on that thread alone.
  // Called once a step, before the step's forces, never per particle.
  virtual bool touchesParticlesAt(const StepContext&, const StepEnd&) const { return true; }
  // Checkpointing: an effect with state of its own (contact history, a tool's pose) returns
  // it as bytes and takes it back; restoreState runs before the first rebuild after a load.
  virtual std::string saveState() const { return {}; }
  virtual bool restoreState(const std::string& /*bytes*/) { return true; }
};

}  // namespace dem
