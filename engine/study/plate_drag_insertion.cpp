// Phase 2 of the plate drag (study/plate_drag_phases.hpp): the drag's world, built from the
// bed with the plate inserted, or read back from a stopped drag's checkpoint.
#include <cstdio>
#include <filesystem>

#include "io/binary_io.hpp"
#include "io/mesh/mesh_loader.hpp"
#include "study/plate_drag_checks.hpp"
#include "study/plate_drag_phases.hpp"
#include "study/process_usage.hpp"
#include "tool/tool_effect.hpp"
#include "tool/tool_mesh.hpp"
#include "world/particle_edit.hpp"

namespace dem {

namespace fs = std::filesystem;

namespace {

// the plate's index among the model's tools
std::size_t plateIndex(const Model& m, const std::string& name) {
  for (std::size_t k = 0; k < m.tools.size(); ++k)
    if (m.tools[k].name == name) return k;
  return 0;  // loadPlateDragConfig checked the name
}

// The tool's axis-aligned bounds in the world at a pose.
Aabb worldBounds(const Aabb& local, const Vec3& x, const Quat& q) {
  Aabb b;
  b.lo = Vec3::Constant(1e300);
  b.hi = Vec3::Constant(-1e300);
  for (int c = 0; c < 8; ++c) {
    const Vec3 p(c & 1 ? local.hi.x() : local.lo.x(), c & 2 ? local.hi.y() : local.lo.y(),
                 c & 4 ? local.hi.z() : local.lo.z());
    const Vec3 w = x + q * p;
    b.lo = b.lo.cwiseMin(w);
    b.hi = b.hi.cwiseMax(w);
  }
  return b;
}

// The plate as the drag adds it, and its mesh's bounds in its own frame, for placing it and
// for the insertion. Its motion is the paper's ramp after a rest of relaxTime (the motion
// clock starts when the tool is added).
Status preparePlate(PlateDragRun& run) {
  const PlateDragSpec& d = run.drag;
  const Model& scene = *run.scene.model;
  const std::size_t k = plateIndex(scene, d.tool);
  const ToolSpec& spec = scene.tools[k];
  // the mesh the model built (a scene from a file), else built here (a scene made in code)
  run.plateMesh = k < scene.toolMeshes.size() ? scene.toolMeshes[k] : nullptr;
  if (!run.plateMesh) {
    std::vector<Vec3> codeVerts;
    for (const Vec3& v : spec.meshData.vertices) codeVerts.push_back(v * spec.scale);
    Result<ToolMesh> mesh = spec.mesh.empty()
                                ? buildToolMesh(codeVerts, spec.meshData.triangles, "<code>")
                                : loadToolMesh(spec.mesh, spec.scale);
    if (!mesh) return mesh.error();
    run.plateMesh = std::make_shared<const ToolMesh>(std::move(*mesh));
  }
  run.plateLocalBounds = run.plateMesh->bounds;
  run.plate = spec;
  run.plate.motion.kind = ToolMotionSpec::Kind::Ramp;
  run.plate.motion.velocity = Vec3(d.speed, 0, 0);
  run.plate.motion.accelTime = d.rampTime;
  run.plate.motion.delay = d.relaxTime;
  return {};
}

// The drag series: the plate's force and displacement at the end of every step of the drag,
// into the averager. It reads only the plate, never a particle, so the drag steps in calls of
// many steps whose steps each begin inside the step before (Effect::touchesParticlesAt).
class DragRecorder : public Effect {
 public:
  DragRecorder(const ToolEffect& plate, const DragState& st, DragAverager& avg)
      : plate_(plate), st_(st), avg_(avg) {}
  std::string name() const override { return "plate_drag_series"; }
  uint32_t phases() const override { return kPhaseEndOfStep; }
  bool touchesParticlesAt(const StepContext&, const StepEnd&) const override { return false; }
  void endOfStep(StepContext& ctx) override {
    const double t = ctx.time();
    if (!(t > st_.tStart + 1e-12)) return;  // the rest before the drag is not recorded
    const ToolWrench f = plate_.wrench();
    const double X = plate_.pose().position.x() - st_.x0;
    // drag = the force resisting the motion: minus the x force the particles put on the plate
    avg_.add(t - st_.tStart, ctx.dt(), X, -f.world.force.x(), -f.world.force.y(),
             -f.world.force.z());
  }

 private:
  const ToolEffect& plate_;
  const DragState& st_;  // tStart, x0
  DragAverager& avg_;
};

// The plate, then the field probe (when the scene asks for it; it follows the plate from the
// drag's start), then the drag series' recorder (its state is in drag_state.json): the
// effects a drag's checkpoint holds, in this order.
Status addPlateAndRecorders(PlateDragRun& run, World& w, const RunReport& bed) {
  const PlateDragSpec& d = run.drag;
  if (auto id = addTool(w, run.plate, run.plateMesh); !id) return id.error();
  if (d.fields) {
    FieldSpec f = *d.fields;
    f.tool = d.tool;
    f.speed = d.speed;
    f.startTime = run.state.tStart;
    f.surface = bed.surface;
    if (f.windowTo < f.windowFrom) {
      f.windowFrom = d.steadyFrom;
      f.windowTo = d.steadyTo;
    }
    auto p = makeFieldProbe(f, run.file("fields"));
    if (!p) return p.error();
    run.probe = p->get();
    w.addEffect(std::move(*p));
  }
  const ToolEffect* plate = nullptr;
  for (const auto& e : w.effects())
    if (auto* t = dynamic_cast<const ToolEffect*>(e.get()); t && t->spec().name == d.tool)
      plate = t;
  if (!plate) return Error{run.sceneFile + ": plate_drag.tool: the tool was not added"};
  w.addEffect(std::make_unique<DragRecorder>(*plate, run.state, run.series));
  return {};
}

// The stepping's clocks and counters start once the world is ready; the checkpoints follow
// every drag.checkpointInterval of world time from here.
Status startStepping(PlateDragRun& run) {
  World& w = *run.world;
  run.plateId = findTool(w, run.drag.tool);
  if (!run.plateId.valid())
    return Error{run.sceneFile + ": plate_drag.tool: the tool was not added"};
  PlateDragRun::Stepping& s = run.stepping;
  s.wallBefore = run.state.wallBefore;
  s.dragWallBefore = run.state.dragWallBefore;
  s.start = PlateDragRun::Clock::now();
  s.cpuStart = processCpuSeconds();
  s.dt = w.dt() > 0.0 ? w.dt() : 0.0;
  s.firstStep = w.stepCount();
  s.begunAheadAtStart = w.stepCounts().fused;
  const double ckEvery = run.drag.checkpointInterval;
  s.nextCheckpoint = ckEvery > 0.0 ? w.time() + ckEvery : 1e300;
  s.maxOverlap = 0.0;
  return {};
}

}  // namespace

PlateDragRun::PlateDragRun(std::string sceneFileName, Scene packingScene,
                           PlateDragSpec dragSpec, PlateDragOptions runOptions, std::string folder,
                           Clock::time_point started)
    : sceneFile(std::move(sceneFileName)),
      scene(std::move(packingScene)),
      drag(std::move(dragSpec)),
      options(std::move(runOptions)),
      outDir(std::move(folder)),
      callStart(started),
      progress(scene.output.progressInterval, options.quiet),
      series(drag.averageRate) {}

std::string PlateDragRun::file(const char* name) const {
  return (fs::path(outDir) / name).string();
}

Aabb plateStartBounds(const PlateDragRun& run) {
  return worldBounds(run.plateLocalBounds, Vec3(run.state.x0, run.state.y0, run.state.z0),
                     run.plate.orientation);
}

Status insertPlate(PlateDragRun& run, const RunReport& bed, bool atOtherSettings) {
  if (Status s = preparePlate(run); !s) return s;
  const PlateDragSpec& d = run.drag;
  const Model& m = *run.scene.model;
  std::error_code ec;
  fs::remove(run.file("drag.ckpt"), ec);
  auto loaded = World::loadCheckpoint(run.scene.model, bed.outDir + "/bed.ckpt");
  if (!loaded) return loaded.error();
  run.world = std::make_unique<World>(std::move(*loaded));
  World& w = *run.world;
  // a bed prepared at other settings: the drag's own time step (the checkpoint carries the bed's)
  if (atOtherSettings)
    if (Status ts = w.resolveTimeStep(); !ts) return ts.error();
  const ParticleState& p = w.particles();
  // the plate against the bed as it is, before anything changes it (issue 41)
  const PlateDragFindings found =
      checkPlateOnBed(run.sceneFile, run.keys, m, d, bed.surface, p.meanDiameter());
  if (found.refuses(run.options.warningsAreErrors))
    return Error{found.message(run.options.warningsAreErrors)};
  if (!run.options.quiet)
    for (const std::string& wmsg : found.warnings) std::fprintf(stderr, "dem: warning: %s\n", wmsg.c_str());
  // the plate's lowest point d below the measured free surface
  ToolSpec& spec = run.plate;
  const Aabb lb = worldBounds(run.plateLocalBounds, Vec3::Zero(), spec.orientation);
  spec.position.z() = bed.surface - d.depth - lb.lo.z();
  run.state.x0 = spec.position.x();
  run.state.y0 = spec.position.y();
  run.state.z0 = spec.position.z();
  const Aabb wb = worldBounds(run.plateLocalBounds, spec.position, spec.orientation);
  const double bin = d.profileBin > 0.0 ? d.profileBin : 2.0 * p.meanDiameter();
  run.before = surfaceProfile(p, m.container, 0.5 * (wb.lo.y() + wb.hi.y()),
                              0.5 * (wb.hi.y() - wb.lo.y()), bin);
  // the particles the plate's box would cut
  std::vector<int64_t> cut;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const double r = p.radius[i];
    if (p.x[i] > wb.lo.x() - r && p.x[i] < wb.hi.x() + r && p.y[i] > wb.lo.y() - r &&
        p.y[i] < wb.hi.y() + r && p.z[i] > wb.lo.z() - r && p.z[i] < wb.hi.z() + r)
      cut.push_back(p.id[i]);
  }
  run.state.removed = int64_t(removeParticles(w, cut));
  // the particle volume by x after the insertion: what the drag itself moves, for phi_f
  // counted (measurePlateDrag)
  countParticleVolume(w.particles(), m.container, run.before);
  // the drag starts after the plate's rest (its motion's delay, counted from now)
  run.state.tStart = w.time() + d.relaxTime;
  if (Status s = addPlateAndRecorders(run, w, bed); !s) return s;
  if (Status s = io::writeFileAtomic(run.file("surface_before.csv"), profileCsv(run.before)); !s)
    return s;
  return startStepping(run);
}

bool hasStoppedDrag(const PlateDragRun& run) {
  return run.options.resume && !run.options.overwrite && fs::exists(run.file("drag.ckpt")) &&
         fs::exists(run.file("drag_state.json"));
}

Status resumePlateDrag(PlateDragRun& run, const RunReport& bed) {
  if (Status s = preparePlate(run); !s) return s;
  if (!readDragState(run.file("drag_state.json"), run.state) ||
      !readProfile(run.file("surface_before.csv"), run.before) ||
      !readDragCsv(run.file("drag.csv"), run.series.samples()))
    return Error{run.outDir + ": drag.ckpt has no readable drag_state.json, surface_before.csv "
                 "or drag.csv beside it; pass --overwrite to start again"};
  run.series.partial() = run.state.partial;
  run.plate.position = Vec3(run.state.x0, run.state.y0, run.state.z0);  // the plate as it was added
  const std::string ckpt = run.file("drag.ckpt");
  Status added;
  auto loaded = World::loadCheckpoint(run.scene.model, ckpt,
                                      [&](World& w) { added = addPlateAndRecorders(run, w, bed); });
  if (!added) return added.error();
  // a checkpoint another build of the drag wrote may hold other effects: say how to go on
  if (!loaded)
    return Error{loaded.error().message + "; if the drag was checkpointed by another build "
                 "of the engine, pass --overwrite to start it again"};
  run.world = std::make_unique<World>(std::move(*loaded));
  if (!run.options.quiet)
    std::fprintf(stderr, "dem: resuming %s at step %lld\n", ckpt.c_str(),
                 (long long)run.world->stepCount());
  return startStepping(run);
}

}  // namespace dem
