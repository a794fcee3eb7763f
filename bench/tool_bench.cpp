// Tool contact cost (not a test): a plate, then the bucket mesh, moving at 0.5 m/s through a
// lattice bed of ~1e5 particles of the paper's size (d = 0.8 mm, k_n = 1e5 N/m, dt = 1e-6 s).
// Prints, per step: the whole step with and without the tool, the tool's cull (at a rebuild)
// and its contact pass, and, per sphere, FCL's collide against the hand-written narrow phase.
//   build-<you>/bench/tool_bench [particles=100000] [steps=200]
#include <fcl/fcl.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <random>

#include "dem/tool.hpp"
#include "dem/world.hpp"
#include "io/mesh/mesh_loader.hpp"
#include "scenes/tool_scenes.hpp"
#include "tool/mesh_contact.hpp"
#include "tool/tool_effect.hpp"
#include "tool/tool_mesh.hpp"
#include "world/world_core.hpp"

using namespace dem;
using Clock = std::chrono::steady_clock;

namespace {

double seconds(Clock::time_point a, Clock::time_point b) {
  return std::chrono::duration<double>(b - a).count();
}

constexpr double kR = 4e-4;

// A simple-cubic lattice bed of touching spheres (at rest, no forces), 125 x 40 x 20 per 1e5,
// without the spheres the tool would overlap or contain at its start pose (so nothing explodes).
World bed(std::shared_ptr<Model> m, long n, const ToolMesh* tool, const Vec3& X) {
  World w(m);
  const int nz = 20, ny = 40;
  const int nx = int(n / (long(ny) * nz));
  TriangleGrid grid;
  std::vector<int32_t> cand;
  if (tool) grid.build(tool->v, tool->tri, tool->bounds, 2e-3);
  for (int i = 0; i < nx; ++i)
    for (int j = 0; j < ny; ++j)
      for (int l = 0; l < nz; ++l) {
        const Vec3 p(2 * kR * i, 2 * kR * (j - ny / 2), kR + 2 * kR * l);
        bool clear = true;
        if (tool) {
          const Vec3 c = p - X;
          cand.clear();
          grid.query((c.array() - 1.1 * kR).matrix(), (c.array() + 1.1 * kR).matrix(), cand);
          std::sort(cand.begin(), cand.end());
          cand.erase(std::unique(cand.begin(), cand.end()), cand.end());
          MeshHit h[64];
          clear = cand.empty() || meshHits(*tool, c, kR, cand.data(), int(std::min<std::size_t>(cand.size(), 64)), h, 64) == 0;
          // and none inside a solid tool
          if (clear && tool->closed && tool->bounds.contains(c)) clear = tool->windingNumber(c) < 0.5;
        }
        if (clear) w.addParticle(p, kR, 0);
      }
  return w;
}

void run(const char* meshName, const std::string& mesh, long n, int steps, bool withTool,
         double toolX, double toolZ) {
  auto m = scenes::toolModel(true, true, false);
  const Vec3 X(toolX, 0.0, toolZ);
  Result<ToolMesh> tm0 = withTool ? loadToolMesh(mesh, 1e-3) : Result<ToolMesh>(Error{""});
  World w = bed(m, n, withTool ? &*tm0 : nullptr, X);
  if (withTool) {
    ToolSpec s;
    s.mesh = mesh;
    s.scale = 1e-3;
    s.material = 1;
    s.position = X;
    s.motion.kind = ToolMotionSpec::Kind::Ramp;
    s.motion.velocity = Vec3(0.5, 0, 0);  // 0.1 mm into the carved gap during the warm-up
    Result<ToolId> t = addTool(w, s);
    if (!t) {
      std::fprintf(stderr, "%s\n", t.error().message.c_str());
      std::exit(1);
    }
  }
  if (!w.setTimeStep(1e-6).ok()) std::exit(1);
  if (!w.step(200).ok()) std::exit(1);  // warm up: the tool reaches the particles
  const int64_t builds0 = coreOf(w).list.builds;
  const auto t0 = Clock::now();
  if (!w.step(steps).ok()) std::exit(1);
  const auto t1 = Clock::now();
  const double perStep = seconds(t0, t1) / steps;
  std::printf("%-7s %lld neighbour rebuilds in %d steps\n", meshName,
              (long long)(coreOf(w).list.builds - builds0), steps);
  if (!withTool) {
    std::printf("%-7s %7zu particles: step %.3f ms (no tool)\n", meshName, w.particleCount(), 1e3 * perStep);
    return;
  }
  WorldCore& c = coreOf(w);
  ToolEffect* e = c.findEffect<ToolEffect>();
  const auto t2 = Clock::now();
  for (int k = 0; k < 20; ++k) e->onRebuild(c);
  const auto t3 = Clock::now();
  for (int k = 0; k < 100; ++k) e->addForces(c);
  const auto t4 = Clock::now();
  std::size_t contacts = 0;
  for (std::size_t k = 0; k < e->candidates(); ++k) contacts += e->count[k];
  std::printf("%-7s %7zu particles, %5zu triangles: step %.3f ms; tool: cull %.3f ms per rebuild, "
              "contacts %.3f ms per step (%zu candidates, %zu contacts, %.3f us per candidate)\n",
              meshName, w.particleCount(), e->mesh().triangles(), 1e3 * perStep,
              1e3 * seconds(t2, t3) / 20, 1e3 * seconds(t3, t4) / 100, e->candidates(), contacts,
              1e6 * seconds(t3, t4) / 100 / double(std::max<std::size_t>(1, e->candidates())));
  // FCL against the hand-written test, per sphere, on the same candidates
  const ToolMesh& tm = e->mesh();
  auto model = std::make_shared<fcl::BVHModel<fcl::OBBRSSd>>();
  std::vector<fcl::Vector3d> fv(tm.v.begin(), tm.v.end());
  std::vector<fcl::Triangle> ft;
  for (const auto& t : tm.tri) ft.emplace_back(t[0], t[1], t[2]);
  model->beginModel();
  model->addSubModel(fv, ft);
  model->endModel();
  fcl::CollisionObjectd meshObj(model);
  auto sphere = std::make_shared<fcl::Sphered>(kR);
  const Mat3 R = e->rot;
  const Vec3 Xt = e->pose().position;
  const std::size_t nc = std::min<std::size_t>(e->candidates(), 20000);
  std::size_t hitsF = 0;
  const auto t5 = Clock::now();
  for (std::size_t k = 0; k < nc; ++k) {
    const int32_t i = e->slot[k];
    const Vec3 ct = R.transpose() * (Vec3(c.particles.x[i], c.particles.y[i], c.particles.z[i]) - Xt);
    fcl::CollisionObjectd sph(sphere, fcl::Transform3d(Eigen::Translation3d(ct)));
    fcl::CollisionRequestd req(100, true);
    fcl::CollisionResultd res;
    fcl::collide(&meshObj, &sph, req, res);
    hitsF += res.numContacts();
  }
  const auto t6 = Clock::now();
  std::size_t hitsH = 0;
  std::vector<int32_t> near;
  for (std::size_t k = 0; k < nc; ++k) {
    const int32_t i = e->slot[k];
    const Vec3 ct = R.transpose() * (Vec3(c.particles.x[i], c.particles.y[i], c.particles.z[i]) - Xt);
    // the triangles closer than r through the tree, as the tool's kernel finds them
    near.clear();
    e->bvh().within(ct, kR, near);
    std::sort(near.begin(), near.end());
    MeshContact mc[8];
    if (!near.empty())
      hitsH += findMeshContacts(tm, e->solid(), ct, kR, near.data(), int(near.size()), false, mc, 8);
  }
  const auto t7 = Clock::now();
  std::printf("        per sphere: FCL collide (OBBRSS) %.3f us (%zu raw contacts), hand-written "
              "%.3f us (%zu contacts)\n",
              1e6 * seconds(t5, t6) / double(nc), hitsF, 1e6 * seconds(t6, t7) / double(nc), hitsH);
}

}  // namespace

int main(int argc, char** argv) {
  const long n = argc > 1 ? std::atol(argv[1]) : 100000;
  const int steps = argc > 2 ? std::atoi(argv[2]) : 200;
  const std::string dir = std::string(DEM_SOURCE_DIR) + "/meshes/";
  run("bed", "", n, steps, false, 0.0, 0.0);
  // the plate's lower tip 4 mm above the floor: 12 mm of its height in the 16 mm bed
  run("plate", dir + "plate.stl", n, steps, true, 0.03069, 0.004);  // front face 10 um from a lattice plane
  // the bucket's wrap cuts the bed twice, its lip and teeth inside it
  run("bucket", dir + "bucket.stl", n, steps, true, 0.04, 0.035);
  return 0;
}
