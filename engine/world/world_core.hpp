#pragma once
// The World's implementation, visible to effects inside the engine (walls, tools, analysis).
#include <memory>
#include <vector>

#include "contact/pair_buffer.hpp"
#include "contact/pair_forces.hpp"
#include "dem/effect.hpp"
#include "dem/model.hpp"
#include "dem/particle_state.hpp"
#include "dem/world.hpp"
#include "integrate/time_step.hpp"
#include "neighbor/cell_grid.hpp"
#include "neighbor/neighbor_list.hpp"
#include "world/domain.hpp"
#include "world/step_pipeline.hpp"

namespace dem {

// The effects registered for each step phase, in the order they were added
// (step_pipeline.cpp calls them); `between` holds the endOfStep and beginStep ones, each once.
struct EffectPhases {
  std::vector<Effect*> begin, rebuild, owned, forces, end, between;
};

class WorldCore : public StepContext {
 public:
  explicit WorldCore(std::shared_ptr<const Model> model);
  WorldCore(const WorldCore&) = delete;  // (its pipeline refers to it)
  WorldCore& operator=(const WorldCore&) = delete;

  const Model& model() const { return *model_; }
  std::shared_ptr<const Model> modelPtr() const { return model_; }

  // state
  ParticleState particles;
  // The friction in force, one (mu_s, mu_r) per pair row of the model's table (n x n): the
  // model's own unless World::setFriction switched it (bed preparation packs with mu_s0,
  // mu_r0, then runs with mu_s, mu_r). State: checkpoints carry it.
  std::vector<double> muS, muR;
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
  // this rank's part of a decomposed domain (null: the World is the whole domain) and its
  // particles: slots [0, owned) are this rank's, the rest ghosts (copies of particles other
  // ranks own, which this rank's pairs read); without a domain every particle is owned
  std::unique_ptr<Domain> domain;
  std::size_t ownedCount() const { return domain ? owned : particles.size(); }
  std::size_t owned = 0;

  // the step (world/step_pipeline.hpp)
  StepPipeline& pipeline() { return pipeline_; }
  const StepPipeline& pipeline() const { return pipeline_; }
  Status steps(int64_t n) { return pipeline_.steps(n); }
  // pair forces + effects' forces, for the current positions
  void computeForces() { pipeline_.computeForces(); }

  // neighbour list, history carry, spatial sort, effects' onRebuild
  void rebuild();
  // The pairs' history, by ids (pendingHistory and the current list's)
  CarriedHistory historyByIds() const;
  // Removes the particles whose flag is set (keeping the others' order and their forces of
  // this step). Their pairs' history is carried out by ids first, as the list's slots no
  // longer name the same particles; the list is rebuilt at the next force evaluation.
  void removeParticlesIf(const std::vector<char>& flag);
  // The rows every contact kernel reads: the model's pair rows with the friction in force
  // (derived: applyFriction makes them again from the model and muS, muR; nothing else
  // writes them)
  PairTableView tableView() const { return {rows_.data(), int(model_->materials.size())}; }
  void applyFriction();
  void invalidate() { forcesValid = listValid = false; }

  void addEffect(std::unique_ptr<Effect> e);
  const std::vector<std::unique_ptr<Effect>>& effects() const { return effects_; }
  const EffectPhases& phases() const { return phases_; }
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
  std::vector<PairParams> rows_;  // tableView's
  std::shared_ptr<const Model> model_;
  std::vector<std::unique_ptr<Effect>> effects_;
  EffectPhases phases_;
  StepPipeline pipeline_{*this};  // (after model_: it compiles the model's kernels)
};

// The implementation behind an effect's context, and behind a World (engine code only).
inline WorldCore& coreOf(StepContext& c) { return static_cast<WorldCore&>(c); }
inline const WorldCore& coreOf(const StepContext& c) { return static_cast<const WorldCore&>(c); }
WorldCore& coreOf(World& w);
const WorldCore& coreOf(const World& w);

}  // namespace dem
