#pragma once
// The World's implementation, visible to effects inside the engine (walls, tools, analysis).
#include <exception>
#include <memory>
#include <vector>

#include "contact/pair_forces.hpp"
#include "dem/effect.hpp"
#include "dem/model.hpp"
#include "dem/particle_state.hpp"
#include "dem/world.hpp"
#include "integrate/time_step.hpp"
#include "integrate/verlet.hpp"
#include "neighbor/cell_grid.hpp"
#include "neighbor/neighbor_list.hpp"

namespace dem {

class WorldCore {
 public:
  explicit WorldCore(std::shared_ptr<const Model> model);

  const Model& model() const { return *model_; }
  std::shared_ptr<const Model> modelPtr() const { return model_; }

  // state
  ParticleState particles;
  MaterialTable table;  // the model's table; friction may be switched during preparation
  NeighborList list;
  PairHistory history;
  // history by ids that the next rebuild attaches to its list (a checkpoint's); empty else
  CarriedHistory pendingHistory;
  PairForceBuffer pairBuffer;
  double dt = 0.0;
  double time = 0.0;
  int64_t step = 0;
  int64_t nextId = 0;
  double skin = 0.0;
  TimeStepLimits limits;
  bool forcesValid = false;  // particle forces belong to the current positions
  bool listValid = false;
  int64_t stepsBegunAhead = 0;  // steps whose first half the step before did (steps)
  int64_t stepsChained = 0;     // steps whose pair forces ran in the step before's region

  // n steps of velocity Verlet (World::step). Every step but the last of a call fuses with
  // the next one when no effect that runs between the two (kPhaseEndOfStep, kPhaseBeginStep)
  // touches the particles there (Effect::touchesParticlesAt) and each thread kicks its own
  // particles in the pair forces' region: the next step's half-kick and drift are done there
  // too (kickKickDrift), and the next step starts from them, one sweep over the particles a
  // step instead of two, the same results bit for bit. Between the two the particles are
  // half a step ahead, which nothing sees. Fused steps also chain: the region goes on with
  // the next step's pair forces while the same list, plan and kernel serve it (ChainHook,
  // chainNext), one parallel region for many steps.
  Status steps(int64_t n);
  // neighbour list, history carry, spatial sort, effects' onRebuild
  // The pairs' history, by ids (pendingHistory and the current list's)
  CarriedHistory historyByIds() const;
  void rebuild();
  // Removes the particles whose flag is set (keeping the others' order and their forces of
  // this step). Their pairs' history is carried out by ids first, as the list's slots no
  // longer name the same particles; the list is rebuilt at the next force evaluation.
  void removeParticlesIf(const std::vector<char>& flag);
  // pair forces + effects' forces, for the current positions
  void computeForces() { forcesThenKick(false); }
  // The same, then with `kick` the closing half-kick of every particle: inside the pair
  // forces' region, each thread on its own particles, when no kPhaseForces effect has to add
  // after the owned ones. Returns whether it kicked (else the caller kicks).
  // With `fuse` too, and when it kicked there, also the next step's first half (steps).
  bool forcesThenKick(bool kick, bool fuse = false);
  PairTableView tableView() const {
    return {&table.pair(0, 0), int(table.size())};
  }
  void invalidate() { forcesValid = listValid = false; }

  void addEffect(std::unique_ptr<Effect> e);
  const std::vector<std::unique_ptr<Effect>>& effects() const { return effects_; }
  template <class T>
  T* findEffect() const {
    for (auto& e : effects_)
      if (auto* t = dynamic_cast<T*>(e.get())) return t;
    return nullptr;
  }

  // Effects' own per-rebuild data that must carry across a sort use this map:
  // slotOfId[id] = current slot. Valid after rebuild().
  std::vector<int32_t> slotOfId;

 private:
  std::shared_ptr<const Model> model_;
  PairKernelChoice kernel_;
  KickKernel kick_;
  KickRangeKernel kickRange_;
  KickDriftKernel kickDrift_;
  KickKickDriftKernel kickKickDrift_;
  std::vector<std::unique_ptr<Effect>> effects_;
  std::vector<Effect*> onBegin_, onRebuild_, onOwned_, onForces_, onEnd_;
  std::vector<Effect*> between_;  // onEnd_ and onBegin_, each effect once
  // whether an effect between this step and the next touches the particles (beginStep)
  bool touchedBetweenSteps() const;
  // A step is beginStep, forcesThenKick (the half-kick after it where the region did not do
  // it) and endStep. beginStep: the begin effects, the first half-kick and drift (or what the
  // last region did of them), the rebuild criterion, and whether this step fuses (fuse).
  Status beginStep(bool fuseNext, bool& fuse);
  void endStep();  // time and step advance; the end effects
  // forcesThenKick's parts: what the region's owned part does this evaluation, and what
  // follows the region (the effects after the owned forces, the fused displacement)
  void prepareForces(bool kick, bool fuse);
  bool afterForces();
  // between two chained steps, on thread 0 in the region: finishes the step that ran,
  // begins the next, and says whether its pair forces run there too (ChainHook)
  static bool chainNext(void* ctx, bool canChain);
  bool chainStep(bool canChain);
  int64_t chainLeft_ = 0;      // steps of this call after the one in hand
  bool chainBegun_ = false;    // chainNext began a step that did not run in its region
  bool chainFuse_ = false;     // ... whether that step fuses
  Status chainStatus_;         // ... and what beginning it returned
  std::exception_ptr chainException_;  // thrown by an effect in chainNext
  // what each thread does with its own particles in the pair forces' region (OwnedHook)
  static void prepareOwnedForces(void* ctx, int t, int nt, int64_t i0, int64_t i1);
  static void ownedForces(void* ctx, int t, int nt, int64_t i0, int64_t i1);
  bool kickOwned_ = false;  // this evaluation's owned part ends with the half-kick
  bool fuseNext_ = false;   // ... and the next step's half-kick and drift (kickKickDrift)
  // the next step's half-kick and drift are done, with this largest squared displacement
  // since the list's reference positions (NaN: a position is not finite)
  bool ahead_ = false;
  double movedAhead_ = 0.0;
  // each thread's, in the region, on a cache line of its own: a thread writes it after each
  // run of its chunks (PairForceBuffer::ownedChunk), and a line shared by the threads (with
  // the flags beside it that every owned call reads) went between the cores at each write
  struct alignas(64) ThreadMax {
    double value = 0.0;
  };
  ThreadMax movedBy_[kMaxPairThreads];
};

}  // namespace dem
