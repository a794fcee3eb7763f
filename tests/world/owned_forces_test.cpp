// The owned-forces phase (kPhaseOwnedForces, dem/effect.hpp): inside the pair forces'
// region each thread gets its own particles at the region's start (prepareOwnedForces) and
// once their pair sums are complete (addOwnedForces), adds what it owns, and, when no
// addForces effect follows, kicks them there.
//  - each thread prepares the range of the split the step's other loops use, once, before it
//    adds; it adds runs of that range (in the chunk loop where their particles are complete,
//    the rest after the barrier), which cover it once; the threads' ranges cover every
//    particle once, in thread order;
//  - what a thread sees of its particles' forces at that point is final: nothing another
//    thread does after changes them;
//  - an addForces effect (which moves the closing half-kick out of the region) changes no bit.
#include <catch2/catch.hpp>

#include <omp.h>

#include <algorithm>
#include <memory>
#include <vector>

#include "dem/effect.hpp"
#include "dem/world.hpp"
#include "scenes/falling_column.hpp"
#include "world/state_bytes.hpp"
#include "world/world_core.hpp"

using namespace dem;

namespace {

// 2000 spheres in a 13 x 13 mm box with walls, every effect on (scenes::fallingColumnModel),
// packed on a lattice closer than their mean diameter, so that about a third of the neighbours
// touch from the start: enough contacts for the pair forces to run on 2 threads, with pairs
// across their split.
std::shared_ptr<const Model> boxModel() {
  return scenes::fallingColumnModel();
}

void fill(World& w) { scenes::fillFallingColumn(w, 7, false, 1.02e-3, 0.6); }

// Records each thread's range and a copy of its particles' forces as the thread sees them.
class Recorder : public Effect {
 public:
  std::string name() const override { return "recorder"; }
  uint32_t phases() const override { return kPhaseOwnedForces; }
  void prepareOwnedForces(StepContext& ctx, const OwnedParticles& own) override {
    Seen& s = seen[std::size_t(own.thread)];
    ++s.prepared;
    s.preparedRange = {own.begin, own.end};
    s.contextRange = ctx.threadRange(own.thread, own.threads);
    s.preparedBeforeAdd = s.runs.empty();
  }
  void addOwnedForces(StepContext& ctx, const OwnedParticles& own) override {
    Seen& s = seen[std::size_t(own.thread)];
    s.threads = own.threads;
    s.runs.emplace_back(own.begin, own.end);
    const ParticleState& p = ctx.particles();
    for (int64_t i = own.begin; i < own.end; ++i) s.fz.emplace_back(i, p.fz[std::size_t(i)]);
  }
  void afterOwnedForces(StepContext&) override { ++evaluations; }
  struct Seen {
    int threads = 0;
    std::vector<std::pair<int64_t, int64_t>> runs;  // [begin, end) of each call
    std::vector<std::pair<int64_t, double>> fz;      // (slot, fz) as each call saw them
    int prepared = 0;
    std::pair<int64_t, int64_t> preparedRange{-1, -1};
    std::pair<int64_t, int64_t> contextRange{-1, -1};  // StepContext::threadRange there
    bool preparedBeforeAdd = false;
  };
  std::vector<Seen> seen = std::vector<Seen>(8);
  int evaluations = 0;
};

// An effect that adds nothing, on one thread after the region (kPhaseForces).
class Nothing : public Effect {
 public:
  std::string name() const override { return "nothing"; }
  uint32_t phases() const override { return kPhaseForces; }
  void addForces(StepContext&) override { ++calls; }
  int calls = 0;
};

}  // namespace

TEST_CASE("each thread gets its own particles once their forces are final", "[world][threads]") {
  const int before = omp_get_max_threads();
  omp_set_num_threads(2);
  World w(boxModel());
  fill(w);
  auto rec = std::make_unique<Recorder>();
  Recorder* r = rec.get();
  w.addEffect(std::move(rec));
  REQUIRE(w.step(100).ok());  // re-sorted and rebuilt on the way
  for (int check = 0; check < 5; ++check) {
    r->seen.assign(8, Recorder::Seen{});
    const int evaluations = r->evaluations;
    REQUIRE(w.step(1).ok());
    CHECK(r->evaluations == evaluations + 1);
    const WorldCore& c = coreOf(w);
    const int64_t n = int64_t(c.particles.size());
    const int nt = r->seen[0].threads;
    REQUIRE(nt == 2);  // the region ran on two threads
    // with particles whose pairs are on both threads, and contacts to sum for them
    REQUIRE(c.pairBuffer.plan.planThreads == 2);
    REQUIRE(c.pairBuffer.plan.planDeferred.size() > 20);
    REQUIRE(c.pairBuffer.contacts > 300);
    int64_t next = 0;
    for (int t = 0; t < nt; ++t) {
      INFO("thread " << t);
      const Recorder::Seen& s = r->seen[std::size_t(t)];
      CHECK(s.threads == nt);
      // the step's split: contiguous, in thread order, covering every particle
      const std::pair<int64_t, int64_t> range = c.pairBuffer.plan.split.range(t, nt, n);
      CHECK(range.first == next);
      next = range.second;
      // prepared once, that range, before its particles were added to
      CHECK(s.prepared == 1);
      CHECK(s.preparedRange == range);
      CHECK(s.contextRange == range);  // what an effect's own loop over the split would take
      CHECK(s.preparedBeforeAdd);
      // the runs added cover the range once, without a gap or an overlap
      std::vector<std::pair<int64_t, int64_t>> runs = s.runs;
      std::sort(runs.begin(), runs.end());
      REQUIRE(!runs.empty());
      int64_t at = range.first;
      for (const auto& run : runs) {
        CHECK(run.first == at);
        CHECK(run.second > run.first);
        at = run.second;
      }
      CHECK(at == range.second);
      // the forces each call saw are the step's final ones, bit for bit (the walls,
      // registered first, had added theirs; nothing added after)
      CHECK(int64_t(s.fz.size()) == range.second - range.first);
      bool same = true;
      for (const auto& [i, fz] : s.fz) same = same && fz == c.particles.fz[std::size_t(i)];
      CHECK(same);
    }
    CHECK(next == n);
    // some of the runs were added in the chunk loop, before the barrier
    CHECK(c.pipeline().ownedCallsInLoop > 0);
  }
  omp_set_num_threads(before);
}

TEST_CASE("an addForces effect moves the half-kick out of the region and changes no bit",
          "[world][threads]") {
  const int before = omp_get_max_threads();
  for (int threads : {1, 2}) {
    INFO(threads << " threads");
    omp_set_num_threads(threads);
    World a(boxModel()), b(boxModel());
    fill(a);
    fill(b);
    auto nothing = std::make_unique<Nothing>();
    Nothing* n = nothing.get();
    b.addEffect(std::move(nothing));
    REQUIRE(a.step(400).ok());
    REQUIRE(b.step(400).ok());
    CHECK(n->calls >= 400);
    CHECK(test::bytesById(a.particles()) == test::bytesById(b.particles()));
  }
  omp_set_num_threads(before);
}
