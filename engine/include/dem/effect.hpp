#pragma once
// Effects on demand. A scene lists its effects; only those run. Two mechanisms, both resolved
// when the World is built, so a hot loop never tests a disabled flag:
//  - the contact law's optional sub-models (tangential friction, rolling resistance,
//    rotation) select one compiled kernel from a table (contact/pair_kernels.hpp);
//  - everything else (gravity, walls, tools, analysis, output) is an Effect object that
//    registers for the step phases it needs. Its virtual functions are called once per step,
//    never per contact, and an effect the scene does not list is never constructed.
#include <cstdint>
#include <string>

namespace dem {

class WorldCore;

// Step phases an Effect may take part in (LAMMPS fix masks, Jolt step listeners).
enum Phase : uint32_t {
  kPhaseNone = 0,
  kPhaseRebuild = 1u << 0,    // neighbour lists were rebuilt (particles may have moved slot)
  kPhaseForces = 1u << 1,     // add forces/torques to particles (after pair contacts)
  kPhaseEndOfStep = 1u << 2,  // after the second half-kick: measure, write, watch
  kPhaseBeginStep = 1u << 3,  // before the first half-kick: move prescribed bodies
};

class Effect {
 public:
  virtual ~Effect() = default;
  virtual std::string name() const = 0;
  // Bitwise OR of Phase values this effect needs.
  virtual uint32_t phases() const = 0;
  virtual void beginStep(WorldCore&) {}
  virtual void onRebuild(WorldCore&) {}
  virtual void addForces(WorldCore&) {}
  virtual void endOfStep(WorldCore&) {}
  // Checkpointing: an effect with state of its own (contact history, a tool's pose) returns
  // it as bytes and takes it back; restoreState runs before the first rebuild after a load.
  virtual std::string saveState() const { return {}; }
  virtual bool restoreState(const std::string& /*bytes*/) { return true; }
};

}  // namespace dem
