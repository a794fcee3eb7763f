#pragma once
// One rigid mesh tool as an Effect (effect.hpp), registered for four phases:
//  - beginStep: move the tool to its pose at the end of the step (prescribed or host-driven),
//    invalidate the neighbour list when it moved more than skin/2 since its last cull, and
//    warn once when it moves too fast for the particles (tunnelling);
//  - onRebuild: cull candidate particles (within r + skin of the mesh, in the tool frame:
//    what can touch before the next rebuild), through the mesh's triangle tree
//    (triangle_bvh.hpp), and carry the contact records (history, side) by particle id;
//  - prepareOwnedForces: per candidate, the triangles closer than r, asked of the tree each
//    step (O(log n): the cost does not grow with the tessellation), then the contacts of
//    mesh_contact.hpp over them in ascending index (as a scan of every triangle), matched to the
//    previous step's contacts of that particle (nearest contact point, in the tool frame,
//    within r: so history follows a contact sliding from one triangle to the next), the
//    contact law of contact_law.hpp for each, summed per particle into buffers, by the
//    thread that owns it (kPhaseOwnedForces: inside the pair forces' region, before the pair
//    sums); addOwnedForces adds them to the particles once their sums are complete;
//  - afterOwnedForces: the tool's wrench, summed in ascending particle id (thread-count
//    independent, and independent of when the list was rebuilt);
//  - endOfStep: the step's wrench, the impulse-consistent means, and the report's rows when
//    they are due (written by its ToolReportSink: the tool room writes no files).
// Neither beginStep nor endOfStep reads a particle, so a World::step call of many steps fuses
// them (Effect::touchesParticlesAt).
// Histories are stored in the tool frame, so they turn with the tool.
#include <memory>
#include <string>
#include <vector>

#include "dem/effect.hpp"
#include "dem/tool.hpp"
#include "tool/tool_mesh.hpp"
#include "tool/tool_report_sink.hpp"

namespace dem {

class World;
class WorldCore;

class ToolEffect : public Effect {
 public:
  static constexpr int kSlots = 6;  // contacts one particle may have with one tool

  // report: where the rows of spec.report go; null when spec.report.csv is empty
  ToolEffect(WorldCore& w, ToolSpec spec, std::shared_ptr<const ToolMesh> mesh,
             std::unique_ptr<ToolReportSink> report);
  ~ToolEffect() override;

  std::string name() const override { return "tool:" + spec_.name; }
  uint32_t phases() const override {
    return kPhaseBeginStep | kPhaseRebuild | kPhaseOwnedForces | kPhaseEndOfStep;
  }
  void beginStep(StepContext& ctx) override;
  void onRebuild(StepContext& ctx) override;
  void prepareOwnedForces(StepContext& ctx, const OwnedParticles& own) override;
  void addOwnedForces(StepContext& ctx, const OwnedParticles& own) override;
  void afterOwnedForces(StepContext& ctx) override;
  // both, in a parallel region of its own (benchmarks: bench/tool_bench.cpp)
  void addForces(StepContext& ctx) override;
  void endOfStep(StepContext& ctx) override;
  // beginStep moves the tool and endOfStep sums its wrench: neither looks at a particle
  bool touchesParticlesAt(const StepContext&, const StepEnd&) const override { return false; }
  std::string saveState() const override;
  bool restoreState(const std::string& bytes) override;

  // host interface (dem/tool.hpp)
  const ToolSpec& spec() const { return spec_; }
  const ToolMesh& mesh() const { return *mesh_; }
  const TriangleBvh& bvh() const { return *bvh_; }
  bool solid() const { return solid_; }
  const ToolPose& pose() const { return pose_; }
  void setPose(WorldCore& w, const ToolPose& p);
  void setTarget(WorldCore& w, const Vec3& x, const Quat& q, int64_t steps);
  ToolWrench wrench() const;
  ToolWrench meanWrench() const;
  void resetMean();
  std::vector<ToolContactInfo> contacts() const;
  std::vector<TriangleLoad> triangleLoads() const;
  double safeSpeed(const WorldCore& w) const;
  const std::vector<std::string>& warnings() const { return warnings_; }
  std::size_t candidates() const { return slot.size(); }
  Status csvStatus() const {
    return report_ && !report_->error().empty() ? Status(Error{report_->error()}) : Status{};
  }

  // candidates (public for the kernels)
  std::vector<int32_t> slot;
  std::vector<int32_t> bySlot;  // the candidates in ascending slot: a run's are consecutive
  std::vector<int64_t> pid;
  std::vector<uint8_t> deep;                 // may be wholly inside a solid
  // where each candidate was at the cull, or at its last query that found it short of
  // contact (tool frame), and how far from the mesh: while it has moved less than
  // (distance - r) since, no triangle is within r (the distance to a surface changes no
  // faster than the point moves), and the step asks the tree nothing. Speed only: the
  // contacts are the same whenever the tree is asked
  std::vector<double> cullC, cullDist;
  // contact records, kSlots per candidate
  std::vector<int32_t> count;
  std::vector<double> cq, cn, cf, cover, hist;  // tool-frame point, world normal, force on
                                                // the particle, overlap, tool-frame history
  std::vector<int32_t> ctri;
  std::vector<int8_t> cside, cfeat;
  // per-candidate results
  std::vector<double> fx, fy, fz, tx, ty, tz, gx, gy, gz;  // g: torque on the tool
  int width = 0;                             // history doubles per contact
  Mat3 rot = Mat3::Identity();               // tool to world
  Vec3 refPoint = Vec3::Zero();              // report point, world
  using Kernel = void (*)(ToolEffect&, WorldCore&, int64_t i0, int64_t i1);  // particles
  using AddKernel = void (*)(const ToolEffect&, WorldCore&, int64_t i0, int64_t i1);

 private:
  enum class Drive : uint8_t { Prescribed, Twist, Target };
  void updateFrame();
  void checkSpeed(const WorldCore& w);
  void writeCsvRow(double time);

  ToolSpec spec_;
  std::shared_ptr<const ToolMesh> mesh_;
  bool solid_ = false;
  Kernel kernel_ = nullptr;
  AddKernel add_ = nullptr;
  const TriangleBvh* bvh_ = nullptr;  // the mesh's tree, or ownBvh_ for a mesh built without
  TriangleBvh ownBvh_;

  // motion
  ToolPose start_;       // spec pose
  ToolPose pose_;
  double t0_ = 0.0;      // motion clock origin (world time)
  Drive drive_ = Drive::Prescribed;
  ToolPose set_;         // Twist: pose set at time setTime_
  double setTime_ = 0.0;
  Vec3 fromX_ = Vec3::Zero(), toX_ = Vec3::Zero();
  Quat fromQ_ = Quat::Identity(), toQ_ = Quat::Identity();
  int64_t targetSteps_ = 0, targetDone_ = 0;
  Vec3 cullX_ = Vec3::Zero();
  Quat cullQ_ = Quat::Identity();
  double cullReach_ = 0.0;

  // particles seen at the last cull, for the tunnelling check
  double rMin_ = 0.0, mMin_ = 0.0, knMax_ = 0.0;
  bool warned_ = false;
  std::vector<std::string> warnings_;

  // wrench: last step, at the start of this step, and accumulators (world, tool frame)
  double lastTime_ = 0.0;
  Vec3 lastF_ = Vec3::Zero(), lastT_ = Vec3::Zero(), lastFt_ = Vec3::Zero(), lastTt_ = Vec3::Zero();
  Vec3 startF_ = Vec3::Zero(), startT_ = Vec3::Zero(), startFt_ = Vec3::Zero(), startTt_ = Vec3::Zero();
  Vec3 meanI_[4] = {Vec3::Zero(), Vec3::Zero(), Vec3::Zero(), Vec3::Zero()};
  double meanTime_ = 0.0;
  Vec3 csvI_[4] = {Vec3::Zero(), Vec3::Zero(), Vec3::Zero(), Vec3::Zero()};
  double csvTime_ = 0.0;
  int64_t csvSteps_ = 0;
  std::unique_ptr<ToolReportSink> report_;
};

// The effect of a World's tool `id` (tool_api.cpp); null when the World has no such tool.
const ToolEffect* toolEffect(const World& world, ToolId id);
// The error the tool API returns for an id that names no tool.
Error noTool(ToolId id);

}  // namespace dem
