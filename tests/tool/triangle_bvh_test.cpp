// The triangle tree (engine/tool/triangle_bvh.hpp) finds exactly what a scan of every triangle
// finds: the triangles within a distance, whether there is one, the nearest (lowest index among
// equals) and its distance, and inside or outside a closed mesh, on a sphere, a tessellated box and a plane.
#include <catch2/catch.hpp>

#include <algorithm>
#include <random>
#include <vector>

#include "scenes/tool_meshes.hpp"
#include "tool/mesh_contact.hpp"
#include "tool/tool_mesh.hpp"

using namespace dem;

namespace {

double dist2(const ToolMesh& m, int32_t t, const Vec3& p) {
  const auto& v = m.tri[t];
  const TrianglePoint q = closestPointOnTriangle(p, m.v[v[0]], m.v[v[1]], m.v[v[2]]);
  return (p - q.q).squaredNorm();
}

void checkAgainstScan(const ToolMesh& m, double size, uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const Vec3 mid = 0.5 * (m.bounds.lo + m.bounds.hi), half = 0.5 * m.bounds.size();
  std::vector<int32_t> got;
  for (int k = 0; k < 400; ++k) {
    const Vec3 p = mid + 1.3 * Vec3(half.x() * u(rng), half.y() * u(rng), half.z() * u(rng));
    const double r = size * (0.05 + 0.5 * (u(rng) + 1.0));
    std::vector<int32_t> want;
    int32_t best = -1;
    double bestD = 1e300;
    for (int32_t t = 0; t < int32_t(m.triangles()); ++t) {
      const double d = dist2(m, t, p);
      if (d < r * r) want.push_back(t);
      if (d < bestD) bestD = d, best = t;
    }
    got.clear();
    m.bvh.within(p, r, got);
    std::sort(got.begin(), got.end());
    CHECK(got == want);
    CHECK((m.bvh.distance2Below(p, r * r) < r * r) == !want.empty());
    CHECK(m.bvh.nearest(p) == best);
    CHECK(m.bvh.distance2Below(p, r * r) == std::min(bestD, r * r));
    std::vector<int32_t> both;
    CHECK(m.bvh.withinAndDistance2(p, r, 2.0 * r, both) == std::min(bestD, 4.0 * r * r));
    std::sort(both.begin(), both.end());
    CHECK(both == want);
    // farther than 1e-3 of the size from the surface, the ray's parity is the winding number's
    if (m.closed && bestD > 1e-6 * size * size) {
      const int ray = m.bvh.insideByRay(p);
      if (ray >= 0) CHECK(ray == (m.windingNumber(p) > 0.5 ? 1 : 0));
    }
  }
}

}  // namespace

TEST_CASE("the triangle tree finds what a scan of every triangle finds", "[tool][bvh]") {
  SECTION("an icosphere of 5,120 triangles") {
    const ToolMeshData d = scenes::icosphereMesh(0.01, 4);
    auto m = buildToolMesh(d.vertices, d.triangles, "sphere");
    REQUIRE(m.ok());
    checkAgainstScan(*m, 0.01, 1);
  }
  SECTION("a box with tessellated faces (many equal distances)") {
    const ToolMeshData d = scenes::boxMesh(Vec3(0, 0, 0), Vec3(0.004, 0.012, 0.032), {4, 12, 32});
    auto m = buildToolMesh(d.vertices, d.triangles, "box");
    REQUIRE(m.ok());
    checkAgainstScan(*m, 0.004, 2);
  }
  SECTION("an open plane") {
    const ToolMeshData d = scenes::planeMesh(-0.02, 0.02, -0.02, 0.02, 16, 16);
    auto m = buildToolMesh(d.vertices, d.triangles, "plane");
    REQUIRE(m.ok());
    checkAgainstScan(*m, 0.005, 3);
  }
}
