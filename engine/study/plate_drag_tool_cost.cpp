// The tool's share of a plate drag's cost before it runs (the --estimate option): its contact
// pass, its culls and the neighbour rebuilds its motion forces, timed on the scene's own mesh
// in a short block; and whether the mesh is finer than the particles can tell (issue 39).
#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <numbers>
#include <vector>

#include "dem/tool.hpp"
#include "dem/world.hpp"
#include "dem/studies/plate_drag.hpp"
#include "tool/tool_mesh.hpp"

namespace dem {

namespace {

using Clock = std::chrono::steady_clock;

double since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

// The surface's curvature radius, m: the median over the smoothly curved edges (faces
// 1e-6 to 0.5 rad apart) of the distance between the two faces' centroids over their angle;
// infinite when fewer than a tenth of the edges are such (a piecewise flat mesh, whose sharp
// edges any tessellation keeps exactly).
double curvatureRadius(const ToolMesh& m) {
  std::vector<double> radii;
  for (std::size_t e = 0; e < m.edgeVert.size(); ++e) {
    if (m.edgeTriStart[e + 1] - m.edgeTriStart[e] != 2) continue;
    const int32_t a = m.edgeTris[m.edgeTriStart[e]], b = m.edgeTris[m.edgeTriStart[e] + 1];
    const double angle = std::acos(std::clamp(m.normal[a].dot(m.normal[b]), -1.0, 1.0));
    if (!(angle > 1e-6 && angle < 0.5)) continue;
    auto centroid = [&](int32_t t) {
      return (m.v[m.tri[t][0]] + m.v[m.tri[t][1]] + m.v[m.tri[t][2]]) / 3.0;
    };
    radii.push_back((centroid(a) - centroid(b)).norm() / angle);
  }
  if (radii.size() * 10 < m.edgeVert.size()) return std::numeric_limits<double>::infinity();
  std::nth_element(radii.begin(), radii.begin() + radii.size() / 2, radii.end());
  return radii[radii.size() / 2];
}

}  // namespace

ToolCostEstimate estimateToolCost(const Model& scene, const PlateDragSpec& drag,
                                  const BedSizes& bed, double dt) {
  ToolCostEstimate e;
  std::size_t index = 0;
  while (index < scene.tools.size() && scene.tools[index].name != drag.tool) ++index;
  if (index >= scene.tools.size() || index >= scene.toolMeshes.size() || !scene.toolMeshes[index])
    return e;
  const ToolMesh& mesh = *scene.toolMeshes[index];
  ToolSpec spec = scene.tools[index];
  e.name = spec.name;
  e.triangles = mesh.triangles();
  double area = 0.0;
  for (std::size_t t = 0; t < mesh.triangles(); ++t) {
    const auto& v = mesh.tri[t];
    e.meanEdge += (mesh.v[v[1]] - mesh.v[v[0]]).norm();
    area += 0.5 * (mesh.v[v[1]] - mesh.v[v[0]]).cross(mesh.v[v[2]] - mesh.v[v[0]]).norm();
  }
  e.meanEdge /= double(std::max<std::size_t>(1, mesh.triangles()));
  // fineness: triangles per particle footprint (pi r^2 of the median particle), and the
  // triangle size whose facets sag h^2 / (8 R) under 1e-3 d from the curved surface: finer
  // than that the bed, whose own surface is rough on the scale of d, feels no difference
  const double d = bed.dMedian, r = 0.5 * d;
  e.perFootprint = std::numbers::pi * r * r / (area / double(std::max<std::size_t>(1, e.triangles)));
  e.curvatureRadius = curvatureRadius(mesh);
  e.sameForcesEdge = std::sqrt(8.0 * e.curvatureRadius * 1e-3 * d);  // (infinite when flat)
  e.tooFine = e.perFootprint > 4.0 && e.meanEdge < 0.5 * e.sameForcesEdge;
  e.sameForcesTriangles =
      std::isfinite(e.sameForcesEdge)
          ? std::max(1.0, double(e.triangles) * std::pow(e.meanEdge / e.sameForcesEdge, 2.0))
          : 0.0;
  // the block: a lattice of median particles one diameter apart (touching, without force),
  // around the submerged part of the tool at its scene orientation, without the particles it
  // overlaps or holds; at most kMax particles (a narrower slice of a wide tool, scaled up)
  const Mat3 R = spec.orientation.normalized().toRotationMatrix();
  Vec3 lo = Vec3::Constant(1e300), hi = Vec3::Constant(-1e300);
  for (const Vec3& v : mesh.v) {
    lo = lo.cwiseMin(R * v);
    hi = hi.cwiseMax(R * v);
  }
  lo -= Vec3(2 * d, 2 * d, 2 * d);
  hi = Vec3(hi.x() + 2 * d, hi.y() + 2 * d, lo.z() + 2 * d + drag.depth);
  constexpr double kMax = 40000;
  const Vec3 size = hi - lo;
  const double full = size.x() * size.y() * size.z() / (d * d * d);
  double width = size.y();
  if (full > kMax) width = std::max(4 * d, size.y() * kMax / full);
  e.widthScale = size.y() / width;
  const double y0 = 0.5 * (lo.y() + hi.y()) - 0.5 * width;
  auto m = std::make_shared<Model>(scene);
  m->effects.gravity = false;
  m->gravity = Vec3::Zero();
  m->walls.clear();
  m->effects.walls = false;
  m->tools.clear();
  m->toolMeshes.clear();
  World with(m), without(m);
  const ToolMesh& tm = mesh;
  for (double z = lo.z() + r; z < hi.z(); z += d)
    for (double y = y0 + r; y < y0 + width; y += d)
      for (double x = lo.x() + r; x < hi.x(); x += d) {
        const Vec3 c = R.transpose() * Vec3(x, y, z);  // tool frame (origin at the tool's)
        if (tm.bvh.distance2Below(c, r * r) < r * r) continue;
        if (tm.closed && tm.bounds.contains(c)) {
          const int ray = tm.bvh.insideByRay(c);
          if (ray == 1 || (ray < 0 && tm.windingNumber(c) >= 0.5)) continue;
        }
        with.addParticle(Vec3(x, y, z), r, bed.material);
        without.addParticle(Vec3(x, y, z), r, bed.material);
      }
  e.blockParticles = int64_t(with.particleCount());
  spec.position = Vec3::Zero();
  spec.motion = ToolMotionSpec{};
  spec.motion.kind = ToolMotionSpec::Kind::Ramp;
  spec.motion.velocity = Vec3(drag.speed, 0, 0);
  spec.motion.accelTime = 0.0;
  spec.report = ToolReportSpec{};  // (no file)
  if (!addTool(with, spec, scene.toolMeshes[index]).ok()) return e;
  if (!with.setTimeStep(dt).ok() || !without.setTimeStep(dt).ok()) return e;
  if (!with.step(20).ok() || !without.step(20).ok()) return e;
  // interleaved blocks, their means: the tool's see the rebuilds its motion forces (one per
  // skin/2 of travel) in proportion
  const int steps = 200;
  double tWith = 0.0, tWithout = 0.0;
  for (int k = 0; k < 3; ++k) {
    auto t0 = Clock::now();
    if (!with.step(steps).ok()) return e;
    tWith += since(t0) / (3.0 * steps);
    t0 = Clock::now();
    if (!without.step(steps).ok()) return e;
    tWithout += since(t0) / (3.0 * steps);
  }
  e.secondsPerStep = std::max(0.0, tWith - tWithout) * e.widthScale;
  e.calibrated = true;
  return e;
}

}  // namespace dem
