#pragma once
// The step: the order of its phases, its parallel region, and where phases fuse
// (step_pipeline.cpp says the order top to bottom).
#include <cstdint>
#include <exception>

#include "contact/pair_forces.hpp"
#include "dem/error.hpp"
#include "integrate/verlet.hpp"

namespace dem {

class WorldCore;

class StepPipeline {
 public:
  explicit StepPipeline(WorldCore& world);

  // n steps of velocity Verlet (World::step)
  Status steps(int64_t n);
  // the forces of the current positions: pair forces, then the effects' (no kick)
  void computeForces() { forcesThenKick(false, false); }
  // the pair forces alone, without the effects' forces or a kick (benchmarks time it)
  void pairForcesOnly();
  // doubles of contact history per pair contact (the compiled kernel's)
  int historyWidth() const { return kernel_.historyWidth; }

  // what the steps did: steps whose first half the step before did (fused), and steps whose
  // pair forces ran in the region of the step before (chained)
  int64_t stepsBegunAhead = 0;
  int64_t stepsChained = 0;
  // Tests switch the owned part in the chunk loop off (all of it after the barrier): the
  // same bits either way. The owned part's calls made each way, all steps.
  bool ownedInLoop = true;
  int64_t ownedCallsInLoop = 0, ownedCallsAfter = 0;

 private:
  WorldCore& w_;
  PairKernelChoice kernel_;
  KickKernel kick_;
  KickRangeKernel kickRange_;
  KickDriftKernel kickDrift_;
  KickKickDriftKernel kickKickDrift_;
  PairEvaluation pairs_;

  // the phases (step_pipeline.cpp)
  Status beginStep(bool fuseNext, bool& fuse);
  bool forcesThenKick(bool kick, bool fuse);
  void planOwnedPart(bool kick, bool fuse);
  void forcesRegion(bool owned, bool chain);
  void prepareOwned(int t, int nt, int64_t i0, int64_t i1);
  void ownedPart(int t, int nt, int64_t i0, int64_t i1);
  bool afterForces();
  void endStep();
  bool touchedBetweenSteps() const;
  bool chainStep(bool canChain);

  // this evaluation's owned part: does it end with the closing half-kick (kickOwned_), and
  // with the next step's half-kick and drift too (fuseNext_)
  bool kickOwned_ = false;
  bool fuseNext_ = false;
  // the next step's half-kick and drift are done, with this largest squared displacement
  // since the list's reference positions (NaN: a position is not finite)
  bool ahead_ = false;
  double movedAhead_ = 0.0;
  // each thread's largest displacement, on a cache line of its own: a thread writes it after
  // each run of its chunks, and a line shared by the threads went between the cores at each
  // write
  struct alignas(64) ThreadMax {
    double value = 0.0;
  };
  ThreadMax movedBy_[kMaxPairThreads];
  // chained steps (forcesRegion): steps of this call after the one in hand, whether the
  // region's last chainStep began a step whose forces it did not compute, with that step's
  // fusing and the status of its beginning, and an exception an effect threw there
  int64_t chainLeft_ = 0;
  bool chainBegun_ = false;
  bool chainFuse_ = false;
  Status chainStatus_;
  std::exception_ptr chainException_;
};

}  // namespace dem
