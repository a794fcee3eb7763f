#pragma once
// Runtime guards for long runs (an Effect for kPhaseEndOfStep):
//  - finite state: every `finiteEvery` steps, one pass over the velocities, spins and forces
//    (their sum is finite exactly when every term is, so the pass is a plain vectorisable
//    sum); World::step already stops on non-finite positions, one drift later;
//  - speed: the fastest particle against `maxSpeed` (off when 0);
//  - energy: every `energyEvery` steps the total E = kinetic (translation and spin) +
//    gravitational + elastic (particle pairs and walls), minus the work the tools did on the
//    particles (accumulated every step from their wrench and twist), must not rise above its
//    lowest value since the particle set last changed by more than `energyTolerance` times
//    the energy scale (the largest kinetic + elastic energy seen, plus the work of lifting
//    every particle by its radius). Dissipative contacts only ever lower E; velocity
//    Verlet's shadow-energy wobble stays far below the tolerance, while an unstable step
//    grows E geometrically and trips within a few checks.
// On a trip the watchdog records an Error naming the step, the particle (id) or contact, and
// the likely cause (step too large for the stiffness, overlap on insertion, a tool too fast).
// An Effect cannot stop World::step, so hosts step through stepWatched(), which steps in
// chunks that end on the check steps, stops at the first trip, writes the checkpoint
// (World::saveCheckpoint, atomic: the previous file of that name survives any failure) and
// returns the error with the checkpoint's path.
//
// Host loop:
//   auto wd = std::make_unique<dem::Watchdog>(dem::WatchdogOptions{.checkpointPath = "trip.ckpt"});
//   dem::Watchdog* dog = wd.get();
//   world.addEffect(std::move(wd));            // after the tools, before output effects
//   dem::Status s = dem::stepWatched(world, steps, *dog);
//   if (!s) { std::cerr << s.error().message << "\n"; return 1; }
//
// Thread safety: like every Effect, it runs inside World::step and is not safe against a
// concurrent step of the same World. Its sums run on one thread in id order, so a trip
// happens at the same step whatever the thread count.
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "dem/effect.hpp"
#include "dem/error.hpp"
#include "dem/world.hpp"

namespace dem {

struct WatchdogOptions {
  int64_t finiteEvery = 1;        // steps between finite/speed checks (>= 1)
  int64_t energyEvery = 1000;     // steps between energy checks; 0: no energy check
  double energyTolerance = 0.25;  // allowed rise, as a fraction of the energy scale
  double maxSpeed = 0.0;          // m/s; 0: no speed limit
  std::string checkpointPath;     // written on a trip by stepWatched; empty: none
};

// What the energy check measured last (for tests and progress lines).
struct WatchdogEnergy {
  double total = 0.0;      // J: kinetic + gravitational + elastic - tool work
  double lowest = 0.0;     // J: the lowest total since the reference was reset
  double scale = 0.0;      // J: what energyTolerance is a fraction of
  double toolWork = 0.0;   // J: work the tools did on the particles since the reset
  int64_t checks = 0;
};

class Watchdog : public Effect {
 public:
  explicit Watchdog(WatchdogOptions options = {});

  std::string name() const override { return "watchdog"; }
  uint32_t phases() const override { return kPhaseEndOfStep; }
  void endOfStep(StepContext& ctx) override;
  // at its finite and energy checks, and when the particle count changed (its tool work reads
  // only the tools)
  bool touchesParticlesAt(const StepContext& ctx, const StepEnd& end) const override;
  // The energy reference is not saved: a loaded world starts a fresh one.
  std::string saveState() const override { return {}; }
  bool restoreState(const std::string&) override;

  const WatchdogOptions& options() const { return options_; }
  bool tripped() const { return trip_.has_value(); }
  // The trip's error, or success.
  Status status() const { return trip_ ? Status(*trip_) : Status{}; }
  const WatchdogEnergy& energy() const { return energy_; }
  // Steps between two checks of any kind: stepWatched steps in chunks of this.
  int64_t checkInterval() const;
  // Starts a new energy reference (after the host added energy on purpose).
  void resetEnergy();
  // Used by stepWatched: appends where the checkpoint went to the trip message.
  void noteCheckpoint(const std::string& text);

 private:
  void checkFinite(WorldCore& w);
  void checkEnergy(WorldCore& w);
  void accumulateToolWork(const WorldCore& w);
  void trip(const WorldCore& w, const std::string& what);

  WatchdogOptions options_;
  std::optional<Error> trip_;
  WatchdogEnergy energy_;
  std::size_t count_ = std::size_t(-1);  // particle count the reference belongs to
  int64_t countSince_ = 0;               // step at which the count last changed
  double insertOverlap_ = 0.0;           // largest relative overlap right after the change
  bool fresh_ = true;
  std::vector<Vec3> toolForce_, toolTorque_;  // each tool's wrench of the previous step
};

// Steps `steps` steps, stopping at the first trip of `dog` (which must be registered in
// `world`): writes the checkpoint when options().checkpointPath is set and returns the trip
// error. When World::step itself fails (positions no longer finite) the error is returned
// with the particle named; no checkpoint is written then (the state cannot be resumed), so
// the last good file of that name is left as it was.
Status stepWatched(World& world, int64_t steps, Watchdog& dog);

}  // namespace dem
