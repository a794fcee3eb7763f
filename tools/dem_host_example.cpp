// dem_host_example: the embedding API's host loop (docs/tools.md, dem/tool.hpp), as a host
// application would run it. It builds a World from a YAML scene, prepares the bed, adds the
// scene's tools, and then loops
//
//     set the tool's target pose -> step k DEM substeps -> read the mean force and torque
//
// lowering the plate's tip into the bed and dragging it along +x. Each printed row is the
// impulse-consistent mean over the calls since the last row (the impulse the particles gave
// the tool divided by the time), not a sample of one step.
//
//   dem_host_example [SCENE.yaml] [--substeps K] [--threads N] [--depth-mm D]
//                    [--distance-mm L] [--speed V] [--every N]
//
// SCENE.yaml: default configs/host_example.yaml (a bed and a host-driven tool; the first tool
// is driven). Exit status 0 on success, 1 on an error, 2 on bad usage.
#include <omp.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <string>

#include "cli_help.hpp"
#include "cli_number.hpp"
#include "dem/bed.hpp"
#include "dem/model.hpp"
#include "dem/scene.hpp"
#include "dem/packing.hpp"
#include "dem/particle_file.hpp"
#include "dem/tool.hpp"
#include "dem/world.hpp"

namespace {

const dem::cli::Program kProgram{
    "dem_host_example",
    "usage: dem_host_example [SCENE.yaml] [options]\n"
    "The embedding API's host loop: builds a World from the scene, prepares the bed, lowers the\n"
    "first tool's tip into the bed and drags it along +x, setting its target pose, stepping K\n"
    "substeps and reading the mean force and torque on each call; prints a row every N calls.\n"
    "  SCENE.yaml         a bed and a host-driven tool (default configs/host_example.yaml)\n"
    "  --substeps K       DEM steps per host call (default 20)\n"
    "  --threads N        OpenMP threads\n"
    "  --depth-mm D       the tip's depth under the free surface, mm (default 8)\n"
    "  --distance-mm L    the drag's length along +x, mm (default 30)\n"
    "  --speed V          plunge and drag speed, m/s (default 0.1)\n"
    "  --every N          host calls per printed row (default 10)\n"
    "  -h, --help         this text\n"
    "  --version          the program, the engine's source commit and the build type\n"
    "Exit status 0 on success, 1 on an error, 2 on bad usage.\n"};

int fail(const std::string& msg) {
  std::fprintf(stderr, "dem_host_example: %s\n", msg.c_str());
  return 1;
}

}  // namespace

int main(int argc, char** argv) {
  std::string scene;
  int64_t substeps = 20;
  double depth = 8e-3, distance = 30e-3, speed = 0.1;
  int every = 10;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (const auto rc = dem::cli::standardOption(kProgram, a)) return *rc;
    auto value = [&](const char* flag) {
      if (i + 1 >= argc) std::exit(dem::cli::missingValue(kProgram, flag));
      return argv[++i];
    };
    auto num = [&](const char* flag) {
      const auto v = dem::cli::positiveNumberOption("dem_host_example", flag, value(flag));
      if (!v) std::exit(2);
      return *v;
    };
    // a count: a whole number (2.5 substeps is a typo, not 2)
    auto count = [&](const char* flag, int64_t hi) {
      const auto v = dem::cli::wholeNumberOption("dem_host_example", flag, value(flag), 1, hi);
      if (!v) std::exit(2);
      return *v;
    };
    if (a == "--substeps") substeps = count("--substeps", int64_t(1) << 40);
    else if (a == "--threads") omp_set_num_threads(int(count("--threads", dem::cli::kMaxThreads)));
    else if (a == "--depth-mm") depth = 1e-3 * num("--depth-mm");
    else if (a == "--distance-mm") distance = 1e-3 * num("--distance-mm");
    else if (a == "--speed") speed = num("--speed");
    else if (a == "--every") every = int(count("--every", 1 << 30));
    else if (const auto rc = dem::cli::fileArgument(kProgram, a, scene, "scene file"))
      return *rc;
  }
  if (scene.empty()) scene = "configs/host_example.yaml";

  // 1. the World, from a YAML scene: its model (dem::Model could equally be filled in code)
  // and its bed
  dem::Result<dem::Scene> loaded = dem::loadScene(scene);
  if (!loaded) return fail(loaded.error().message);
  const dem::Scene& sc = *loaded;
  dem::World world(sc.model);
  if (sc.bed.source == dem::BedSpec::Source::Falling) {
    std::fprintf(stderr, "preparing the bed: %lld particles falling...\n",
                 (long long)sc.bed.falling.count);
    dem::Result<dem::BedReport> bed = dem::prepareFallingBed(world, sc.bed.falling);
    if (!bed) return fail(bed.error().message);
  } else if (sc.bed.source == dem::BedSpec::Source::File) {
    dem::Result<int64_t> added = dem::io::addParticlesFromFile(world, sc.bed.file);
    if (!added) return fail(added.error().message);
  } else {
    return fail(scene + ": the scene has no bed");
  }
  if (dem::Status s = world.resolveTimeStep(); !s) return fail(s.error().message);

  // 2. the tools
  if (dem::Status s = dem::addModelTools(world); !s) return fail(s.error().message);
  if (dem::toolCount(world) < 1) return fail(scene + ": the scene has no tools: list");
  const dem::ToolId tool{0};

  // the plunge: the tool's lowest point from 2 mm above the free surface to `depth` under it,
  // at the drag speed (a faster plunge would blast the grains away: the tool warns above its
  // safe speed, dem::toolSafeSpeed). The scene's plate has its origin at its lower edge.
  dem::Aabb foot;
  foot.lo = sc.model->container.lo;
  foot.hi = sc.model->container.hi;
  const double surface = dem::measureSurface(world.particles(), foot, 8, 4).mean();
  dem::ToolPose start = dem::toolPose(world, tool);
  start.position.z() = surface + 2e-3;
  const double zTip = start.position.z();
  const double zEnd = surface - depth;
  // setToolPose: the host puts the tool somewhere at once (here: out of the bed, at rest)
  if (dem::Status s = dem::setToolPose(world, tool, start); !s) return fail(s.error().message);
  const double plungeTime = (zTip - zEnd) / speed;
  const double dt = world.dt();
  const double H = double(substeps) * dt;  // one host call
  const double dragTime = distance / speed;
  std::printf("# %s: %zu particles, dt %.4g s, %lld substeps per call (%.4g s); surface %.2f mm; "
              "tool '%s' (%zu triangles) from z %.2f to %.2f mm, then %.1f mm along +x at %.3g m/s\n",
              scene.c_str(), world.particleCount(), dt, (long long)substeps, H, surface * 1e3,
              dem::toolSpec(world, tool)->name.c_str(), dem::toolTriangleCount(world, tool),
              zTip * 1e3, zEnd * 1e3, distance * 1e3, speed);
  std::printf("# time_s, x_m, z_m, fx_N, fy_N, fz_N, tx_Nm, ty_Nm, tz_Nm (world; torque about "
              "the report point; mean over the rows's interval)\n");

  // 3. the host loop
  const double t0 = world.time();
  const double total = plungeTime + dragTime;
  dem::Wrench acc;
  double accTime = 0.0;
  int calls = 0;
  for (double t = 0.0; t < total - 1e-12;) {
    const double tn = std::min(total, t + H);
    const int64_t k = std::max<int64_t>(1, std::llround((tn - t) / dt));
    // the host's pose at the end of this call: plunge (linear in z), then drag (linear in x)
    dem::Vec3 x = start.position;
    if (tn <= plungeTime) {
      x.z() = zTip + (zEnd - zTip) * tn / plungeTime;
    } else {
      x.z() = zEnd;
      x.x() += speed * (tn - plungeTime);
    }
    if (dem::Status s = dem::setToolTarget(world, tool, x, start.orientation, k); !s)
      return fail(s.error().message);
    if (dem::Status s = world.step(k); !s) return fail(s.error().message);
    const dem::ToolWrench w = dem::toolMeanWrench(world, tool);  // mean over these k steps
    const double span = double(k) * dt;
    acc.force += span * w.world.force;
    acc.torque += span * w.world.torque;
    accTime += span;
    t = world.time() - t0;
    if (++calls % every == 0 || t >= total - 1e-12) {
      const dem::ToolPose p = dem::toolPose(world, tool);
      const dem::Vec3 f = acc.force / accTime, q = acc.torque / accTime;
      std::printf("%.6f, %.6f, %.6f, %.6g, %.6g, %.6g, %.6g, %.6g, %.6g\n", t, p.position.x(),
                  p.position.z(), f.x(), f.y(), f.z(), q.x(), q.y(), q.z());
      acc = dem::Wrench{};
      accTime = 0.0;
    }
  }
  for (const std::string& warn : dem::toolWarnings(world, tool)) std::fprintf(stderr, "%s\n", warn.c_str());
  return 0;
}
