#include <algorithm>
#include <cmath>
#include <exception>
#include <iterator>
#include <limits>
#include <sstream>
#include <utility>

#include "contact/wall_forces.hpp"
#include "dem/world.hpp"
#include "neighbor/spatial_sort.hpp"
#include "world/world_core.hpp"

namespace dem {

namespace {

// The list's reference positions, which the kick-drift measures displacements against
ReferencePositions referenceOf(const NeighborList& l) {
  return {l.refX.data(), l.refY.data(), l.refZ.data(),
          {l.refOrigin[0], l.refOrigin[1], l.refOrigin[2]}};
}

}  // namespace

// ---------------------------------------------------------------- WorldCore

WorldCore::WorldCore(std::shared_ptr<const Model> model)
    : table(model->materials), model_(std::move(model)) {
  const EffectSet& e = model_->effects;
  kernel_ = selectPairKernel(e, model_->precision.resolvedPairResults());
  kick_ = selectKick(e.gravity, e.rotation);
  kickRange_ = selectKickRange(e.gravity, e.rotation);
  kickDrift_ = selectKickDrift(e.gravity, e.rotation);
  kickKickDrift_ = selectKickKickDrift(e.gravity, e.rotation);
  history.width = kernel_.historyWidth;
  // effects the model lists, in a fixed order; unlisted ones are never constructed
  if (e.walls && !model_->walls.empty()) addEffect(std::make_unique<WallContacts>(*model_));
}

void WorldCore::addEffect(std::unique_ptr<Effect> e) {
  const uint32_t ph = e->phases();
  if (ph & kPhaseBeginStep) onBegin_.push_back(e.get());
  if (ph & kPhaseRebuild) onRebuild_.push_back(e.get());
  if (ph & kPhaseOwnedForces) onOwned_.push_back(e.get());
  if (ph & kPhaseForces) onForces_.push_back(e.get());
  if (ph & kPhaseEndOfStep) onEnd_.push_back(e.get());
  if (ph & (kPhaseEndOfStep | kPhaseBeginStep)) between_.push_back(e.get());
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
  grid.build(particles, cutoff);
  // re-sort every sortEvery builds, for cache locality (in slabs or along the Morton curve)
  const int every = model_->neighbor.sortEvery;
  if (every > 0 && list.builds % every == 0 && particles.size() > 1) {
    particles.permute(spatialOrder(particles, grid));
    grid.build(particles, cutoff);
  }
  list.build(particles, grid, skin);
  resizePairBuffer(pairBuffer, list.pairs());
  history.attach(carried, list, particles, pairBuffer.posOf, nextId);
  slotOfId.assign(nextId, -1);
  for (std::size_t i = 0; i < particles.size(); ++i) slotOfId[particles.id[i]] = int32_t(i);
  for (Effect* e : onRebuild_) e->onRebuild(*this);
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

void WorldCore::prepareOwnedForces(void* ctx, int t, int nt, int64_t i0, int64_t i1) {
  WorldCore& c = *static_cast<WorldCore*>(ctx);
  const OwnedParticles own{t, nt, i0, i1};
  for (Effect* e : c.onOwned_) e->prepareOwnedForces(c, own);
}

void WorldCore::ownedForces(void* ctx, int t, int nt, int64_t i0, int64_t i1) {
  WorldCore& c = *static_cast<WorldCore*>(ctx);
  const OwnedParticles own{t, nt, i0, i1};
  for (Effect* e : c.onOwned_) e->addOwnedForces(c, own);
  if (c.fuseNext_) {  // (called on several runs of the thread's particles: NaN sticks)
    const double m = c.kickKickDrift_(c.particles, 0.5 * c.dt, c.dt, c.model_->gravity,
                                      referenceOf(c.list), i0, i1);
    double& most = c.movedBy_[t].value;
    most = std::isnan(m) || std::isnan(most) ? m + most : std::max(most, m);
  } else if (c.kickOwned_) {
    c.kickRange_(c.particles, 0.5 * c.dt, c.model_->gravity, i0, i1);
  }
}

bool WorldCore::forcesThenKick(bool kick, bool fuse) {
  if (!listValid) rebuild();
  PairKernelArgs args{&particles, &list, &history, &pairBuffer, tableView(), dt};
  prepareForces(kick, fuse);
  if (!onOwned_.empty() || kickOwned_)
    args.owned = {onOwned_.empty() ? nullptr : &WorldCore::prepareOwnedForces,
                  &WorldCore::ownedForces, this};
  // a fused step, with steps of this World::step call after it: the region may run them too,
  // each finished and the next begun by chainNext (ChainHook)
  const bool chain = fuseNext_ && chainLeft_ > 0;
  if (chain) args.chain = {&WorldCore::chainNext, this};
  kernel_.forces(args);  // overwrites forces and torques with the pair sums, then the owned part
  if (chain) return true;  // every step the region ran is finished (kicked in it)
  return afterForces();
}

void WorldCore::prepareForces(bool kick, bool fuse) {
  // the kick needs every force of its particles: with a kPhaseForces effect still to add, it
  // waits for them, outside the region
  kickOwned_ = kick && onForces_.empty();
  fuseNext_ = kickOwned_ && fuse && list.refX.size() == particles.size();
  if (fuseNext_)
    for (ThreadMax& m : movedBy_) m.value = 0.0;
}

bool WorldCore::afterForces() {
  for (Effect* e : onOwned_) e->afterOwnedForces(*this);
  for (Effect* e : onForces_) e->addForces(*this);
  forcesValid = true;
  if (fuseNext_) {  // the threads' largest displacements (a max drops NaN: tested apart)
    bool bad = false;
    double most = 0.0;
    for (const ThreadMax& m : movedBy_) {
      bad |= std::isnan(m.value);
      most = std::max(most, m.value);
    }
    movedAhead_ = bad ? std::numeric_limits<double>::quiet_NaN() : most;
    ahead_ = true;
  }
  const bool kicked = kickOwned_;
  kickOwned_ = fuseNext_ = false;
  return kicked;
}

bool WorldCore::chainNext(void* ctx, bool canChain) {
  // (inside a parallel region: an exception must not leave it; steps() rethrows it outside)
  WorldCore& c = *static_cast<WorldCore*>(ctx);
  try {
    return c.chainStep(canChain);
  } catch (...) {
    c.chainException_ = std::current_exception();
    return false;
  }
}

bool WorldCore::chainStep(bool canChain) {
  afterForces();  // (kicked in the region: a chained step is a fused one)
  endStep();
  // the next step, begun here only when its forces are valid (nothing after the last
  // evaluation changed them) and it has steps after it; the last step of a call never fuses
  if (chainLeft_ == 0 || !forcesValid) return false;
  --chainLeft_;
  bool fuse = false;
  chainStatus_ = beginStep(chainLeft_ > 0, fuse);
  chainBegun_ = true;
  chainFuse_ = fuse;
  // its pair forces here when nothing has to happen first outside the region (a rebuild, a
  // new plan, the other kernel variant) and it fuses with the step after it
  if (!chainStatus_ || !canChain || !listValid || !fuse ||
      list.refX.size() != particles.size())
    return false;
  prepareForces(true, fuse);
  chainBegun_ = false;
  ++stepsChained;
  return true;
}

bool WorldCore::touchedBetweenSteps() const {
  const StepEnd end{step + 1, time + dt};  // as endOfStep will see them
  for (const Effect* e : between_)
    if (e->touchesParticlesAt(*this, end)) return true;
  return false;
}

Status WorldCore::beginStep(bool fuseNext, bool& fuse) {
  if (!forcesValid) computeForces();
  for (Effect* e : onBegin_) e->beginStep(*this);
  const double h = 0.5 * dt;
  // kick, drift and the displacement since the last build, in one sweep (or already done,
  // at the end of the last step's pair forces' region)
  double moved2 = 1e300;
  if (ahead_) {
    moved2 = movedAhead_;
    ahead_ = false;
    ++stepsBegunAhead;
  } else if (list.refX.size() == particles.size()) {
    moved2 = kickDrift_(particles, h, dt, model_->gravity, referenceOf(list), pairBuffer.split);
  } else {  // no list for these particles yet
    kick_(particles, h, model_->gravity, pairBuffer.split);
    drift(particles, dt);
  }
  // displacement criterion: rebuild once any particle has moved half the skin (less the
  // reference positions' rounding)
  const double half = list.rebuildDisplacement();
  if (std::isnan(moved2)) {  // stop before binning non-finite positions into the grid
    std::ostringstream s;
    s << model_->sourceFile << ": the particle state is no longer finite at step " << step
      << " (t = " << time << " s); the time step " << dt
      << " s may be too large for the contacts that formed";
    forcesValid = false;
    return Error{s.str()};
  }
  if (moved2 > half * half) listValid = false;
  // the next step's first half here too, when no effect between the two steps looks at the
  // particles
  fuse = fuseNext && !touchedBetweenSteps();
  return {};
}

void WorldCore::endStep() {
  time += dt;
  ++step;
  for (Effect* e : onEnd_) e->endOfStep(*this);
}

Status WorldCore::steps(int64_t n) {
  for (int64_t k = 0; k < n;) {
    bool fuse = false;
    if (chainBegun_) {  // begun by the last region's chainNext, its forces still to compute
      chainBegun_ = false;
      if (!chainStatus_) return std::exchange(chainStatus_, Status{});
      fuse = chainFuse_;
    } else if (Status s = beginStep(k + 1 < n, fuse); !s) {
      return s;
    }
    const int64_t before = step;
    chainLeft_ = n - k - 1;
    const bool kicked = forcesThenKick(true, fuse);
    chainLeft_ = 0;
    if (chainException_) std::rethrow_exception(std::exchange(chainException_, nullptr));
    // a chained region finished every step it ran (the count moved); else finish this one
    if (step == before) {
      if (!kicked) kick_(particles, 0.5 * dt, model_->gravity, pairBuffer.split);
      endStep();
    }
    k += step - before;
  }
  return {};
}

// ---------------------------------------------------------------- World

World::World(std::shared_ptr<const Model> model)
    : core_(std::make_unique<WorldCore>(std::move(model))) {}
World::~World() = default;
World::World(World&&) noexcept = default;
World& World::operator=(World&&) noexcept = default;

const Model& World::model() const { return core_->model(); }
WorldCore& World::core() { return *core_; }
const WorldCore& World::core() const { return *core_; }

int64_t World::addParticle(const Vec3& x, double radius, int material, const Vec3& v) {
  WorldCore& c = *core_;
  const int64_t pid = c.nextId++;
  const std::size_t k = c.particles.add(pid, x.x(), x.y(), x.z(), radius,
                                        c.table.material(material).density, material);
  c.particles.vx[k] = v.x();
  c.particles.vy[k] = v.y();
  c.particles.vz[k] = v.z();
  c.invalidate();
  c.limits.valid = false;
  return pid;
}

std::size_t World::particleCount() const { return core_->particles.size(); }
const ParticleState& World::particles() const { return core_->particles; }

Status World::resolveTimeStep() {
  WorldCore& c = *core_;
  const Model& m = c.model();
  c.limits = computeTimeStepLimits(m, c.table, c.particles);
  if (!c.limits.valid)
    return Error{m.sourceFile + ": time_step: no particle contact to size the step by (add "
                                "particles and pair rows first)"};
  const double dt = m.timeStep.dt > 0.0 ? m.timeStep.dt
                                        : m.timeStep.fractionOfContactTime * c.limits.contactTime;
  return setTimeStep(dt);
}

Status World::setTimeStep(double dt) {
  WorldCore& c = *core_;
  if (!c.limits.valid) c.limits = computeTimeStepLimits(c.model(), c.table, c.particles);
  if (!(dt > 0.0) || !std::isfinite(dt))
    return Error{c.model().sourceFile + ": time_step: the step must be a positive number of "
                                        "seconds"};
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
  c.dt = dt;
  if (c.skin == 0.0) {  // the skin: in metres, or a fraction of the smallest diameter
    double dMin = 1e300;
    for (double r : c.particles.radius) dMin = std::min(dMin, 2.0 * r);
    const NeighborSpec& n = c.model().neighbor;
    c.skin = n.skin > 0.0 ? n.skin : n.skinFraction * (dMin < 1e300 ? dMin : 0.0);
  }
  c.forcesValid = false;  // dashpots and history increments depend on dt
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

void World::setFriction(double muS, double muR) {
  WorldCore& c = *core_;
  const int n = int(c.table.size());
  for (int a = 0; a < n; ++a)
    for (int b = 0; b < n; ++b) {
      PairParams& p = c.table.pairMutable(a, b);
      p.muS = muS;
      p.muR = muR;
    }
}

void World::restoreFriction() {
  WorldCore& c = *core_;
  const int n = int(c.table.size());
  for (int a = 0; a < n; ++a)
    for (int b = 0; b < n; ++b) {
      c.table.pairMutable(a, b).muS = c.model().materials.pair(a, b).muS;
      c.table.pairMutable(a, b).muR = c.model().materials.pair(a, b).muR;
    }
}

void World::addEffect(std::unique_ptr<Effect> effect) { core_->addEffect(std::move(effect)); }

}  // namespace dem
