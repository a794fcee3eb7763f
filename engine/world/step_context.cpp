// StepContext, the effects' view of a World, over its implementation.
#include "world/world_core.hpp"

namespace dem {

ParticleState& StepContext::particles() { return coreOf(*this).particles; }
const ParticleState& StepContext::particles() const { return coreOf(*this).particles; }
const Model& StepContext::model() const { return coreOf(*this).model(); }
double StepContext::dt() const { return coreOf(*this).dt; }
double StepContext::time() const { return coreOf(*this).time; }
int64_t StepContext::step() const { return coreOf(*this).step; }
double StepContext::skin() const { return coreOf(*this).skin; }
const PairParams* StepContext::pairRows() const { return coreOf(*this).tableView().rows; }

std::pair<int64_t, int64_t> StepContext::threadRange(int t, int nt) const {
  const WorldCore& c = coreOf(*this);
  return c.pairBuffer.plan.split.range(t, nt, int64_t(c.particles.size()));
}

void StepContext::requestRebuild() { coreOf(*this).listValid = false; }
void StepContext::invalidateForces() { coreOf(*this).forcesValid = false; }

}  // namespace dem
