#include "study/plate_drag.hpp"

#include <omp.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <sys/resource.h>
#include <time.h>

#include "analysis/drag_series.hpp"
#include "dem/packing.hpp"
#include "core/stop_request.hpp"
#include "dem/tool.hpp"
#include "dem/version.hpp"
#include "dem/world.hpp"
#include "io/binary_io.hpp"
#include "io/json.hpp"
#include "io/mesh/mesh_loader.hpp"
#include "run/progress.hpp"
#include "run/scene_runner.hpp"
#include "tool/tool_effect.hpp"
#include "tool/tool_mesh.hpp"
#include "world/particle_edit.hpp"
#include "world/world_core.hpp"

namespace dem {

namespace fs = std::filesystem;

namespace {

using Clock = std::chrono::steady_clock;

const ToolSpec& plateSpec(const Model& m, const std::string& name) {
  for (const ToolSpec& t : m.tools)
    if (t.name == name) return t;
  return m.tools.front();  // loadPlateDragConfig checked the name
}

// The scene for one packing: the model with the packing's friction, seed, layers and region.
std::shared_ptr<const Model> withPacking(const Model& m, const Packing* k) {
  auto out = std::make_shared<Model>(m);
  if (k) {
    out->bed.falling.muS0 = k->muS0;
    out->bed.falling.muR0 = k->muR0;
    out->bed.falling.seed = k->seed;
    if (k->layers > 0) out->bed.falling.layers = k->layers;
    if (k->region) out->bed.falling.region = *k->region;
  }
  return out;
}

// The bed's scene: the same model without its tools (the bed is prepared without the plate
// and saved once, so every tool variant is dragged through the same packing), and no
// snapshots or series during preparation.
std::shared_ptr<const Model> bedModel(const Model& m) {
  auto out = std::make_shared<Model>(m);
  out->tools.clear();
  out->output.vtuInterval = 0.0;
  out->output.seriesInterval = 0.0;
  return out;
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

// Free surface along x: per x bin, the mean over y-columns of the top of the highest particle,
// in the plate's band |y - yc| <= halfWidth (h, the trough) and over the container's whole
// width (hFull, which also sees the berms the plate pushed aside).
struct Profile {
  std::vector<double> x, h, hFull;
  // particle volume per x bin over the container's whole width and height, m^3 (empty where a
  // run resumed from files written before it was recorded)
  std::vector<double> volume;
};
std::vector<double> meanOverY(const ParticleState& p, const Aabb& box, int nx, double bin) {
  const int ny = std::max(1, int(std::round((box.hi.y() - box.lo.y()) / bin)));
  const SurfaceMap m = measureSurface(p, box, nx, ny);
  std::vector<double> h(nx, 0.0);
  for (int i = 0; i < nx; ++i) {
    for (int j = 0; j < ny; ++j) h[i] += m.height[std::size_t(j) * nx + i];
    h[i] /= ny;
  }
  return h;
}
Profile surfaceProfile(const ParticleState& p, const Aabb& container, double yc, double halfWidth,
                       double bin) {
  Aabb band = container;
  band.lo.y() = yc - halfWidth;
  band.hi.y() = yc + halfWidth;
  const int nx = std::max(1, int(std::round((band.hi.x() - band.lo.x()) / bin)));
  Profile out;
  for (int i = 0; i < nx; ++i)
    out.x.push_back(band.lo.x() + (i + 0.5) * (band.hi.x() - band.lo.x()) / nx);
  out.h = meanOverY(p, band, nx, bin);
  out.hFull = meanOverY(p, container, nx, bin);
  return out;
}

// Fills p.volume: each particle's volume split exactly between the x bins it spans (the
// profile's bins, equal widths over the container), so a particle that moves a little moves
// a little volume, not all of it from one bin to the next.
void countParticleVolume(const ParticleState& ps, const Aabb& container, Profile& p) {
  const std::size_t nx = p.x.size();
  p.volume.assign(nx, 0.0);
  const double lo = container.lo.x(), w = (container.hi.x() - lo) / double(nx);
  for (const int32_t i : ps.slotsInIdOrder()) {  // sums in id order (packing.cpp)
    const double c = ps.x[i], r = ps.radius[i];
    const long b0 = std::max(0L, long(std::floor((c - r - lo) / w)));
    const long b1 = std::min(long(nx) - 1, long(std::floor((c + r - lo) / w)));
    for (long b = b0; b <= b1; ++b)
      p.volume[std::size_t(b)] += sphereSliceVolume(c, r, lo + double(b) * w, lo + double(b + 1) * w);
  }
}

std::string profileCsv(const Profile& p) {
  std::ostringstream s;
  s.precision(17);  // round-trips: a resumed drag reads the profile before back from this file
  const bool vol = p.volume.size() == p.x.size();
  s << "x_m,h_m,h_full_width_m" << (vol ? ",particle_volume_m3" : "") << '\n';
  for (std::size_t i = 0; i < p.x.size(); ++i) {
    s << p.x[i] << ',' << p.h[i] << ',' << p.hFull[i];
    if (vol) s << ',' << p.volume[i];
    s << '\n';
  }
  return s.str();
}

bool readProfile(const std::string& path, Profile& p) {
  std::ifstream in(path);
  std::string line;
  if (!std::getline(in, line)) return false;
  const bool vol = line.find("particle_volume_m3") != std::string::npos;
  while (std::getline(in, line)) {
    double x, h, hf, v;
    const int want = vol ? 4 : 3;
    if (std::sscanf(line.c_str(), "%lf,%lf,%lf,%lf", &x, &h, &hf, &v) < want) return false;
    p.x.push_back(x);
    p.h.push_back(h);
    p.hFull.push_back(hf);
    if (vol) p.volume.push_back(v);
  }
  return !p.x.empty();
}

std::string dragCsv(const std::vector<DragSample>& s) {
  std::ostringstream o;
  o.precision(12);
  o << "t_s,X_m,Fx_N,Fy_N,Fz_N\n";
  for (const DragSample& d : s) o << d.t << ',' << d.X << ',' << d.fx << ',' << d.fy << ',' << d.fz << '\n';
  return o.str();
}

bool readDragCsv(const std::string& path, std::vector<DragSample>& out) {
  std::ifstream in(path);
  std::string line;
  if (!std::getline(in, line)) return false;
  while (std::getline(in, line)) {
    DragSample d;
    if (std::sscanf(line.c_str(), "%lf,%lf,%lf,%lf,%lf", &d.t, &d.X, &d.fx, &d.fy, &d.fz) != 5)
      return false;
    out.push_back(d);
  }
  return true;
}

// The drag's own state beside its checkpoint: where the plate started, what the insertion
// removed, the window of the averager in progress.
struct DragState {
  double x0 = 0.0, y0 = 0.0, z0 = 0.0, tStart = 0.0;
  int64_t removed = 0;
  DragAverager::Partial partial;
  // wall time of the earlier calls of a resumed run (all of it, and the drag loop's), up to
  // the checkpoint resumed from; unknown (< 0) in a state written before they were recorded
  double wallBefore = 0.0, dragWallBefore = 0.0;
};

std::string stateJson(const DragState& s) {
  io::JsonWriter j;
  j.number("x0_m", s.x0);
  j.number("y0_m", s.y0);
  j.number("z0_m", s.z0);
  j.number("t_start_s", s.tStart);
  j.integer("removed", s.removed);
  j.number("wall_s", s.wallBefore);
  j.number("drag_wall_s", s.dragWallBefore);
  j.numbers("partial", {s.partial.t0, s.partial.tw, s.partial.ts, s.partial.xw, s.partial.fx,
                        s.partial.fy, s.partial.fz, s.partial.open ? 1.0 : 0.0});
  return j.text();
}

bool readState(const std::string& path, DragState& s) {
  auto t = io::readFile(path);
  if (!t) return false;
  s.x0 = io::jsonNumber(*t, "x0_m");
  s.y0 = io::jsonNumber(*t, "y0_m");
  s.z0 = io::jsonNumber(*t, "z0_m");
  s.tStart = io::jsonNumber(*t, "t_start_s");
  s.removed = int64_t(io::jsonNumber(*t, "removed"));
  std::string v;
  const bool timed = io::jsonValue(*t, "wall_s", v) && io::jsonValue(*t, "drag_wall_s", v);
  s.wallBefore = timed ? io::jsonNumber(*t, "wall_s") : -1.0;
  s.dragWallBefore = timed ? io::jsonNumber(*t, "drag_wall_s") : -1.0;
  if (!io::jsonValue(*t, "partial", v)) return false;
  double a[8];
  if (std::sscanf(v.c_str(), "[%lf, %lf, %lf, %lf, %lf, %lf, %lf, %lf]", &a[0], &a[1], &a[2],
                  &a[3], &a[4], &a[5], &a[6], &a[7]) != 8)
    return false;
  s.partial = {a[0], a[1], a[2], a[3], a[4], a[5], a[6], a[7] != 0.0};
  return true;
}

// CPU seconds of the whole process (every thread) so far.
double processCpuSeconds() {
  timespec t{};
  return clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t) == 0 ? double(t.tv_sec) + 1e-9 * double(t.tv_nsec)
                                                         : 0.0;
}

// Peak resident memory of this process: VmHWM from /proc/self/status, else getrusage.
double peakMemoryBytes() {
  std::ifstream in("/proc/self/status");
  std::string line;
  while (std::getline(in, line)) {
    long long kb = 0;
    if (std::sscanf(line.c_str(), "VmHWM: %lld kB", &kb) == 1) return double(kb) * 1024.0;
  }
  rusage u{};
  return getrusage(RUSAGE_SELF, &u) == 0 ? double(u.ru_maxrss) * 1024.0 : 0.0;
}

// The prepared bed of another folder (PlateDragOptions::bedDir): its packing from bed.json.
// With `fingerprint`, the bed must have been prepared for a bed of that fingerprint.
Result<RunReport> readBed(const std::string& dir, const std::string* fingerprint) {
  const std::string json = (fs::path(dir) / "bed.json").string();
  if (!fs::exists((fs::path(dir) / "bed.ckpt")))
    return Error{dir + ": no prepared bed (bed.ckpt) in this folder"};
  auto t = io::readFile(json);
  if (!t) return t.error();
  std::string fp;
  if (fingerprint && (!io::jsonValue(*t, "bed_fingerprint", fp) || fp != *fingerprint))
    return Error{json + ": bed_fingerprint: expected " + *fingerprint +
                 " (this scene's bed), got " + (fp.empty() ? std::string("none") : fp) +
                 ": the bed was prepared for another scene. A prepared bed serves the scenes that "
                 "differ from its own only in their tools and drag (the same bed, materials and "
                 "pairs, walls, gravity, effects, time step and neighbour settings)"};
  RunReport r;
  r.outDir = dir;
  r.phi0 = io::jsonNumber(*t, "phi0");
  r.coordination = io::jsonNumber(*t, "Z");
  r.surface = io::jsonNumber(*t, "surface_m");
  if (!io::jsonValue(*t, "engine_version", r.bedEngineVersion)) r.bedEngineVersion.clear();
  r.bedReused = true;
  return r;
}

// steps between overlap samples during the drag
constexpr int64_t kOverlapEvery = 50;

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
    WorldCore& w = coreOf(ctx);
    if (!(w.time > st_.tStart + 1e-12)) return;  // the rest before the drag is not recorded
    const ToolWrench f = plate_.wrench();
    const double X = plate_.pose().position.x() - st_.x0;
    // drag = the force resisting the motion: minus the x force the particles put on the plate
    avg_.add(w.time - st_.tStart, w.dt, X, -f.world.force.x(), -f.world.force.y(),
             -f.world.force.z());
  }

 private:
  const ToolEffect& plate_;
  const DragState& st_;  // tStart, x0
  DragAverager& avg_;
};

// Steps until the time reaches t: at least 1, and never past it (the step's rounding)
int64_t stepsBefore(const World& w, double t) {
  const double k = std::floor((t - w.time()) / w.dt());
  return k >= 1.0 ? int64_t(std::min(k, 1e15)) : 1;
}

}  // namespace

Result<PlateDragResult> runPlateDrag(const PlateDragConfig& cfg, const PlateDragOptions& opt,
                                     const Packing* packing) {
  const auto t0 = Clock::now();
  const PlateDragSpec& d = cfg.drag;
  auto model = withPacking(*cfg.model, packing);
  const Model& m = *model;
  PlateDragResult res;
  res.outDir = opt.outDir.empty() ? m.output.directory : opt.outDir;
  if (res.outDir.empty()) return Error{cfg.file + ": output.directory: no output folder (give one or --out)"};
  std::error_code ec;
  fs::create_directories(res.outDir, ec);
  if (ec) return Error{res.outDir + ": cannot create the output folder (" + ec.message() + ")"};
  auto in = [&](const char* f) { return (fs::path(res.outDir) / f).string(); };
  const std::string summaryPath = in("summary.json"), ckpt = in("drag.ckpt"),
                    statePath = in("drag_state.json");
  if (fs::exists(summaryPath) && !opt.overwrite) {
    if (!opt.resume)
      return Error{summaryPath + ": the folder holds a finished run; pass --overwrite to replace it"};
    res.alreadyFinished = true;
    auto t = io::readFile(summaryPath);
    if (t) {
      res.phi0 = io::jsonNumber(*t, "phi0");
      res.Z = io::jsonNumber(*t, "Z");
      res.meanDrag = io::jsonNumber(*t, "mean_drag_N");
      res.sigmaOverMean = io::jsonNumber(*t, "sigma_over_mean");
      res.fmaxOverF10 = io::jsonNumber(*t, "fmax_over_f10");
      for (std::size_t k = 0; k < d.phiRanges.size(); ++k)
        res.phiF.push_back(io::jsonNumber(*t, "phi_f_" + std::to_string(k)));
      if (t->find("\"phi_f_counted_0\"") != std::string::npos)
        for (std::size_t k = 0; k < d.phiRanges.size(); ++k)
          res.phiFCounted.push_back(io::jsonNumber(*t, "phi_f_counted_" + std::to_string(k)));
      res.particles = int64_t(io::jsonNumber(*t, "particles"));
      res.sigmaDrag = io::jsonNumber(*t, "sigma_drag_N");
      res.wallTime = io::jsonNumber(*t, "wall_time_s");
      res.particleStepsPerSecond = io::jsonNumber(*t, "particle_steps_per_s");
      if (t->find("\"particle_steps_per_cpu_s\"") != std::string::npos) {
        res.particleStepsPerCpuSecond = io::jsonNumber(*t, "particle_steps_per_cpu_s");
        res.threads = int(io::jsonNumber(*t, "threads"));
      }
      res.maxOverlapOverD = io::jsonNumber(*t, "max_overlap_over_d");
      res.peakMemoryBytes = io::jsonNumber(*t, "peak_memory_bytes");
      res.dragWallTime = io::jsonNumber(*t, "drag_wall_time_s");
    }
    return res;
  }
  if (opt.threads > 0) omp_set_num_threads(opt.threads);

  // 1. the bed, prepared once without the plate and reused
  RunOptions bo;
  bo.outDir = in("bed");
  bo.quiet = opt.quiet;
  bo.threads = opt.threads;
  bo.bedWallLimit = opt.wallLimit;
  const std::string sceneBed = opt.bedDirSameScene ? bedFingerprint(*bedModel(m)) : std::string();
  auto bed = opt.bedDir.empty() ? ensureBed(bedModel(m), bo)
                                : readBed(opt.bedDir, opt.bedDirSameScene ? &sceneBed : nullptr);
  if (!bed) return bed.error();
  if (bed->bedInterrupted) {  // stopped at the wall limit with a checkpoint: run again
    res.interrupted = true;
    return res;
  }
  res.bedWallTime = bed->prepareWallTime;
  res.phi0 = bed->phi0;
  res.Z = bed->coordination;
  res.bedEngineVersion = bed->bedEngineVersion;

  // the plate's geometry in its own frame, for placing it and for the insertion
  const ToolSpec& spec0 = plateSpec(m, d.tool);
  std::vector<Vec3> codeVerts;
  for (const Vec3& v : spec0.meshData.vertices) codeVerts.push_back(v * spec0.scale);
  Result<ToolMesh> mesh = spec0.mesh.empty()
                              ? buildToolMesh(codeVerts, spec0.meshData.triangles, "<code>")
                              : loadToolMesh(spec0.mesh, spec0.scale);
  if (!mesh) return mesh.error();
  const Aabb local = mesh->bounds;

  Progress progress(m.output.progressInterval, opt.quiet);
  std::unique_ptr<World> world;
  DragState st;
  DragAverager avg(d.averageRate);
  Profile before;
  ToolSpec spec = spec0;
  // the paper's ramp after a rest of relaxTime (the motion clock starts when the tool is added)
  spec.motion.kind = ToolMotionSpec::Kind::Ramp;
  spec.motion.velocity = Vec3(d.speed, 0, 0);
  spec.motion.accelTime = d.rampTime;
  spec.motion.delay = d.relaxTime;
  auto addPlate = [&](World& w) -> Status {
    auto id = addTool(w, spec);
    return id ? Status{} : Status(id.error());
  };
  // the field probe, when the scene asks for it, follows the plate from the drag's start
  FieldProbe* probe = nullptr;
  auto addProbe = [&](World& w) -> Status {
    if (!d.fields) return {};
    FieldSpec f = *d.fields;
    f.tool = d.tool;
    f.speed = d.speed;
    f.startTime = st.tStart;
    f.surface = bed->surface;
    if (f.windowTo < f.windowFrom) {
      f.windowFrom = d.steadyFrom;
      f.windowTo = d.steadyTo;
    }
    auto p = makeFieldProbe(f, in("fields"));
    if (!p) return p.error();
    probe = p->get();
    w.addEffect(std::move(*p));
    return {};
  };
  // the drag series' recorder, after the plate and the probe (its state is in drag_state.json)
  auto addRecorder = [&](World& w) -> Status {
    const ToolEffect* plate = nullptr;
    for (const auto& e : coreOf(w).effects())
      if (auto* t = dynamic_cast<const ToolEffect*>(e.get()); t && t->spec().name == d.tool)
        plate = t;
    if (!plate) return Error{cfg.file + ": plate_drag.tool: the tool was not added"};
    w.addEffect(std::make_unique<DragRecorder>(*plate, st, avg));
    return {};
  };
  const bool resume = opt.resume && !opt.overwrite && fs::exists(ckpt) && fs::exists(statePath);
  if (resume) {
    if (!readState(statePath, st) || !readProfile(in("surface_before.csv"), before) ||
        !readDragCsv(in("drag.csv"), avg.samples()))
      return Error{res.outDir + ": drag.ckpt has no readable drag_state.json, surface_before.csv or drag.csv beside it; pass --overwrite to start again"};
    avg.partial() = st.partial;
    spec.position = Vec3(st.x0, st.y0, st.z0);  // the plate as it was added
    Status added;
    auto loaded = World::loadCheckpoint(model, ckpt, [&](World& w) {
      added = addPlate(w);
      if (added) added = addProbe(w);
      if (added) added = addRecorder(w);
    });
    if (!added) return added.error();
    // (a checkpoint of another build of the drag, e.g. one from before the drag series was
    // an effect, holds other effects: say how to go on)
    if (!loaded)
      return Error{loaded.error().message + "; if the drag was checkpointed by another build "
                   "of the engine, pass --overwrite to start it again"};
    world = std::make_unique<World>(std::move(*loaded));
    res.removedForInsertion = st.removed;
    if (!opt.quiet) std::fprintf(stderr, "dem: resuming %s at step %lld\n", ckpt.c_str(), (long long)world->stepCount());
  } else {
    fs::remove(ckpt, ec);
    auto loaded = World::loadCheckpoint(model, bed->outDir + "/bed.ckpt");
    if (!loaded) return loaded.error();
    world = std::make_unique<World>(std::move(*loaded));
    // a bed prepared at other settings: the drag's own time step (the checkpoint carries the bed's)
    if (!opt.bedDir.empty())
      if (Status ts = world->resolveTimeStep(); !ts) return ts.error();
    const ParticleState& p = world->particles();
    // 2. place the plate: its lowest point d below the measured free surface
    const Aabb lb = worldBounds(local, Vec3::Zero(), spec.orientation);
    spec.position.z() = bed->surface - d.depth - lb.lo.z();
    st.x0 = spec.position.x();
    st.y0 = spec.position.y();
    st.z0 = spec.position.z();
    const Aabb wb = worldBounds(local, spec.position, spec.orientation);
    const double bin = d.profileBin > 0.0 ? d.profileBin : 2.0 * p.meanDiameter();
    before = surfaceProfile(p, m.container, 0.5 * (wb.lo.y() + wb.hi.y()),
                            0.5 * (wb.hi.y() - wb.lo.y()), bin);
    // 3. insert it: particles the plate's box would cut are removed (the paper's plate
    //    stood in the container while the bed was made; this leaves the same packing
    //    around it, minus the particles in its volume)
    std::vector<int64_t> cut;
    for (std::size_t i = 0; i < p.size(); ++i) {
      const double r = p.radius[i];
      if (p.x[i] > wb.lo.x() - r && p.x[i] < wb.hi.x() + r && p.y[i] > wb.lo.y() - r &&
          p.y[i] < wb.hi.y() + r && p.z[i] > wb.lo.z() - r && p.z[i] < wb.hi.z() + r)
        cut.push_back(p.id[i]);
    }
    st.removed = int64_t(removeParticles(*world, cut));
    res.removedForInsertion = st.removed;
    // the particle volume by x after the insertion: what the drag itself moves, for phi_f
    // counted (step 6)
    countParticleVolume(world->particles(), m.container, before);
    // 4. the plate rests for relaxTime, then ramps (spec.motion)
    Status a = addPlate(*world);
    if (!a) return a.error();
    st.tStart = world->time() + d.relaxTime;
    if (Status pr = addProbe(*world); !pr) return pr.error();
    if (Status rr = addRecorder(*world); !rr) return rr.error();
    Status w1 = io::writeFileAtomic(in("surface_before.csv"), profileCsv(before));
    if (!w1) return w1.error();
  }
  World& w = *world;
  const ToolId plate = findTool(w, d.tool);
  if (!plate.valid()) return Error{cfg.file + ": plate_drag.tool: the tool was not added"};
  const double dt = w.dt() > 0.0 ? w.dt() : 0.0;
  res.particles = int64_t(w.particleCount());
  res.dt = dt;
  // total drag time: ramp distance V t_a / 2, the rest at V
  const double rampDist = 0.5 * d.speed * d.rampTime;
  const double dragTime = d.rampTime + std::max(0.0, d.distance - rampDist) / d.speed;
  const double tEnd = st.tStart + dragTime;

  const double wallBefore = st.wallBefore, dragWallBefore = st.dragWallBefore;
  const auto tRun = Clock::now();
  const double cpuRun = processCpuSeconds();
  auto checkpoint = [&]() -> Status {
    st.partial = avg.partial();
    if (wallBefore >= 0.0) {
      const Clock::time_point now = Clock::now();
      st.wallBefore = wallBefore + std::chrono::duration<double>(now - t0).count();
      st.dragWallBefore = dragWallBefore + std::chrono::duration<double>(now - tRun).count();
    }
    if (Status s = io::writeFileAtomic(in("drag.csv"), dragCsv(avg.samples())); !s) return s;
    if (Status s = io::writeFileAtomic(statePath, stateJson(st)); !s) return s;
    return w.saveCheckpoint(ckpt);
  };

  // 5. drag, the force on the plate every step, averaged at the configured rate
  progress.startPhase("drag", tEnd - (st.tStart - d.relaxTime));
  const int64_t stepsStart = w.stepCount(), aheadStart = coreOf(w).pipeline().stepsBegunAhead;
  const double ckEvery = d.checkpointInterval;
  double nextCk = ckEvery > 0.0 ? w.time() + ckEvery : 1e300;
  // the largest overlap, sampled: particle pairs and walls (World::stats) and the plate
  double maxOverlap = 0.0;
  auto sampleOverlap = [&]() {
    maxOverlap = std::max(maxOverlap, w.maxOverlap());
    for (const ToolContactInfo& c : toolContacts(w, plate)) maxOverlap = std::max(maxOverlap, c.overlap);
  };
  while (w.time() < tEnd - 0.5 * w.dt()) {
    // one call up to the next look at the particles (the overlap sample, a checkpoint, the
    // end): the recorder takes each step's drag, and the call's steps fuse (World::step)
    int64_t n = kOverlapEvery - w.stepCount() % kOverlapEvery;
    n = std::min(n, stepsBefore(w, tEnd - 0.5 * w.dt()));
    if (nextCk < 1e300) n = std::min(n, stepsBefore(w, nextCk));
    Status s = w.step(n);
    if (!s) {
      checkpoint();
      return s.error();
    }
    if (w.stepCount() % kOverlapEvery == 0) sampleOverlap();
    if (w.time() >= nextCk) {
      if (Status c = checkpoint(); !c) return c.error();
      nextCk += ckEvery;
    }
    progress.update(w.stepCount(), w.time() - (st.tStart - d.relaxTime));
    const bool signalled = stopRequested();  // core/stop_request.hpp
    if (signalled || (opt.wallLimit >= 0.0 &&
                      std::chrono::duration<double>(Clock::now() - tRun).count() >= opt.wallLimit)) {
      progress.finishPhase();
      if (Status c = checkpoint(); !c) return c.error();
      if (!opt.quiet && signalled)
        std::fprintf(stderr, "dem: stopped on request at step %lld; checkpoint %s written, run "
                     "again to resume\n", (long long)w.stepCount(), ckpt.c_str());
      else if (!opt.quiet)
        std::fprintf(stderr, "dem: wall-clock limit of %g s reached at step %lld; checkpoint %s "
                     "written, run again to resume\n", opt.wallLimit, (long long)w.stepCount(),
                     ckpt.c_str());
      res.interrupted = true;
      return res;
    }
  }
  progress.finishPhase();
  if (probe)
    if (Status f = probe->finish(); !f) return f.error();
  const double runSeconds = std::chrono::duration<double>(Clock::now() - tRun).count();
  const double runCpuSeconds = processCpuSeconds() - cpuRun;
  // the whole drag's steps, resumed or not (dt is fixed during the drag); the rate below is
  // this call's own
  const int64_t stepsThisCall = w.stepCount() - stepsStart;
  res.stepsThisCall = stepsThisCall;
  res.stepsBegunAhead = coreOf(w).pipeline().stepsBegunAhead - aheadStart;
  res.steps = dt > 0.0 ? int64_t(std::llround((w.time() - (st.tStart - d.relaxTime)) / dt))
                       : stepsThisCall;
  res.dragWallTime = runSeconds + std::max(0.0, dragWallBefore);
  sampleOverlap();
  res.maxOverlapOverD = maxOverlap / std::max(1e-300, w.particles().meanDiameter());

  // 6. the measures
  const DragSummary sum = summarizeDrag(avg.samples(), d.steadyFrom, d.steadyTo, d.yieldDistance);
  res.meanDrag = sum.meanDrag;
  res.sigmaDrag = sum.sigmaDrag;
  res.sigmaOverMean = sum.sigmaOverMean;
  res.fmax = sum.fmax;
  res.f10 = sum.f10;
  res.fmaxOverF10 = sum.fmaxOverF10;
  const ParticleState& p = w.particles();
  const Aabb wb0 = worldBounds(local, Vec3(st.x0, st.y0, st.z0), spec.orientation);
  const double bin = before.x.size() > 1 ? before.x[1] - before.x[0] : 2.0 * p.meanDiameter();
  Profile after = surfaceProfile(p, m.container, 0.5 * (wb0.lo.y() + wb0.hi.y()),
                                 0.5 * (wb0.hi.y() - wb0.lo.y()), bin);
  countParticleVolume(p, m.container, after);
  const bool counted = before.volume.size() == before.x.size() && after.x.size() == before.x.size();
  // phi_f from the surface change (paper §4). The cross-section the plate swept, w x d (plate
  // width, tip depth), keeps its particles: its bulk volume changes by W dh_W per unit length,
  // where dh_W is the mean surface change over the container's whole width W (the trough and
  // the berms beside it). So phi_f (w d + W dh_W) = phi_0 w d. Averaged over each x range.
  const double w0 = wb0.hi.y() - wb0.lo.y(), W = m.container.hi.y() - m.container.lo.y();
  // phi_f counted: the same balance with the particle volume each section gained or lost,
  // counted from the particles (the pile ahead of the plate carries swept material out of
  // the sections behind it, which the surface alone reads as compaction)
  for (const auto& r : d.phiRanges) {
    double dh = 0.0, dv = 0.0;
    int n = 0;
    for (std::size_t i = 0; i < after.x.size() && i < before.x.size(); ++i) {
      const double rel = after.x[i] - st.x0;
      if (rel >= r[0] && rel <= r[1]) {
        dh += after.hFull[i] - before.hFull[i];
        if (counted) dv += after.volume[i] - before.volume[i];
        ++n;
      }
    }
    res.phiF.push_back(n ? volumeFractionAfterDrag(res.phi0, w0 * d.depth, W * dh / n) : 0.0);
    if (counted)  // dv over the range's length n bin: the particle area change
      res.phiFCounted.push_back(
          n ? volumeFractionAfterDragCounted(res.phi0, w0 * d.depth, W * dh / n, dv / (n * bin))
            : 0.0);
  }
  res.wallTime = std::chrono::duration<double>(Clock::now() - t0).count() + std::max(0.0, wallBefore);
  res.particleStepsPerSecond =
      runSeconds > 0.0 ? double(res.particles) * double(stepsThisCall) / runSeconds : 0.0;
  res.threads = omp_get_max_threads();
  res.particleStepsPerCpuSecond =
      runCpuSeconds > 0.0
          ? double(res.particles) * double(stepsThisCall) / runCpuSeconds
          : 0.0;
  res.peakMemoryBytes = peakMemoryBytes();

  // 7. outputs; summary.json last
  if (Status s = io::writeFileAtomic(in("drag.csv"), dragCsv(avg.samples())); !s) return s.error();
  if (Status s = io::writeFileAtomic(in("surface_after.csv"), profileCsv(after)); !s) return s.error();
  io::JsonWriter j;
  // the builds that ran the drag and prepared its bed (dem/version.hpp)
  j.string("engine_version", sourceVersion());
  j.string("bed_engine_version", res.bedEngineVersion.empty() ? "not recorded" : res.bedEngineVersion);
  j.integer("particles", res.particles);
  j.number("dt_s", res.dt);
  j.string("pair_results", pairResultPrecisionName(cfg.model->precision.resolvedPairResults()));
  j.integer("steps", res.steps);
  j.number("phi0", res.phi0);
  j.number("Z", res.Z);
  j.number("mean_drag_N", res.meanDrag);
  j.number("sigma_drag_N", res.sigmaDrag);
  j.number("sigma_over_mean", res.sigmaOverMean);
  j.number("fmax_N", res.fmax);
  j.number("f10_N", res.f10);
  j.number("fmax_over_f10", res.fmaxOverF10);
  j.numbers("steady_window_m", {d.steadyFrom, d.steadyTo});
  j.numbers("phi_f", res.phiF);
  for (std::size_t k = 0; k < res.phiF.size(); ++k)
    j.number(("phi_f_" + std::to_string(k)).c_str(), res.phiF[k]);
  if (!res.phiFCounted.empty()) {  // absent where the run resumed from older files
    j.numbers("phi_f_counted", res.phiFCounted);
    for (std::size_t k = 0; k < res.phiFCounted.size(); ++k)
      j.number(("phi_f_counted_" + std::to_string(k)).c_str(), res.phiFCounted[k]);
  }
  j.number("wall_time_s", res.wallTime);
  j.number("particle_steps_per_s", res.particleStepsPerSecond);
  j.number("particle_steps_per_cpu_s", res.particleStepsPerCpuSecond);
  j.integer("threads", res.threads);
  j.integer("drag_steps_this_call", res.stepsThisCall);
  j.integer("drag_steps_begun_ahead", res.stepsBegunAhead);
  j.number("yield_distance_m", d.yieldDistance);
  j.number("tip_depth_m", d.depth);
  j.number("speed_m_per_s", d.speed);
  j.number("mu_s0", m.bed.falling.muS0);
  j.number("mu_r0", m.bed.falling.muR0);
  j.integer("layers", m.bed.falling.layers);
  {
    const Aabb& r = m.bed.falling.region;
    j.numbers("bed_region_m", {r.lo.x(), r.lo.y(), r.lo.z(), r.hi.x(), r.hi.y(), r.hi.z()});
  }
  j.integer("removed_for_insertion", res.removedForInsertion);
  j.integer("steady_samples", sum.steadySamples);
  if (probe) {  // the window-averaged shear band (analysis/shear_band.hpp); NaN: none found
    const ShearBand& b = probe->windowBand();
    j.boolean("shear_band_found", b.found);
    j.number("shear_band_position_m", b.position);
    j.number("shear_band_fwhm_m", b.fwhm);
    j.number("shear_band_fwhm_d50", b.fwhmD50);
    j.number("shear_band_phi_local", b.phiBand);
    j.number("flow_region_extent_m", b.flowExtent);
  }
  std::vector<double> ranges;
  for (const auto& r : d.phiRanges) ranges.insert(ranges.end(), {r[0], r[1]});
  j.numbers("phi_f_ranges_m", ranges);
  // cost and resolution (the accuracy study, docs/accuracy.md)
  j.number("max_overlap_over_d", res.maxOverlapOverD);
  j.number("peak_memory_bytes", res.peakMemoryBytes);
  j.number("drag_wall_time_s", res.dragWallTime);
  j.number("bed_wall_time_s", res.bedWallTime);
  // false: resumed from a checkpoint that did not record the earlier calls' wall time, so
  // wall_time_s and drag_wall_time_s cover the last call only
  j.boolean("wall_time_covers_all_calls", wallBefore >= 0.0);
  j.string("bed_folder", bed->outDir);
  if (Status s = io::writeFileAtomic(summaryPath, j.text()); !s) return s.error();
  fs::remove(ckpt, ec);
  fs::remove(statePath, ec);
  return res;
}

Result<SweepResult> runPlateDragSweep(const PlateDragConfig& cfg, const PlateDragOptions& opt) {
  SweepResult out;
  if (cfg.sweep.empty()) return Error{cfg.file + ": sweep.packings: the scene lists no packings to sweep"};
  const std::string dir = opt.outDir.empty() ? cfg.model->output.directory : opt.outDir;
  std::vector<std::size_t> order;
  for (int k : opt.packings) {
    if (k < 0 || std::size_t(k) >= cfg.sweep.size())
      return Error{cfg.file + ": sweep.packings: packing " + std::to_string(k) +
                   " was asked for, but the scene lists packings 0 to " +
                   std::to_string(cfg.sweep.size() - 1)};
    order.push_back(std::size_t(k));
  }
  const bool partial = !order.empty();
  if (!partial)
    for (std::size_t k = 0; k < cfg.sweep.size(); ++k) order.push_back(k);
  std::vector<std::size_t> done;  // the packings in the fit
  for (std::size_t k : order) {
    PlateDragOptions o = opt;
    o.outDir = (fs::path(dir) / ("packing_" + std::to_string(k))).string();
    if (opt.collectOnly && !fs::exists(fs::path(o.outDir) / "summary.json")) {
      out.missing.push_back(int(k));
      continue;
    }
    done.push_back(k);
    if (!opt.quiet)
      std::fprintf(stderr, "dem: packing %zu of %zu (mu_s0 %g, mu_r0 %g)\n", k + 1,
                   cfg.sweep.size(), cfg.sweep[k].muS0, cfg.sweep[k].muR0);
    auto r = runPlateDrag(cfg, o, &cfg.sweep[k]);
    if (!r) return r.error();
    out.runs.push_back(*r);
    if (r->interrupted) {
      out.interrupted = true;
      return out;
    }
  }
  if (partial) return out;  // the fit needs every packing: the full sweep writes it
  // Figs. 3, 5, 6: phi_f - phi_0, <F_D> and Z against phi_0, with their fitted lines
  std::vector<double> phi0, dphi, drag, Z;
  std::ostringstream csv;
  csv.precision(10);
  csv << "packing,mu_s0,mu_r0,seed,phi0,Z,mean_drag_N,sigma_over_mean,fmax_over_f10";
  for (std::size_t k = 0; k < cfg.drag.phiRanges.size(); ++k) csv << ",phi_f_" << k;
  csv << ",phi_f_mean,phi_f_fit,phi_f_counted_fit\n";
  // phi_c from phi_f counted too, when every packing in the fit has it
  bool allCounted = !out.runs.empty();
  for (const PlateDragResult& r : out.runs) allCounted = allCounted && !r.phiFCounted.empty();
  std::vector<double> dphiCounted;
  for (std::size_t q = 0; q < out.runs.size(); ++q) {
    const PlateDragResult& r = out.runs[q];
    const std::size_t k = done[q];
    double mean = 0.0;
    for (double f : r.phiF) mean += f;
    mean /= std::max<std::size_t>(1, r.phiF.size());
    // phi_c is fitted to the last x range, the farthest from the start: in a scaled scene the
    // pile the plate pushes ahead holds much of the first ranges' material, which the surface
    // mass balance cannot see (docs/results.md)
    const double last = r.phiF.empty() ? 0.0 : r.phiF.back();
    phi0.push_back(r.phi0);
    dphi.push_back(last - r.phi0);
    drag.push_back(r.meanDrag);
    Z.push_back(r.Z);
    csv << k << ',' << cfg.sweep[k].muS0 << ',' << cfg.sweep[k].muR0 << ',' << cfg.sweep[k].seed
        << ',' << r.phi0 << ',' << r.Z << ',' << r.meanDrag << ',' << r.sigmaOverMean << ','
        << r.fmaxOverF10;
    for (double f : r.phiF) csv << ',' << f;
    csv << ',' << mean << ',' << last << ',';
    if (!r.phiFCounted.empty()) csv << r.phiFCounted.back();
    csv << '\n';
    if (allCounted) dphiCounted.push_back(r.phiFCounted.back() - r.phi0);
  }
  const LineFit fd = fitLine(phi0, dphi), ff = fitLine(phi0, drag), fz = fitLine(phi0, Z);
  out.phiC = fd.zero;
  out.phiCErr = fd.sZero;
  auto fitJson = [](const LineFit& f) {
    io::JsonWriter j;
    j.number("a", f.a);
    j.number("b", f.b);
    j.number("a_err", f.sa);
    j.number("b_err", f.sb);
    j.integer("n", f.n);
    return j;
  };
  io::JsonWriter j;
  std::vector<int64_t> missing(out.missing.begin(), out.missing.end());
  j.integers("missing_packings", missing);  // collectOnly: not in the fit (not finished)
  j.number("phi_c", fd.zero);
  j.number("phi_c_err", fd.sZero);
  j.object("dphi_fit", fitJson(fd));
  if (allCounted) {
    const LineFit fc = fitLine(phi0, dphiCounted);
    j.number("phi_c_counted", fc.zero);
    j.number("phi_c_counted_err", fc.sZero);
    j.object("dphi_counted_fit", fitJson(fc));
  }
  j.object("drag_fit", fitJson(ff));
  j.object("Z_fit", fitJson(fz));
  std::error_code mk;
  fs::create_directories(dir, mk);  // a collect before any packing ran
  if (Status s = io::writeFileAtomic((fs::path(dir) / "sweep.csv").string(), csv.str()); !s) return s.error();
  if (Status s = io::writeFileAtomic((fs::path(dir) / "sweep_fit.json").string(), j.text()); !s) return s.error();
  return out;
}

}  // namespace dem
