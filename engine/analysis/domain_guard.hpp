#pragma once
// A particle that leaves the domain is a counted, reported event, never a silent corruption
// (a particle flying off to 1e10 m makes the cell grid huge, or an output file's bounding
// box meaningless). Every `every` steps the guard removes the particles whose centre is
// outside `box` (finite positions only: a non-finite one is left for World::step and the
// Watchdog to report), counts them, keeps a record of each (id, step, position, velocity),
// and warns on stderr (the first `maxWarnings` one by one, then one summary line per check).
//
// Register it after every other effect: it runs at the end of the step and removes
// particles, which moves slots; effects that run later in the same phase would see stale
// slots. The removal invalidates the lists (not the forces, which are compacted with the
// particles), so the next step rebuilds them after its drift and carries the contact history
// of the remaining particles by id. A particle that touched nobody when it left changes
// nothing for the others, bit for bit.
#include <cstdint>
#include <string>
#include <vector>

#include "dem/effect.hpp"
#include "dem/math.hpp"

namespace dem {

struct RemovedParticle {
  int64_t id = -1;
  int64_t step = 0;
  Vec3 position = Vec3::Zero();  // m, at removal
  Vec3 velocity = Vec3::Zero();  // m/s, at removal
};

class DomainGuard : public Effect {
 public:
  explicit DomainGuard(const Aabb& box, int64_t every = 100, int maxWarnings = 10);

  std::string name() const override { return "domain_guard"; }
  uint32_t phases() const override { return kPhaseEndOfStep; }
  void endOfStep(StepContext& ctx) override;
  bool touchesParticlesAt(const StepContext&, const StepEnd& end) const override {
    return end.step % every_ == 0;
  }
  // the count survives a checkpoint (the record list does not)
  std::string saveState() const override;
  bool restoreState(const std::string& bytes) override;

  const Aabb& box() const { return box_; }
  std::size_t removed() const { return removed_; }
  const std::vector<RemovedParticle>& records() const { return records_; }
  const std::vector<std::string>& warnings() const { return warnings_; }

 private:
  Aabb box_;
  int64_t every_;
  int maxWarnings_;
  uint64_t removed_ = 0;
  std::vector<RemovedParticle> records_;
  std::vector<std::string> warnings_;
};

}  // namespace dem
