#include "output/output_effect.hpp"

#include <cmath>
#include <cstdio>

#include "core/bytes.hpp"
#include "world/world_core.hpp"

namespace dem::output {

namespace {
constexpr uint32_t kStateVersion = 1;
}

std::string snapshotName(int index) {
  char b[48];
  std::snprintf(b, sizeof b, "particles_%06d.vtu", index);
  return b;
}

int64_t stepsPerInterval(double interval, double dt) {
  if (!(interval > 0.0) || !(dt > 0.0)) return 0;
  return std::max<int64_t>(1, std::llround(interval / dt));
}

OutputEffect::OutputEffect(std::string dir, const OutputSpec& spec, VtuEncoding encoding)
    : dir_(std::move(dir)), spec_(spec), encoding_(encoding) {}

Status OutputEffect::attach(World& world, int64_t endStep) {
  world_ = &world;
  endStep_ = endStep;
  if (!(world.dt() > 0.0))
    return Error{"output: the world has no time step yet (resolve it before the run starts)"};
  return {};
}

Status OutputEffect::begin(World& world, int64_t endStep) {
  Status a = attach(world, endStep);
  if (!a) return a;
  startStep_ = world.stepCount();
  const double dt = world.dt();
  vtuEvery_ = stepsPerInterval(spec_.vtuInterval, dt);
  seriesEvery_ = stepsPerInterval(spec_.seriesInterval, dt);
  checkpointEvery_ = stepsPerInterval(spec_.checkpointInterval, dt);
  snapshots_.clear();
  lastSnapshotStep_ = lastRowStep_ = -1;
  // stats() counts contacts only over a valid neighbour list (adding effects invalidates it)
  if (!coreOf(world).listValid) coreOf(world).rebuild();
  Status s = series_.create(path(kSeriesFile));
  if (!s) return error_ = s;
  // the state the run starts from: snapshot 0 and the first row
  if (Status v = writeSnapshot(); !v) return error_ = v;
  if (Status r = writeRow(); !r) return error_ = r;
  return {};
}

Status OutputEffect::resume(World& world, int64_t endStep) {
  Status a = attach(world, endStep);
  if (!a) return a;
  Status s = series_.resume(path(kSeriesFile), seriesBytes_);
  if (!s) return error_ = s;
  // the collection as it was at the checkpoint; later snapshots are written again
  if (Status p = writePvd(path(kPvdFile), snapshots_); !p) return error_ = p;
  return {};
}

Status OutputEffect::finish() {
  if (!world_) return Error{"output: finish() before begin()"};
  if (!error_) return error_;
  if (lastSnapshotStep_ != world_->stepCount())
    if (Status v = writeSnapshot(); !v) return error_ = v;
  if (lastRowStep_ != world_->stepCount())
    if (Status r = writeRow(); !r) return error_ = r;
  series_.close();
  return {};
}

Status OutputEffect::writeSnapshot() {
  const int index = int(snapshots_.size());
  const std::string file = snapshotName(index);
  Status s = writeParticleVtu(path(file), world_->particles(), encoding_);
  if (!s) return s;
  snapshots_.push_back({world_->time(), file});
  lastSnapshotStep_ = world_->stepCount();
  return writePvd(path(kPvdFile), snapshots_);
}

Status OutputEffect::writeRow() {
  Status s = series_.append(world_->stats());
  if (s) lastRowStep_ = world_->stepCount();
  return s;
}

void OutputEffect::endOfStep(StepContext& ctx) {
  WorldCore& core = coreOf(ctx);
  // after an error, write nothing more (the host stops at its next check)
  if (!error_ || !world_) return;
  if (&coreOf(*world_) != &core) {
    error_ = Error{"output: the effect was attached to another world"};
    return;
  }
  const int64_t k = core.step - startStep_;
  if (vtuEvery_ > 0 && k % vtuEvery_ == 0)
    if (Status s = writeSnapshot(); !s) error_ = s;
  if (error_ && seriesEvery_ > 0 && k % seriesEvery_ == 0)
    if (Status s = writeRow(); !s) error_ = s;
  // last: the checkpoint then records the files as they now are
  if (error_ && checkpointEvery_ > 0 && k % checkpointEvery_ == 0 && core.step != endStep_) {
    if (Status s = world_->saveCheckpoint(path(kRunCheckpoint)); !s)
      error_ = s;
    else
      ++checkpoints_;
  }
}

bool OutputEffect::touchesParticlesAt(const StepContext& ctx, const StepEnd& end) const {
  const WorldCore& core = coreOf(ctx);
  if (!error_ || !world_) return false;
  if (&coreOf(*world_) != &core) return true;  // endOfStep records the error
  const int64_t k = end.step - startStep_;
  auto due = [k](int64_t every) { return every > 0 && k % every == 0; };
  return due(vtuEvery_) || due(seriesEvery_) || (due(checkpointEvery_) && end.step != endStep_);
}

Status OutputEffect::checkpointNow() {
  if (!error_) return error_;
  if (!world_) return Error{"output: no run to checkpoint (begin or resume first)"};
  if (Status s = world_->saveCheckpoint(path(kRunCheckpoint)); !s) return s;
  ++checkpoints_;
  return {};
}

std::string OutputEffect::saveState() const {
  ByteWriter w;
  w.put(kStateVersion);
  w.put(startStep_);
  w.put(vtuEvery_);
  w.put(seriesEvery_);
  w.put(checkpointEvery_);
  w.put(lastSnapshotStep_);
  w.put(lastRowStep_);
  w.put<uint64_t>(series_.isOpen() ? series_.bytes() : seriesBytes_);
  std::vector<double> times;
  for (const PvdEntry& e : snapshots_) times.push_back(e.time);
  w.putVector(times);
  return w.bytes;
}

bool OutputEffect::restoreState(const std::string& bytes) {
  ByteReader r(bytes.data(), bytes.size());
  uint32_t version = 0;
  std::vector<double> times;
  const bool ok = r.get(version) && version == kStateVersion && r.get(startStep_) &&
                  r.get(vtuEvery_) && r.get(seriesEvery_) && r.get(checkpointEvery_) &&
                  r.get(lastSnapshotStep_) && r.get(lastRowStep_) && r.get(seriesBytes_) &&
                  r.getVector(times, uint64_t(1) << 32) && r.remaining() == 0;
  if (!ok) return false;
  snapshots_.clear();
  for (std::size_t k = 0; k < times.size(); ++k) snapshots_.push_back({times[k], snapshotName(int(k))});
  return true;
}

}  // namespace dem::output
