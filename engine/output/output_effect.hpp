#pragma once
// The run's files, written from the end of the steps they belong to: ParaView snapshots
// (particles_NNNNNN.vtu listed in particles.pvd), rows of series.csv and the run checkpoint
// run.ckpt, at the intervals of OutputSpec. Intervals are whole numbers of steps counted from
// the run's first step, so the schedule is exact, independent of rounding in the simulated
// time, and the same after a resume. The effect only reads the world: it changes nothing
// the physics sees, and its state (schedule, snapshots so far, series length) travels in the
// checkpoint so a resumed run continues the same files.
#include <cstdint>
#include <string>
#include <vector>

#include "dem/effect.hpp"
#include "dem/model.hpp"
#include "dem/scene.hpp"
#include "dem/world.hpp"
#include "output/series_writer.hpp"
#include "output/vtu_writer.hpp"

namespace dem::output {

// File names inside the output folder.
inline constexpr const char* kSeriesFile = "series.csv";
inline constexpr const char* kPvdFile = "particles.pvd";
inline constexpr const char* kRunCheckpoint = "run.ckpt";
std::string snapshotName(int index);  // particles_000012.vtu

// Steps between outputs for an interval in seconds: 0 for none, else at least 1.
int64_t stepsPerInterval(double interval, double dt);

class OutputEffect : public Effect {
 public:
  // dir must exist; the spec's intervals (s) are turned into steps at begin().
  OutputEffect(std::string dir, const OutputSpec& spec,
               VtuEncoding encoding = VtuEncoding::AppendedRaw);

  std::string name() const override { return "output"; }
  uint32_t phases() const override { return kPhaseEndOfStep; }
  void endOfStep(StepContext& ctx) override;
  // at its snapshot, row and checkpoint steps (endOfStep's schedule)
  bool touchesParticlesAt(const StepContext& ctx, const StepEnd& end) const override;
  std::string saveState() const override;
  bool restoreState(const std::string& bytes) override;

  // Starts a run at the world's current step: a fresh series.csv, the first snapshot and
  // row. endStep is the run's last step; no periodic checkpoint is written there (the host
  // writes the final one). The world must have its time step and must not move afterwards
  // (the effect keeps a pointer to it for stats and checkpoints).
  Status begin(World& world, int64_t endStep);
  // Continues after World::loadCheckpoint restored this effect: reopens series.csv at its
  // checkpointed length and rewrites particles.pvd without the snapshots after the checkpoint.
  Status resume(World& world, int64_t endStep);
  // The end of the run: a snapshot and a row for the last step unless it already has them.
  Status finish();
  // The run checkpoint now, between steps (a stop request: the run resumes from here).
  Status checkpointNow();

  // The first write error, if any (endOfStep cannot return one; the host checks this after
  // each batch of steps and stops).
  const Status& status() const { return error_; }
  int64_t startStep() const { return startStep_; }
  int snapshots() const { return int(snapshots_.size()); }
  uint64_t seriesRows() const { return series_.rows(); }
  int checkpointsWritten() const { return checkpoints_; }

  // The schedule, in steps (0: none).
  int64_t vtuEvery() const { return vtuEvery_; }
  int64_t seriesEvery() const { return seriesEvery_; }
  int64_t checkpointEvery() const { return checkpointEvery_; }

 private:
  Status attach(World& world, int64_t endStep);
  Status writeSnapshot();
  Status writeRow();
  std::string path(const std::string& file) const { return dir_ + "/" + file; }

  std::string dir_;
  OutputSpec spec_;
  VtuEncoding encoding_;
  World* world_ = nullptr;
  SeriesWriter series_;
  Status error_;
  // schedule and progress (checkpointed)
  int64_t startStep_ = 0, endStep_ = 0;
  int64_t vtuEvery_ = 0, seriesEvery_ = 0, checkpointEvery_ = 0;
  int64_t lastSnapshotStep_ = -1, lastRowStep_ = -1;
  uint64_t seriesBytes_ = 0;  // series length restored from a checkpoint
  std::vector<PvdEntry> snapshots_;
  int checkpoints_ = 0;  // written by this process (not checkpointed)
};

}  // namespace dem::output
