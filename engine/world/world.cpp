#include <algorithm>
#include <cmath>
#include <sstream>
#include <utility>

#include "contact/wall_forces.hpp"
#include "dem/world.hpp"
#include "neighbor/spatial_sort.hpp"
#include "world/world_core.hpp"

namespace dem {

// ---------------------------------------------------------------- WorldCore

WorldCore::WorldCore(std::shared_ptr<const Model> model)
    : model_(std::move(model)) {
  const MaterialTable& mt = model_->materials;
  const int n = int(mt.size());
  for (int a = 0; a < n; ++a)
    for (int b = 0; b < n; ++b) {
      muS.push_back(mt.pair(a, b).muS);
      muR.push_back(mt.pair(a, b).muR);
    }
  applyFriction();
  history.width = pipeline_.historyWidth();
  // effects the model lists, in a fixed order; unlisted ones are never constructed
  const EffectSet& e = model_->effects;
  if (e.walls && !model_->walls.empty()) addEffect(std::make_unique<WallContacts>(*model_));
}

void WorldCore::applyFriction() {
  const MaterialTable& mt = model_->materials;
  const int n = int(mt.size());
  rows_.assign(&mt.pair(0, 0), &mt.pair(0, 0) + std::size_t(n) * std::size_t(n));
  for (std::size_t k = 0; k < rows_.size(); ++k) {
    rows_[k].muS = muS[k];
    rows_[k].muR = muR[k];
  }
}

void WorldCore::addEffect(std::unique_ptr<Effect> e) {
  const uint32_t ph = e->phases();
  if (ph & kPhaseBeginStep) phases_.begin.push_back(e.get());
  if (ph & kPhaseRebuild) phases_.rebuild.push_back(e.get());
  if (ph & kPhaseOwnedForces) phases_.owned.push_back(e.get());
  if (ph & kPhaseForces) phases_.forces.push_back(e.get());
  if (ph & kPhaseEndOfStep) phases_.end.push_back(e.get());
  if (ph & (kPhaseEndOfStep | kPhaseBeginStep)) phases_.between.push_back(e.get());
  effects_.push_back(std::move(e));
  listValid = false;  // a new effect needs its candidates
}

void WorldCore::rebuild() {
  // the history leaves the list, keyed by ids, before slots change (the re-sort) and the
  // list is rebuilt in place: only touching pairs are held twice, and only during the rebuild
  CarriedHistory carried = std::move(pendingHistory);
  pendingHistory = CarriedHistory{};
  history.detach(list, particles, pairBuffer.posOf, carried);
  const double cutoff = 2.0 * [&] {
    double r = 0.0;
    for (double v : particles.radius) r = std::max(r, v);
    return r;
  }() + skin;
  // the cell grid is the build's scratch, freed after it (8 bytes per particle and a count
  // per cell that nothing reads between builds)
  CellGrid grid;
  // re-sort every sortEvery builds, for cache locality (in slabs or along the Morton curve)
  const int every = model_->neighbor.sortEvery;
  const bool sort = every > 0 && list.builds % every == 0;
  if (domain) {  // (a rank sorts its own particles; the ghosts follow them)
    domain->redistribute(*this, carried, sort);
    grid.build(particles, cutoff);
  } else {
    grid.build(particles, cutoff);
    if (sort && particles.size() > 1) {
      particles.permute(spatialOrder(particles, grid));
      grid.build(particles, cutoff);
    }
  }
  list.build(particles, grid, skin);
  resizePairBuffer(pairBuffer, list.pairs());
  history.attach(carried, list, particles, pairBuffer.posOf, nextId);
  slotOfId.assign(nextId, -1);
  for (std::size_t i = 0; i < particles.size(); ++i) slotOfId[particles.id[i]] = int32_t(i);
  for (Effect* e : phases_.rebuild) e->onRebuild(*this);
  listValid = true;
}

CarriedHistory WorldCore::historyByIds() const {
  CarriedHistory h = pendingHistory;
  history.detach(list, particles, pairBuffer.posOf, h);
  return h;
}

void WorldCore::removeParticlesIf(const std::vector<char>& flag) {
  pendingHistory = historyByIds();  // (pairs of removed particles never match again)
  history.clear();
  resizePairBuffer(pairBuffer, 0);  // the list's pairs address nothing now
  particles.removeIf(flag);
  listValid = false;
}

// ---------------------------------------------------------------- World

World::World(std::shared_ptr<const Model> model)
    : core_(std::make_unique<WorldCore>(std::move(model))) {}
World::~World() = default;
World::World(World&&) noexcept = default;
World& World::operator=(World&&) noexcept = default;

const Model& World::model() const { return core_->model(); }
WorldCore& coreOf(World& w) { return *w.core_; }
const WorldCore& coreOf(const World& w) { return *w.core_; }

int64_t World::addParticle(const Vec3& x, double radius, int material, const Vec3& v) {
  WorldCore& c = *core_;
  const int64_t pid = c.nextId++;
  const std::size_t k = c.particles.add(pid, x.x(), x.y(), x.z(), radius,
                                        c.model().materials.material(material).density, material);
  c.particles.vx[k] = v.x();
  c.particles.vy[k] = v.y();
  c.particles.vz[k] = v.z();
  c.invalidate();
  c.limits.valid = false;
  return pid;
}

std::size_t World::particleCount() const { return core_->particles.size(); }
std::size_t World::ownedCount() const { return core_->ownedCount(); }
const ParticleState& World::particles() const { return core_->particles; }
ParticleState& World::editParticles() {
  core_->invalidate();
  return core_->particles;
}

Status World::resolveTimeStep() {
  WorldCore& c = *core_;
  const Model& m = c.model();
  c.limits = computeTimeStepLimits(m, m.materials, c.particles);
  if (!c.limits.valid)
    return Error{m.sourceFile + ": time_step: no particle contact to size the step by (add "
                                "particles and pair rows first)"};
  const double dt = m.timeStep.dt > 0.0 ? m.timeStep.dt
                                        : m.timeStep.fractionOfContactTime * c.limits.contactTime;
  return setTimeStep(dt);
}

namespace {

Status badStep(const WorldCore& c) {
  return Error{c.model().sourceFile + ": time_step: the step must be a positive number of "
                                      "seconds"};
}

// Takes dt (checked by the caller) and sizes the skin the first time: in metres, or a
// fraction of the smallest diameter.
void takeTimeStep(WorldCore& c, double dt) {
  c.dt = dt;
  if (c.skin == 0.0) {
    double dMin = 1e300;
    for (double r : c.particles.radius) dMin = std::min(dMin, 2.0 * r);
    const NeighborSpec& n = c.model().neighbor;
    c.skin = n.skin > 0.0 ? n.skin : n.skinFraction * (dMin < 1e300 ? dMin : 0.0);
  }
  c.forcesValid = false;  // dashpots and history increments depend on dt
}

}  // namespace

Status World::setTimeStep(double dt) {
  WorldCore& c = *core_;
  if (!c.limits.valid) c.limits = computeTimeStepLimits(c.model(), c.model().materials, c.particles);
  if (!(dt > 0.0) || !std::isfinite(dt)) return badStep(c);
  if (c.limits.valid && dt > c.limits.stableLimit) {
    std::ostringstream s;
    s << c.model().sourceFile << ": time_step: dt = " << dt
      << " s is above the stability limit " << c.limits.stableLimit
      << " s (half of velocity Verlet's bound for the stiffest damped contact mode; the "
         "shortest contact lasts "
      << c.limits.contactTime << " s, so dt <= " << c.limits.stableLimit / c.limits.contactTime
      << " of the contact time)";
    return Error{s.str()};
  }
  takeTimeStep(c, dt);
  return {};
}

Status World::setTimeStepUnchecked(double dt) {
  WorldCore& c = *core_;
  if (!c.limits.valid) c.limits = computeTimeStepLimits(c.model(), c.model().materials, c.particles);
  if (!(dt > 0.0) || !std::isfinite(dt)) return badStep(c);
  takeTimeStep(c, dt);
  return {};
}

double World::dt() const { return core_->dt; }
double World::contactTime() const { return core_->limits.contactTime; }
double World::stableStepLimit() const { return core_->limits.stableLimit; }
double World::time() const { return core_->time; }
int64_t World::stepCount() const { return core_->step; }

Status World::step(int64_t n) {
  WorldCore& c = *core_;
  if (c.dt == 0.0) {
    Status s = resolveTimeStep();
    if (!s) return s;
  }
  return c.steps(n);  // (its last step leaves the particles in step)
}

Status World::evaluateForces() {
  WorldCore& c = *core_;
  if (c.dt == 0.0) {
    Status s = resolveTimeStep();
    if (!s) return s;
  }
  c.computeForces();
  return {};
}

World::NeighborStats World::neighborStats() const {
  const WorldCore& c = *core_;
  return {c.list.builds, c.list.pairs(), c.list.gridCell, c.skin};
}

void World::setFriction(double muS, double muR) {
  WorldCore& c = *core_;
  std::fill(c.muS.begin(), c.muS.end(), muS);
  std::fill(c.muR.begin(), c.muR.end(), muR);
  c.applyFriction();
}

void World::restoreFriction() {
  WorldCore& c = *core_;
  const MaterialTable& mt = c.model().materials;
  const int n = int(mt.size());
  for (int a = 0; a < n; ++a)
    for (int b = 0; b < n; ++b) {
      c.muS[std::size_t(a * n + b)] = mt.pair(a, b).muS;
      c.muR[std::size_t(a * n + b)] = mt.pair(a, b).muR;
    }
  c.applyFriction();
}

void World::addEffect(std::unique_ptr<Effect> effect) { core_->addEffect(std::move(effect)); }

const std::vector<std::unique_ptr<Effect>>& World::effects() const { return core_->effects(); }

World::StepCounts World::stepCounts() const {
  const StepPipeline& p = core_->pipeline();
  return {p.stepsBegunAhead, p.stepsChained};
}

}  // namespace dem
