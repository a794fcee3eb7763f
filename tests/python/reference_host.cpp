// The C++ side of the Python bindings' bit-identical test (tests/python/test_same_as_cpp.py):
// a host that uses only the public API, and the same sequence of calls the test makes from
// Python. It prints every mean wrench and the final particle state with %a (exact doubles),
// which the test parses with float.fromhex and compares bit for bit.
//
//   dem_python_reference SCENE.yaml SETTLE_STEPS CALLS SUBSTEPS DZ
//
// 1. the scene's falling bed inserted (insertRandomParticles: its seed makes it the same)
// 2. SETTLE_STEPS steps of falling, 3. the model's tools added, 4. CALLS calls of
// stepToolTo lowering tool 0 by DZ metres each, SUBSTEPS steps per call.
#include <cstdio>
#include <cstdlib>
#include <string>

#include "dem/bed.hpp"
#include "dem/scene.hpp"
#include "dem/tool.hpp"
#include "dem/world.hpp"

namespace {
int fail(const std::string& m) {
  std::fprintf(stderr, "dem_python_reference: %s\n", m.c_str());
  return 1;
}
}  // namespace

int main(int argc, char** argv) {
  if (argc != 6) return fail("usage: SCENE.yaml SETTLE_STEPS CALLS SUBSTEPS DZ");
  const long settle = std::atol(argv[2]), calls = std::atol(argv[3]), substeps = std::atol(argv[4]);
  const double dz = std::atof(argv[5]);
  dem::Result<dem::Scene> scene = dem::loadScene(argv[1]);
  if (!scene) return fail(scene.error().message);
  dem::World world(scene->model);
  if (dem::Status s = dem::insertRandomParticles(world, scene->bed.falling); !s)
    return fail(s.error().message);
  if (dem::Status s = world.resolveTimeStep(); !s) return fail(s.error().message);
  if (dem::Status s = world.step(settle); !s) return fail(s.error().message);
  if (dem::Status s = dem::addModelTools(world); !s) return fail(s.error().message);
  const dem::ToolId tool{0};
  const dem::Vec3 start = dem::toolPose(world, tool).position;
  for (long k = 1; k <= calls; ++k) {
    dem::ToolWrench mean;
    const dem::Vec3 target = start - dem::Vec3(0.0, 0.0, dz * double(k));
    if (dem::Status s = dem::stepToolTo(world, tool, target, dem::Quat::Identity(), substeps, &mean); !s)
      return fail(s.error().message);
    const dem::Vec3& f = mean.world.force;
    const dem::Vec3& q = mean.world.torque;
    std::printf("wrench %a %a %a %a %a %a\n", f.x(), f.y(), f.z(), q.x(), q.y(), q.z());
  }
  const dem::ParticleState& p = world.particles();
  for (std::size_t i = 0; i < p.size(); ++i)
    std::printf("particle %lld %a %a %a %a %a %a\n", (long long)p.id[i], p.x[i], p.y[i], p.z[i],
                p.vx[i], p.vy[i], p.vz[i]);
  std::printf("time %a steps %lld\n", world.time(), (long long)world.stepCount());
  return 0;
}
