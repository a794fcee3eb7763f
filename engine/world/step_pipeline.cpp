// The step, phase by phase. Velocity Verlet, kick-drift-kick (integrate/verlet.hpp):
//
//   1. beginStep effects (kPhaseBeginStep): prescribed tools move
//   2. half-kick and drift, with the largest displacement since the list was built;
//        decomposed (world/domain.hpp), the ghosts' state from their owners and the
//        displacement agreed by every rank (the pair sums need nothing back: each rank sums
//        its own particles' contacts in id order, its ghosts' included)
//   3. rebuild, when a particle moved half the skin (WorldCore::rebuild): the list, the
//      history carried by ids, the re-sort, the kPhaseRebuild effects (candidates);
//        decomposed, first the migration (particles that left a rank's part move to their
//        owner with their contacts' history) and the new ghosts
//   4. the forces, in one parallel region (forcesRegion), each thread over its own chunks:
//        the owned effects (kPhaseOwnedForces: walls, tools) evaluate their contacts;
//        chunk by chunk, the pair forces (contact/pair_forces.hpp) and, after the chunk that
//        completes them, the owned part of its particles: the owned effects' forces added,
//        then the closing half-kick (and, fused, the next step's half-kick and drift)
//        while those particles are in cache;
//        a barrier; the sums of particles with pairs on two threads' chunks, then their
//        owned part
//   5. the kPhaseForces effects (one thread), and the closing half-kick where the region
//      could not do it (such an effect's forces come first)
//   6. time and step advance; the endOfStep effects (kPhaseEndOfStep: output, analysis,
//      watchdogs)
//
// Fusing: inside one World::step(n) call, each step but the last also does the next step's
// phase 2 inside its region (the kick-kick-drift of the owned part), unless an effect between
// the two steps (endOfStep, beginStep) looks at the particles there
// (Effect::touchesParticlesAt; a tool never, the output at its snapshot and row steps): one
// sweep over the particles a step instead of two. Between the two steps the particles are
// half a step ahead, which no effect that says it looks ever sees.
// Chaining: a fused step's region need not end. Its thread 0 finishes the step (phases 5
// and 6, on one thread, as between two regions) and begins the next (1 to 3) while the others
// wait; if that step fuses too and needs no rebuild, new plan or other kernel variant, its
// forces run in the same region (chainStep). The results are the same bytes either way.
#include "world/step_pipeline.hpp"

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <utility>

#include "core/spin_barrier.hpp"
#include "world/world_core.hpp"

namespace dem {

namespace {

// The list's reference positions, which the kick-drift measures displacements against
ReferencePositions referenceOf(const NeighborList& l) {
  return {l.refX.data(), l.refY.data(), l.refZ.data(),
          {l.refOrigin[0], l.refOrigin[1], l.refOrigin[2]}};
}

// The owned part of the chunks a thread's loop has completed, a call for each run of up to
// kOwnedRunChunks consecutive chunks: fewer calls through the effects and the kick's
// dispatch than one a chunk, while 4 chunks of a bed at rest (about 0.6 MB) still fit in the
// core's L2 (docs/performance.md#owned-part). A run waits for the next chunk only while that
// could extend it; add() takes chunks in ascending order.
inline constexpr int64_t kOwnedRunChunks = 4;
template <class Part>
struct OwnedRuns {
  Part part;  // part(i0, i1): the owned part of particles [i0, i1)
  const int32_t* chunkStart;
  int64_t first = -1, end = -1;  // the run waiting: chunks [first, end)
  int64_t calls = 0;
  void add(int64_t c) {
    if (first >= 0 && c == end && end - first < kOwnedRunChunks) {
      ++end;
      return;
    }
    flush();
    first = c;
    end = c + 1;
  }
  void flush() {
    if (first >= 0) {
      part(chunkStart[first], chunkStart[end]);
      ++calls;
    }
    first = -1;
  }
};

}  // namespace

StepPipeline::StepPipeline(WorldCore& world) : w_(world) {
  const Model& m = w_.model();
  const EffectSet& e = m.effects;
  kernel_ = selectPairKernel(e, m.precision.resolvedPairResults());
  kick_ = selectKick(e.gravity, e.rotation);
  kickRange_ = selectKickRange(e.gravity, e.rotation);
  kickDrift_ = selectKickDrift(e.gravity, e.rotation);
  kickKickDrift_ = selectKickKickDrift(e.gravity, e.rotation);
}

Status StepPipeline::steps(int64_t n) {
  if (w_.domain)
    if (Status s = w_.domain->supports(w_); !s) return s;
  for (int64_t k = 0; k < n;) {
    bool fuse = false;
    if (chainBegun_) {  // phases 1-3 done by the last region's chainStep
      chainBegun_ = false;
      if (!chainStatus_) return std::exchange(chainStatus_, Status{});
      fuse = chainFuse_;
    } else if (Status s = beginStep(k + 1 < n, fuse); !s) {
      return s;
    }
    const int64_t before = w_.step;
    chainLeft_ = n - k - 1;
    const bool kicked = forcesThenKick(true, fuse);
    chainLeft_ = 0;
    if (chainException_) std::rethrow_exception(std::exchange(chainException_, nullptr));
    // a chained region finished every step it ran (the count moved); else finish this one
    if (w_.step == before) {
      if (!kicked) kick_(w_.particles, 0.5 * w_.dt, w_.model().gravity, w_.pairBuffer.plan.split);
      endStep();
    }
    k += w_.step - before;
  }
  return {};
}

// Phases 1 to 3, and whether this step fuses with the next (fuseNext: a step follows in
// this call).
Status StepPipeline::beginStep(bool fuseNext, bool& fuse) {
  if (!w_.forcesValid) computeForces();
  for (Effect* e : w_.phases().begin) e->beginStep(w_);
  ParticleState& p = w_.particles;
  const Vec3& g = w_.model().gravity;
  const double dt = w_.dt;
  // kick, drift and the displacement since the last build, in one sweep (or already done,
  // at the end of the last step's region)
  double moved2 = 1e300;
  if (ahead_) {
    moved2 = movedAhead_;
    ahead_ = false;
    ++stepsBegunAhead;
  } else if (w_.list.refX.size() == p.size()) {
    moved2 = kickDrift_(p, 0.5 * dt, dt, g, referenceOf(w_.list), w_.pairBuffer.plan.split);
  } else {  // no list for these particles yet
    kick_(p, 0.5 * dt, g, w_.pairBuffer.plan.split);
    drift(p, dt);
  }
  if (w_.domain) {
    w_.domain->updateGhosts(w_);
    moved2 = w_.domain->agreeOnDisplacement(moved2);
  }
  if (std::isnan(moved2)) {  // stop before binning non-finite positions into the grid
    std::ostringstream s;
    s << w_.model().sourceFile << ": the particle state is no longer finite at step "
      << w_.step << " (t = " << w_.time << " s); the time step " << dt
      << " s may be too large for the contacts that formed";
    w_.forcesValid = false;
    return Error{s.str()};
  }
  // the rebuild criterion: a particle moved half the skin (less the reference positions'
  // rounding); the rebuild itself runs before the forces (forcesThenKick)
  const double half = w_.list.rebuildDisplacement();
  if (moved2 > half * half) w_.listValid = false;
  // (a decomposed step never fuses: its ghosts take their owners' drift between the steps)
  fuse = fuseNext && !w_.domain && !touchedBetweenSteps();
  return {};
}

bool StepPipeline::touchedBetweenSteps() const {
  const StepEnd end{w_.step + 1, w_.time + w_.dt};  // as endOfStep will see them
  for (const Effect* e : w_.phases().between)
    if (e->touchesParticlesAt(w_, end)) return true;
  return false;
}

// Phases 3 to 5: the rebuild if due, the region, the kPhaseForces effects. With `kick`, the
// closing half-kick inside the region when no kPhaseForces effect has to add after the owned
// ones; with `fuse` too, the next step's half-kick and drift there as well. Returns whether
// the region kicked (else the caller kicks).
bool StepPipeline::forcesThenKick(bool kick, bool fuse) {
  if (!w_.listValid) w_.rebuild();
  planOwnedPart(kick, fuse);
  const bool chain = fuseNext_ && chainLeft_ > 0;
  forcesRegion(!w_.phases().owned.empty() || kickOwned_, chain);
  if (chain) return true;  // every step the region ran is finished (chainStep)
  return afterForces();
}

// What the region's owned part does this evaluation. The kick needs every force of its
// particles: with a kPhaseForces effect still to add, it waits for them, outside the region.
void StepPipeline::planOwnedPart(bool kick, bool fuse) {
  kickOwned_ = kick && w_.phases().forces.empty();
  fuseNext_ = kickOwned_ && fuse && w_.list.refX.size() == w_.particles.size();
  if (fuseNext_)
    for (ThreadMax& m : movedBy_) m.value = 0.0;
}

void StepPipeline::pairForcesOnly() {
  if (!w_.listValid) w_.rebuild();
  kickOwned_ = fuseNext_ = false;
  forcesRegion(false, false);
}

// Phase 4. `owned`: the region runs an owned part (owned effects, or the closing kick);
// `chain`: it may run the steps after this one (chainStep).
void StepPipeline::forcesRegion(bool owned, bool chain) {
  PairEvaluation& e = pairs_;
  e.particles = &w_.particles;
  e.list = &w_.list;
  e.history = &w_.history;
  e.buffer = &w_.pairBuffer;
  e.table = w_.tableView();
  e.dt = w_.dt;
  beginPairForces(e, kernel_);
  const PairPlan& plan = w_.pairBuffer.plan;
  const bool prepare = !w_.phases().owned.empty();
  const int64_t n = int64_t(w_.particles.size());
  struct alignas(64) OwnedCalls {
    int64_t inLoop = 0, after = 0;
  } calls[kMaxPairThreads];
  // the pair sums and the owned parts this evaluation, counted once every thread is done
  const auto finish = [&] {
    finishPairForces(e);
    for (int t = 0; t < e.team; ++t) {
      ownedCallsInLoop += calls[t].inLoop;
      ownedCallsAfter += calls[t].after;
    }
  };
  // the barrier after the chunk loops and those between chained steps: spinning ones, not
  // libgomp's (core/spin_barrier.hpp)
  SpinBarrier barrier;
  bool chainOn = false;
#pragma omp parallel num_threads(e.threads) if (e.threads > 1)
  {
    const int nt = omp_get_num_threads(), t = omp_get_thread_num();
    bool sense = false;
    // one step's forces a pass; more passes where the steps chain
    for (;;) {
      // a thread's seconds weigh the next plan's split when the plan is for this team
      const bool timed = nt > 1 && nt == plan.planThreads;
      const double start = timed ? omp_get_wtime() : 0.0;
      beginPairThread(e, t, nt);
      const PairThreadPass& tp = e.pass[t];
      const auto [i0, i1] = plan.split.range(t, nt, n);
      // the owned effects' contacts, before the pair sums: work before the barrier, which the
      // plan balances, not after it
      if (prepare) prepareOwned(t, nt, i0, i1);
      const auto part = [&](int64_t a, int64_t b) { ownedPart(t, nt, a, b); };
      OwnedRuns<decltype(part)> runs{part, plan.chunkStart.data()};
      const bool inLoop = owned && tp.planned && ownedInLoop;
      for (int64_t c = tp.firstChunk; c < tp.endChunk; ++c) {
        pairChunk(e, t, c);
        // the owned part of the chunks now complete, their particles still in cache
        if (inLoop)
          for (int32_t q = plan.ownedStart[c]; q < plan.ownedStart[c + 1]; ++q)
            runs.add(plan.ownedChunk[q]);
      }
      runs.flush();
      calls[t].inLoop = std::exchange(runs.calls, 0);
      const double loopEnd = timed ? omp_get_wtime() : 0.0;
      barrier.wait(nt, sense);
      const double afterStart = timed ? omp_get_wtime() : 0.0;
      pairDeferredSums(e, t, nt);
      // this thread's particles are complete: the owned part of its chunks that the loop
      // left (those with a particle summed just now), or of all its particles
      if (inLoop) {
        const int32_t* late = plan.ownedLate.data();
        const int64_t nl = int64_t(plan.ownedLate.size());
        for (const int32_t* c = std::lower_bound(late, late + nl, tp.firstChunk);
             c < late + nl && *c < tp.endChunk; ++c)
          runs.add(*c);
        runs.flush();
      } else if (owned) {
        ownedPart(t, nt, i0, i1);
        ++runs.calls;
      }
      calls[t].after = runs.calls;
      if (timed) e.pass[t].seconds = (loopEnd - start) + (omp_get_wtime() - afterStart);
      if (!chain) break;  // (the region's end is the barrier)
      // the step is done on every thread: thread 0 finishes it and may begin the next one,
      // which runs here if the same plan and kernel variant serve it, while the others wait
      barrier.wait(nt, sense);
      if (t == 0) {
        finish();
        // (an exception must not leave the region: steps() rethrows it outside)
        try {
          chainOn = chainStep(pairVariantServesNext(e));
        } catch (...) {
          chainException_ = std::current_exception();
          chainOn = false;
        }
      }
      barrier.wait(nt, sense);
      if (!chainOn) break;
    }
  }
  if (!chain) finish();
}

void StepPipeline::prepareOwned(int t, int nt, int64_t i0, int64_t i1) {
  const OwnedParticles own{t, nt, i0, i1};
  for (Effect* e : w_.phases().owned) e->prepareOwnedForces(w_, own);
}

// The owned part of particles [i0, i1) of thread t, once their pair sums are complete: the
// owned effects' forces, then the closing half-kick, or with fuseNext_ the closing half-kick
// and the next step's half-kick and drift in one pass (verlet.hpp).
void StepPipeline::ownedPart(int t, int nt, int64_t i0, int64_t i1) {
  const OwnedParticles own{t, nt, i0, i1};
  for (Effect* e : w_.phases().owned) e->addOwnedForces(w_, own);
  if (fuseNext_) {  // (called on several runs of the thread's particles: NaN sticks)
    const double m = kickKickDrift_(w_.particles, 0.5 * w_.dt, w_.dt, w_.model().gravity,
                                    referenceOf(w_.list), i0, i1);
    double& most = movedBy_[t].value;
    most = std::isnan(m) || std::isnan(most) ? m + most : std::max(most, m);
  } else if (kickOwned_) {
    kickRange_(w_.particles, 0.5 * w_.dt, w_.model().gravity, i0, i1);
  }
}

// Phase 5, and the fused displacement. Returns whether the region kicked.
bool StepPipeline::afterForces() {
  const EffectPhases& ph = w_.phases();
  for (Effect* e : ph.owned) e->afterOwnedForces(w_);
  for (Effect* e : ph.forces) e->addForces(w_);
  w_.forcesValid = true;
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

// Phase 6.
void StepPipeline::endStep() {
  w_.time += w_.dt;
  ++w_.step;
  for (Effect* e : w_.phases().end) e->endOfStep(w_);
}

// Between two chained steps, on thread 0 in the region: finishes the step that ran (phases
// 5 and 6), begins the next (1 to 3), and says whether its forces run in this region too:
// when nothing has to happen first outside it (a rebuild, a new plan, the other kernel
// variant: canChain) and it fuses with the step after it.
bool StepPipeline::chainStep(bool canChain) {
  afterForces();  // (kicked in the region: a chained step is a fused one)
  endStep();
  // the next step, begun here only when its forces are valid (nothing after the last
  // evaluation changed them) and it has steps after it; the last step of a call never fuses
  if (chainLeft_ == 0 || !w_.forcesValid) return false;
  --chainLeft_;
  bool fuse = false;
  chainStatus_ = beginStep(chainLeft_ > 0, fuse);
  chainBegun_ = true;
  chainFuse_ = fuse;
  if (!chainStatus_ || !canChain || !w_.listValid || !fuse ||
      w_.list.refX.size() != w_.particles.size())
    return false;
  planOwnedPart(true, fuse);
  chainBegun_ = false;
  ++stepsChained;
  return true;
}

}  // namespace dem
