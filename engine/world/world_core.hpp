#pragma once
// The World's implementation, visible to effects inside the engine (walls, tools, analysis).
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
  int64_t stepsBegunAhead = 0;  // steps whose first half the step before did (stepOnce)

  // One step of velocity Verlet. With fuseNext (World::step, every step of a call but its
  // last), when no effect that runs between this step and the next (kPhaseEndOfStep,
  // kPhaseBeginStep) touches the particles there (Effect::touchesParticlesAt) and each
  // thread kicks its own particles in the pair forces' region, the
  // next step's half-kick and drift are done there too (kickKickDrift), and the next
  // stepOnce starts from them: one sweep over the particles a step instead of two, the same
  // results bit for bit. Between the two calls the particles are half a step ahead, which
  // nothing sees: World::step's last step never fuses.
  Status stepOnce(bool fuseNext = false);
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
  // With `fuse` too, and when it kicked there, also the next step's first half (stepOnce).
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
  // whether an effect between this step and the next touches the particles (stepOnce)
  bool touchedBetweenSteps() const;
  // what each thread does with its own particles in the pair forces' region (OwnedHook)
  static void prepareOwnedForces(void* ctx, int t, int nt, int64_t i0, int64_t i1);
  static void ownedForces(void* ctx, int t, int nt, int64_t i0, int64_t i1);
  bool kickOwned_ = false;  // this evaluation's owned part ends with the half-kick
  bool fuseNext_ = false;   // ... and the next step's half-kick and drift (kickKickDrift)
  // the next step's half-kick and drift are done, with this largest squared displacement
  // since the list's reference positions (NaN: a position is not finite)
  bool ahead_ = false;
  double movedAhead_ = 0.0;
  double movedBy_[kMaxPairThreads] = {};  // each thread's, in the region
};

}  // namespace dem
