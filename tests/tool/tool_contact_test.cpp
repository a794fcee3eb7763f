// Sphere-mesh contact geometry: one contact per feature neighbourhood (mesh_contact.hpp).
#include <catch2/catch.hpp>

#include <random>

#include "scenes/tool_meshes.hpp"
#include "tool/mesh_contact.hpp"
#include "tool/tool_mesh.hpp"

using namespace dem;

namespace {

ToolMesh build(const ToolMeshData& d) {
  Result<ToolMesh> m = buildToolMesh(d.vertices, d.triangles, "test");
  REQUIRE(m.ok());
  return std::move(*m);
}

std::vector<int32_t> all(const ToolMesh& m) {
  std::vector<int32_t> t(m.triangles());
  for (std::size_t k = 0; k < t.size(); ++k) t[k] = int32_t(k);
  return t;
}

int contacts(const ToolMesh& m, bool solid, const Vec3& c, double r, MeshContact* out) {
  const auto t = all(m);
  return findMeshContacts(m, solid, c, r, t.data(), int(t.size()), false, out, 8);
}

}  // namespace

TEST_CASE("a convex box: edge and vertex give one contact along the closest-point direction",
          "[tool][contact]") {
  const ToolMesh box = build(scenes::boxMesh(Vec3(0, 0, 0), Vec3(1, 1, 1)));
  MeshContact c[8];
  SECTION("edge") {
    const Vec3 p(1.15, 0.5, 1.15);
    REQUIRE(contacts(box, true, p, 0.3, c) == 1);
    CHECK(c[0].feature == Feature::Edge);
    CHECK((c[0].u - Vec3(1, 0, 1).normalized()).norm() < 1e-12);
    CHECK(c[0].sd == Approx(0.15 * std::sqrt(2.0)));
  }
  SECTION("vertex") {
    const Vec3 p(1.1, 1.1, 1.1);
    REQUIRE(contacts(box, true, p, 0.3, c) == 1);
    CHECK(c[0].feature == Feature::Vertex);
    CHECK((c[0].u - Vec3(1, 1, 1).normalized()).norm() < 1e-12);
  }
  SECTION("face near an edge: the face alone") {
    const Vec3 p(0.95, 0.5, 1.2);
    REQUIRE(contacts(box, true, p, 0.3, c) == 1);
    CHECK(c[0].feature == Feature::Face);
    CHECK((c[0].u - Vec3(0, 0, 1)).norm() < 1e-15);
    CHECK(c[0].sd == Approx(0.2));
  }
  SECTION("on a face diagonal: one contact") {
    const Vec3 p(0.3, 0.3, 1.1);  // the top face's diagonal through (0,0) and (1,1)
    REQUIRE(contacts(box, true, p, 0.3, c) == 1);
    CHECK((c[0].u - Vec3(0, 0, 1)).norm() < 1e-12);
  }
  SECTION("thousands of random spheres near the box: one contact, analytic normal and depth") {
    std::mt19937_64 rng(7);
    std::uniform_real_distribution<double> u(-0.3, 1.3);
    int tested = 0;
    for (int k = 0; k < 20000; ++k) {
      const Vec3 p(u(rng), u(rng), u(rng));
      const Vec3 q = p.cwiseMax(Vec3::Zero()).cwiseMin(Vec3::Ones());
      const double d = (p - q).norm();
      if (d == 0.0 || d >= 0.3) continue;  // inside, or out of reach
      ++tested;
      REQUIRE(contacts(box, true, p, 0.3, c) == 1);
      CHECK((c[0].q - q).norm() < 1e-12);
      CHECK((c[0].u - (p - q) / d).norm() < 1e-9);
      CHECK(c[0].sd == Approx(d).margin(1e-12));
    }
    CHECK(tested > 5000);
  }
}

TEST_CASE("a concave 90-degree corner gives two contacts, one per face", "[tool][contact]") {
  const ToolMesh corner = build(scenes::cornerMesh(1.0));
  MeshContact c[8];
  REQUIRE(contacts(corner, false, Vec3(0.1, 0.2, 0.15), 0.2, c) == 2);
  std::sort(c, c + 2, [](const MeshContact& a, const MeshContact& b) { return a.sd < b.sd; });
  CHECK((c[0].u - Vec3(1, 0, 0)).norm() < 1e-15);
  CHECK(c[0].sd == Approx(0.1));
  CHECK((c[1].u - Vec3(0, 0, 1)).norm() < 1e-15);
  CHECK(c[1].sd == Approx(0.15));
  // touching the floor only
  REQUIRE(contacts(corner, false, Vec3(0.5, 0.2, 0.15), 0.2, c) == 1);
}

TEST_CASE("a tessellated plane gives the one contact of the plane, on faces, edges, vertices",
          "[tool][contact]") {
  const ToolMesh plane = build(scenes::planeMesh(-1, 1, -1, 1, 10, 10));
  MeshContact c[8];
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(-0.8, 0.8);
  for (int k = 0; k < 3000; ++k) {
    Vec3 p(u(rng), u(rng), 0.05);
    if (k % 3 == 1) p.x() = std::round(p.x() * 5) / 5;  // on a grid line (an edge)
    if (k % 3 == 2) p.x() = std::round(p.x() * 5) / 5, p.y() = std::round(p.y() * 5) / 5;  // vertex
    if (k % 5 == 0) p.y() = p.x();  // on a diagonal
    REQUIRE(contacts(plane, false, p, 0.1, c) == 1);
    CHECK(std::fabs(c[0].u.z() - 1.0) < 1e-15);
    CHECK(c[0].sd == Approx(0.05).epsilon(1e-14));
  }
}

TEST_CASE("solids: a back face seen through a thin wall is ignored; inside pushes out",
          "[tool][contact]") {
  // a plate 0.1 thick, sphere radius 0.3 above it: the bottom face is within reach
  const ToolMesh plate = build(scenes::boxMesh(Vec3(-1, -1, 0), Vec3(1, 1, 0.1)));
  MeshContact c[8];
  REQUIRE(contacts(plate, true, Vec3(0, 0, 0.25), 0.3, c) == 1);
  CHECK((c[0].u - Vec3(0, 0, 1)).norm() < 1e-15);
  // centre inside, nearer the top: both faces push, the top one harder
  const int n = contacts(plate, true, Vec3(0, 0, 0.07), 0.3, c);
  REQUIRE(n == 2);
  // wholly inside a big box: the deep path pushes out through the nearest face
  const ToolMesh big = build(scenes::boxMesh(Vec3(0, 0, 0), Vec3(4, 4, 4)));
  const auto t = all(big);
  REQUIRE(findMeshContacts(big, true, Vec3(2, 2, 3.2), 0.3, t.data(), int(t.size()), true, c, 8) == 1);
  CHECK((c[0].u - Vec3(0, 0, 1)).norm() < 1e-15);
  CHECK(c[0].sd == Approx(-0.8));
  CHECK(big.windingNumber(Vec3(2, 2, 3.2)) == Approx(1.0));
  CHECK(big.windingNumber(Vec3(5, 2, 3.2)) == Approx(0.0).margin(1e-12));
}
