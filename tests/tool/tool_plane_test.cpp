// A mesh plane is the analytic plane: spheres bouncing (impacts on a face, an edge, a vertex,
// and oblique with spin) and rolling across many triangles feel, every step, the same force
// and torque on (a) a wall plane, (b) a 2-triangle mesh, (c) a 2,000-triangle mesh, to 1e-9
// relative; the tool's force is minus the particles' sum.
#include <catch2/catch.hpp>

#include <cmath>

#include "dem/tool.hpp"
#include "dem/world.hpp"
#include "scenes/tool_meshes.hpp"
#include "scenes/tool_scenes.hpp"

using namespace dem;

namespace {

constexpr double kR = 2e-3;
constexpr double kL = 0.04;  // the meshes span [-kL, kL]^2

struct Start {
  Vec3 x, v, w;
};

// x positions on the 2,000-triangle mesh's grid lines: i of 25 columns, j of 40 rows
double gridX(int i) { return -kL + (2 * kL) * i / 25; }
double gridY(int j) { return -kL + (2 * kL) * j / 40; }

std::vector<Start> starts() {
  const double drop = kR + 3e-4;
  const double rest = kR - scenes::glassSphereMass(kR) * 9.81 / 1e5;
  return {
      {{gridX(3) + 0.3e-3, gridY(5) + 0.7e-3, drop}, {0, 0, -0.3}, {0, 0, 0}},  // a face
      {{gridX(8), gridY(12) + 0.4e-3, drop}, {0, 0, -0.3}, {0, 0, 0}},           // an edge
      {{gridX(14), gridY(30), drop}, {0, 0, -0.3}, {0, 0, 0}},                   // a vertex
      {{gridX(20) + 1e-4, gridY(20), drop}, {0.2, -0.1, -0.4}, {30, -20, 50}},   // oblique, spinning
      {{gridX(4), gridY(24), rest}, {1.0, 0.37, 0}, {0, 0, 0}},                  // sliding, then rolling
      {{gridX(18), gridY(8), rest}, {-0.6, 0.9, 0}, {0, 0, 10}},
  };
}

enum class Floor { Wall, TwoTriangles, Fine };

struct History {
  std::vector<std::vector<double>> f;  // per step: 6 values per particle, by id
  std::vector<Vec3> toolForce;
};

History run(Floor kind, int steps) {
  auto m = scenes::toolModel(true, true, true);
  if (kind == Floor::Wall) {
    m->effects.walls = true;
    Wall w;
    w.name = "floor";
    w.material = 1;
    m->walls.push_back(w);
  }
  World world(m);
  for (const Start& s : starts()) {
    world.addParticle(s.x, kR, 0, s.v);
  }
  // initial spins
  {
    ParticleState& p = world.editParticles();
    const std::vector<Start> all = starts();
    for (std::size_t k = 0; k < p.size(); ++k) {
      const Start& s = all[p.id[k]];
      p.wx[k] = s.w.x();
      p.wy[k] = s.w.y();
      p.wz[k] = s.w.z();
    }
  }
  ToolId tool;
  if (kind != Floor::Wall) {
    ToolSpec spec = scenes::toolSpecFrom(kind == Floor::TwoTriangles
                                             ? scenes::planeMesh(-kL, kL, -kL, kL, 1, 1)
                                             : scenes::planeMesh(-kL, kL, -kL, kL, 25, 40));
    Result<ToolId> t = addTool(world, spec);
    REQUIRE(t.ok());
    tool = *t;
    REQUIRE(toolTriangleCount(world, tool) == (kind == Floor::TwoTriangles ? 2u : 2000u));
  }
  REQUIRE(world.setTimeStep(2e-6).ok());
  History h;
  const ParticleState& p = world.particles();
  for (int s = 0; s < steps; ++s) {
    REQUIRE(world.step(1).ok());
    std::vector<double> row(6 * p.size());
    for (std::size_t k = 0; k < p.size(); ++k) {
      const std::size_t b = 6 * std::size_t(p.id[k]);
      row[b] = p.fx[k], row[b + 1] = p.fy[k], row[b + 2] = p.fz[k];
      row[b + 3] = p.tx[k], row[b + 4] = p.ty[k], row[b + 5] = p.tz[k];
    }
    h.f.push_back(row);
    if (tool.valid()) h.toolForce.push_back(toolWrench(world, tool).world.force);
  }
  return h;
}

}  // namespace

TEST_CASE("a mesh plane gives the analytic plane's forces, every step", "[tool][plane]") {
  const int steps = 6000;  // 12 ms: every drop bounces, the rollers cross several triangles
  const History wall = run(Floor::Wall, steps);
  const History two = run(Floor::TwoTriangles, steps);
  const History fine = run(Floor::Fine, steps);
  const double mg = scenes::glassSphereMass(kR) * 9.81;
  double fmax = 0.0, errTwo = 0.0, errFine = 0.0, errTool = 0.0;
  int touching = 0;
  for (int s = 0; s < steps; ++s) {
    Vec3 sum = Vec3::Zero();
    for (std::size_t q = 0; q < wall.f[s].size(); ++q) {
      fmax = std::max(fmax, std::fabs(wall.f[s][q]));
      errTwo = std::max(errTwo, std::fabs(two.f[s][q] - wall.f[s][q]));
      errFine = std::max(errFine, std::fabs(fine.f[s][q] - wall.f[s][q]));
      touching += q % 6 == 2 && wall.f[s][q] != 0.0;
    }
    for (std::size_t b = 0; b < wall.f[s].size(); b += 6) sum += Vec3(fine.f[s][b], fine.f[s][b + 1], fine.f[s][b + 2]);
    errTool = std::max(errTool, (fine.toolForce[s] + sum).norm());
  }
  INFO("max |F| " << fmax << " N; errors: 2 triangles " << errTwo << ", 2000 triangles " << errFine
                  << ", tool sum " << errTool);
  CHECK(fmax > 10 * mg);              // real impacts happened
  CHECK(touching > steps);            // and rolling contact all along
  CHECK(errTwo <= 1e-9 * fmax);
  CHECK(errFine <= 1e-9 * fmax);
  CHECK(errTool <= 1e-12 * fmax);
}
