// Field probe cost (not a test): a resting bed of 30,000 touching spheres stepped with no
// probe, with the probe sampling every 20 steps (sections every 10th sample), and again with
// none; then the time of one line and of the xz and xy sections at the defaults (spacing and
// width 1 D50, R = 4 D50). docs/fields.md quotes it.
//   build-<you>/bench/fields_bench [steps=400]
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "analysis/fields.hpp"
#include "analysis/fields_probe.hpp"
#include "dem/world.hpp"
#include "scenes/box_walls.hpp"
#include "scenes/materials.hpp"

using namespace dem;
using Clock = std::chrono::steady_clock;

namespace {

constexpr double kD = 1e-3;  // particle diameter, m

double seconds(Clock::time_point a, Clock::time_point b) {
  return std::chrono::duration<double>(b - a).count();
}

int fail(const std::string& what) {
  std::fprintf(stderr, "fields_bench: %s\n", what.c_str());
  return 1;
}

SectionSpec section(SectionSpec::Plane pl, double level, double lo0, double hi0, double lo1,
                    double hi1, double h) {
  SectionSpec s;
  s.plane = pl;
  s.level = level;
  s.lo[0] = lo0;
  s.hi[0] = hi0;
  s.lo[1] = lo1;
  s.hi[1] = hi1;
  s.spacing = h;
  return s;
}

}  // namespace

int main(int argc, char** argv) {
  const int steps = argc > 1 ? std::atoi(argv[1]) : 400;
  const int nx = 60, ny = 25, nz = 20;
  const double L[3] = {nx * kD, ny * kD, nz * kD};
  auto m = scenes::beadsAndWallModel({"glass", scenes::kGlassDensity}, "wall",
                                     scenes::pairParams(1e4, 2.5e3, 0.9, 0.3, 0.03));
  const int g = scenes::kBeadMaterial;
  EffectSet& e = m->effects;
  e.gravity = e.rotation = e.friction = e.rolling = e.walls = true;
  Aabb box;
  box.hi = Vec3(L[0], L[1], 2 * L[2]);
  scenes::addBoxWalls(*m, box, scenes::kWallMaterial);
  m->timeStep.fractionOfContactTime = 0.16;
  if (Status s = m->validate(); !s) return fail(s.error().message);
  auto run = [&](bool withProbe) -> int {
    World w(m);
    for (int k = 0; k < nz; ++k)
      for (int j = 0; j < ny; ++j)
        for (int i = 0; i < nx; ++i)
          w.addParticle(Vec3((i + 0.5) * kD, (j + 0.5) * kD, (k + 0.5) * kD), 0.5 * kD, g);
    if (Status s = w.resolveTimeStep(); !s) return fail(s.error().message);
    if (Status s = w.step(50); !s) return fail(s.error().message);  // the first rebuilds
    FieldProbe* fp = nullptr;
    if (withProbe) {
      FieldSpec f;
      f.rate = 1.0 / (20 * w.dt());
      f.sectionEvery = 10;
      auto p = makeFieldProbe(f, std::string(DEM_BINARY_DIR) + "/bench_out/fields_bench");
      if (!p) return fail(p.error().message);
      fp = p->get();
      w.addEffect(std::move(*p));
    }
    const auto t0 = Clock::now();
    if (Status s = w.step(steps); !s) return fail(s.error().message);
    const double sec = seconds(t0, Clock::now());
    std::printf("%s: %d steps of %zu particles in %.3f s (%.3g particle-steps/s)",
                withProbe ? "probe" : "no probe", steps, w.particleCount(), sec,
                double(steps) * double(w.particleCount()) / sec);
    if (fp)
      std::printf("; %d samples, %d frames, %.3f s sampling = %.1f ms per sample", fp->samples(),
                  fp->frames(), fp->sampleSeconds(),
                  1e3 * fp->sampleSeconds() / std::max(1, fp->samples()));
    std::printf("\n");
    if (!withProbe) return 0;
    CgParams prm;
    prm.kernel = CgKernel::Gaussian;
    prm.width = kD;
    prm.phiRadius = 4 * kD;
    const SectionSpec ln = section(SectionSpec::Plane::XZ, 0.5 * L[1], 0, L[0], 0.5 * L[2], 0.5 * L[2], kD);
    const SectionSpec xz = section(SectionSpec::Plane::XZ, 0.5 * L[1], 0, L[0], 0, 2 * L[2], kD);
    const SectionSpec xy = section(SectionSpec::Plane::XY, 0.5 * L[2], 0, L[0], 0, L[1], kD);
    for (const SectionSpec* sp : {&ln, &xz, &xy}) {
      const auto t1 = Clock::now();
      const SectionFields sf = computeSection(w.particles(), *sp, prm);
      const double dt1 = seconds(t1, Clock::now());
      std::printf("  %s: %zu points in %.1f ms (%.2f us per point)\n",
                  sp == &ln ? "line" : sp == &xz ? "xz section" : "xy section", sf.size(),
                  1e3 * dt1, 1e6 * dt1 / double(sf.size()));
    }
    return 0;
  };
  for (bool probe : {false, true, false})
    if (int rc = run(probe)) return rc;
  return 0;
}
