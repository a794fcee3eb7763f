// A tool's cost against its tessellation (not a test; issue 39): the same sphere, 25 mm across,
// as an icosphere of 80, 1,280, 20,480, 327,680 and 1,310,720 triangles, dragged at 0.1 m/s
// through one lattice bed of d = 3 mm particles (the small plate-drag scene's size and k_n),
// wholly buried, under gravity. Every mesh gets the same bed (the particles within R + r of the sphere's
// centre are left out, whatever the facets), so only the tessellation changes.
// Per mesh: the whole step (median of interleaved blocks), the tool's contact pass per step
// and its cull per rebuild (each timed on its own, medians), the rebuild rate, and per
// candidate particle the narrow phase three ways on the same particles: through the tree
// (what the tool does), over the per-particle list the cull used to keep (every triangle
// within r + skin), and FCL's collide (OBBRSS) against the same mesh.
// Times are the thread's CPU time; run it on one thread (OMP_NUM_THREADS=1). Prints CSV on
// stdout (bench/tool_tessellation.sh writes it to bench/results/).
//   build/bench/tool_tessellation_bench [repeats=5] [steps=200] [levels=1,3,5,7,8]
#include <fcl/fcl.h>

#include <algorithm>
#include <ctime>
#include <cstdio>
#include <cstdlib>
#include <sstream>
#include <string>
#include <vector>

#include "dem/tool.hpp"
#include "dem/world.hpp"
#include "scenes/materials.hpp"
#include "scenes/tool_meshes.hpp"
#include "scenes/tool_scenes.hpp"
#include "tool/mesh_contact.hpp"
#include "tool/tool_effect.hpp"
#include "world/world_core.hpp"

using namespace dem;
// CPU time of this thread (the benchmark runs on one): another process on a shared core
// then slows the run without adding to what is measured (it still shares the caches)
struct Clock {
  using time_point = double;
  static double now() {
    timespec t;
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
    return double(t.tv_sec) + 1e-9 * double(t.tv_nsec);
  }
};

namespace {

constexpr double kR = 1.5e-3;      // particle radius (d = 3 mm)
constexpr double kSphere = 0.0125;  // tool radius
constexpr double kDt = 1.5e-5;     // 0.16 t_c for k_n = 2e4 N/m, as the small scene
const Vec3 kStart(0.03, 0.0225, 0.03);

double since(Clock::time_point a) { return Clock::now() - a; }

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.empty() ? 0.0 : v[v.size() / 2];
}

// 50 x 15 x 20 lattice sites 2r apart (150 x 45 x 60 mm) in a box, touching, at rest under
// gravity (simple cubic columns), without the sites within R + r of the sphere's start (the
// columns above it settle on it during the warm-up)
void fillBed(World& w) {
  for (int i = 0; i < 50; ++i)
    for (int j = 0; j < 15; ++j)
      for (int k = 0; k < 20; ++k) {
        const Vec3 p(kR + 2 * kR * i, kR + 2 * kR * j, kR + 2 * kR * k);
        if ((p - kStart).norm() >= kSphere + kR) w.addParticle(p, kR, 0);
      }
}

struct Case {
  int level = 0;
  std::size_t triangles = 0;
  double edge = 0.0, buildSeconds = 0.0;
  std::unique_ptr<World> world;
  ToolEffect* tool = nullptr;
  std::shared_ptr<fcl::BVHModel<fcl::OBBRSSd>> fcl;
  std::vector<double> step, pass, cull;
  int64_t steps = 0, rebuilds = 0;
};

// friction, rolling, gravity; a floor and four side walls around the lattice
std::shared_ptr<Model> model() {
  auto m = scenes::toolModel(true, true, true, 2e4);
  m->timeStep.dt = kDt;
  m->effects.walls = true;
  const int steel = scenes::kWallMaterial;
  m->walls = {Wall{"z-", Vec3::Zero(), Vec3::UnitZ(), steel},
              Wall{"x-", Vec3::Zero(), Vec3::UnitX(), steel},
              Wall{"x+", Vec3(100 * kR, 0, 0), -Vec3::UnitX(), steel},
              Wall{"y-", Vec3::Zero(), Vec3::UnitY(), steel},
              Wall{"y+", Vec3(0, 30 * kR, 0), -Vec3::UnitY(), steel}};
  return m;
}

void setUp(Case& c) {
  c.world = std::make_unique<World>(model());
  fillBed(*c.world);
  ToolSpec s = scenes::toolSpecFrom(scenes::icosphereMesh(kSphere, c.level));
  s.position = kStart;
  s.motion.kind = ToolMotionSpec::Kind::Ramp;
  s.motion.velocity = Vec3(0.1, 0, 0);  // the plate drag's speed
  s.motion.accelTime = 0.0;
  const auto t0 = Clock::now();
  if (!addTool(*c.world, s).ok() || !c.world->setTimeStep(kDt).ok()) std::exit(1);
  c.buildSeconds = since(t0);
  WorldCore& core = coreOf(*c.world);
  c.tool = core.findEffect<ToolEffect>();
  const ToolMesh& m = c.tool->mesh();
  c.triangles = m.triangles();
  for (const auto& t : m.tri) c.edge += (m.v[t[1]] - m.v[t[0]]).norm();
  c.edge /= double(c.triangles);
}

// the narrow phase of every candidate, three ways (us per candidate), and the list sizes
struct Narrow {
  double tree = 0, list = 0, fcl = 0, listSize = 0, near = 0;
  std::size_t nearMax = 0;  // the most triangles within r of one candidate (the narrow
                            // phase keeps 96 hits at most: mesh_contact.cpp)
  std::size_t contacts = 0;
};

Narrow narrow(Case& c) {
  WorldCore& w = coreOf(*c.world);
  const ToolEffect& e = *c.tool;
  const ToolMesh& m = e.mesh();
  const std::size_t nc = e.candidates();
  std::vector<Vec3> centre(nc);
  for (std::size_t k = 0; k < nc; ++k) {
    const int32_t i = e.slot[k];
    centre[k] = e.rot.transpose() *
                (Vec3(w.particles.x[i], w.particles.y[i], w.particles.z[i]) - e.pose().position);
  }
  Narrow r;
  std::vector<int32_t> near;
  // through the tree, as the tool does each step
  auto t0 = Clock::now();
  for (std::size_t k = 0; k < nc; ++k) {
    near.clear();
    e.bvh().within(centre[k], kR, near);
    std::sort(near.begin(), near.end());
    MeshContact mc[ToolEffect::kSlots];
    r.near += double(near.size());
    r.nearMax = std::max(r.nearMax, near.size());
    if (!near.empty())
      r.contacts += findMeshContacts(m, e.solid(), centre[k], kR, near.data(), int(near.size()),
                                     false, mc, ToolEffect::kSlots);
  }
  r.tree = 1e6 * since(t0) / double(nc);
  // over the per-candidate list the cull used to keep: every triangle within r + skin
  std::vector<std::vector<int32_t>> lists(nc);
  for (std::size_t k = 0; k < nc; ++k) {
    e.bvh().within(centre[k], kR + w.skin, lists[k]);
    std::sort(lists[k].begin(), lists[k].end());
    r.listSize += double(lists[k].size());
  }
  t0 = Clock::now();
  std::size_t check = 0;
  for (std::size_t k = 0; k < nc; ++k) {
    MeshContact mc[ToolEffect::kSlots];
    check += findMeshContacts(m, e.solid(), centre[k], kR, lists[k].data(), int(lists[k].size()),
                              false, mc, ToolEffect::kSlots);
  }
  r.list = 1e6 * since(t0) / double(nc);
  if (check != r.contacts) std::fprintf(stderr, "level %d: the list found %zu contacts, the tree %zu\n",
                                        c.level, check, r.contacts);
  // FCL's collide, sphere against the mesh, every contact asked for (the triangles it hits)
  fcl::CollisionObjectd mesh(c.fcl);
  auto sphere = std::make_shared<fcl::Sphered>(kR);
  t0 = Clock::now();
  for (std::size_t k = 0; k < nc; ++k) {
    fcl::CollisionObjectd s(sphere, fcl::Transform3d(Eigen::Translation3d(centre[k])));
    fcl::CollisionRequestd req(1000, true);
    fcl::CollisionResultd res;
    fcl::collide(&mesh, &s, req, res);
  }
  r.fcl = 1e6 * since(t0) / double(nc);
  r.listSize /= double(nc);
  r.near /= double(nc);
  return r;
}

std::vector<int> parseLevels(const char* s) {
  std::vector<int> out;
  std::stringstream in(s);
  std::string item;
  while (std::getline(in, item, ',')) out.push_back(std::atoi(item.c_str()));
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  const int repeats = argc > 1 ? std::atoi(argv[1]) : 5;
  const int steps = argc > 2 ? std::atoi(argv[2]) : 200;
  const std::vector<int> levels = parseLevels(argc > 3 ? argv[3] : "1,3,5,7,8");
  std::vector<Case> cases(levels.size());
  for (std::size_t k = 0; k < levels.size(); ++k) {
    cases[k].level = levels[k];
    setUp(cases[k]);
    std::fprintf(stderr, "level %d: %zu triangles, built in %.2f s\n", levels[k],
                 cases[k].triangles, cases[k].buildSeconds);
    // warm up: the columns above settle on the sphere, and it moves 3 mm into the particles
    // it was carved from
    if (!cases[k].world->step(2000).ok()) return 1;
  }
  // whole steps, interleaved so that the machine's load falls on every mesh alike
  for (int r = 0; r < repeats; ++r) {
    for (Case& c : cases) {
      const int64_t b0 = coreOf(*c.world).list.builds;
      const auto t0 = Clock::now();
      if (!c.world->step(steps).ok()) return 1;
      c.step.push_back(since(t0) / steps);
      c.rebuilds += coreOf(*c.world).list.builds - b0;
      c.steps += steps;
    }
  }
  // the tool's contact pass and its cull on their own, interleaved (this ages the contacts'
  // histories by the extra passes: done after the timed steps). The pass is timed half a
  // rebuild interval after a cull, as a run meets it on average: right after one, every
  // candidate short of contact is skipped without a query (tool_effect.cpp)
  for (int r = 0; r < repeats; ++r)
    for (Case& c : cases) {
      WorldCore& w = coreOf(*c.world);
      c.tool->onRebuild(w);
      if (!c.world->step(50).ok()) std::exit(1);
      auto t0 = Clock::now();
      for (int k = 0; k < 20; ++k) c.tool->addForces(w);
      c.pass.push_back(since(t0) / 20);
      t0 = Clock::now();
      for (int k = 0; k < 3; ++k) c.tool->onRebuild(w);
      c.cull.push_back(since(t0) / 3);
    }
  std::printf("level,triangles,edge_mm,particles,candidates,contacts,build_s,tree_mb,step_ms,"
              "tool_ms,cull_ms,rebuilds_per_1000,tool_share,old_list_per_candidate,"
              "near_per_candidate,near_max,tree_us,old_list_us,fcl_us\n");
  for (Case& c : cases) {
    const ToolMesh& m = c.tool->mesh();
    // FCL's tree over the same triangles
    std::vector<fcl::Vector3d> fv(m.v.begin(), m.v.end());
    std::vector<fcl::Triangle> ft;
    for (const auto& t : m.tri) ft.emplace_back(t[0], t[1], t[2]);
    c.fcl = std::make_shared<fcl::BVHModel<fcl::OBBRSSd>>();
    c.fcl->beginModel();
    c.fcl->addSubModel(fv, ft);
    c.fcl->endModel();
    const Narrow n = narrow(c);
    std::size_t contacts = 0;
    for (std::size_t k = 0; k < c.tool->candidates(); ++k) contacts += c.tool->count[k];
    const double step = median(c.step), pass = median(c.pass), cull = median(c.cull);
    const double perStep = double(c.rebuilds) / double(c.steps);
    std::printf("%d,%zu,%.4f,%zu,%zu,%zu,%.3f,%.1f,%.4f,%.4f,%.4f,%.2f,%.4f,%.1f,%.2f,%zu,%.4f,%.4f,%.4f\n",
                c.level, c.triangles, 1e3 * c.edge, c.world->particleCount(), c.tool->candidates(),
                contacts, c.buildSeconds, double(c.tool->bvh().bytes()) / 1048576.0, 1e3 * step,
                1e3 * pass, 1e3 * cull, 1e3 * perStep, (pass + cull * perStep) / step, n.listSize, n.near, n.nearMax, n.tree, n.list, n.fcl);
    std::fflush(stdout);
    c.fcl.reset();
  }
  return 0;
}
