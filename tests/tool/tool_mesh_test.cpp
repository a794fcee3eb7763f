// Mesh loading through assimp, welding, repair, adjacency and the loading errors.
#include <catch2/catch.hpp>

#include <fstream>

#include "io/mesh/mesh_loader.hpp"
#include "scenes/tool_meshes.hpp"
#include "tool/mesh_files.hpp"
#include "tool/tool_mesh.hpp"

using namespace dem;

TEST_CASE("a box in STL (ascii, binary), OBJ and PLY welds to 8 vertices, closed", "[tool][mesh]") {
  const std::string dir = test::scratchDir("mesh");
  const ToolMeshData box = scenes::boxMesh(Vec3(0, 0, 0), Vec3(40, 5, 140));
  const std::vector<std::pair<std::string, void (*)(const std::string&, const ToolMeshData&)>> fmts = {
      {"box_ascii.stl", test::writeAsciiStl},
      {"box_binary.stl", test::writeBinaryStl},
      {"box.obj", test::writeObj},
      {"box.ply", test::writePly}};
  for (const auto& [name, write] : fmts) {
    const std::string path = dir + "/" + name;
    write(path, box);
    Result<ToolMesh> m = loadToolMesh(path, 1e-3);
    INFO(name << ": " << (m ? m->report.text() : m.error().message));
    REQUIRE(m.ok());
    CHECK(m->v.size() == 8);
    CHECK(m->triangles() == 12);
    CHECK(m->closed);
    CHECK(m->edgeVert.size() == 18);
    CHECK(m->report.convexEdges == 12);  // the box's 12 edges; the 6 face diagonals are flat
    CHECK(m->report.flatEdges == 6);
    CHECK(m->bounds.hi.z() == Approx(0.140));
    // outward: every normal points away from the centre
    const Vec3 mid = 0.5 * (m->bounds.lo + m->bounds.hi);
    for (std::size_t t = 0; t < m->triangles(); ++t)
      CHECK(m->normal[t].dot(m->v[m->tri[t][0]] - mid) > 0.0);
  }
}

TEST_CASE("repairs: degenerate and duplicate triangles dropped, winding fixed and turned outward",
          "[tool][mesh]") {
  ToolMeshData d = scenes::boxMesh(Vec3(0, 0, 0), Vec3(1, 1, 1));
  // flip two triangles, wind the whole box inward first, add a duplicate and a degenerate
  for (auto& t : d.triangles) std::swap(t[1], t[2]);
  std::swap(d.triangles[3][1], d.triangles[3][2]);
  std::swap(d.triangles[7][1], d.triangles[7][2]);
  d.triangles.push_back(d.triangles[0]);
  d.triangles.push_back({0, 1, 1});
  d.vertices.push_back(Vec3(0.5, 0, 0));
  d.triangles.push_back({0, 1, 8});  // collinear: zero area
  Result<ToolMesh> m = buildToolMesh(d.vertices, d.triangles, "repair");
  REQUIRE(m.ok());
  INFO(m->report.text());
  CHECK(m->report.duplicate == 1);
  CHECK(m->report.degenerate == 2);
  CHECK(m->report.flipped == 2);
  CHECK(m->report.turnedOutward);
  CHECK(m->closed);
  CHECK(m->triangles() == 12);
  for (std::size_t t = 0; t < m->triangles(); ++t)
    CHECK(m->normal[t].dot(m->v[m->tri[t][0]] - Vec3(0.5, 0.5, 0.5)) > 0.0);
  CHECK(m->report.text().find("inconsistent winding") != std::string::npos);
}

TEST_CASE("an open sheet reports its boundary; a corner's edge is concave", "[tool][mesh]") {
  Result<ToolMesh> m =
      buildToolMesh(scenes::cornerMesh(1.0).vertices, scenes::cornerMesh(1.0).triangles, "corner");
  REQUIRE(m.ok());
  CHECK_FALSE(m->closed);
  CHECK(m->report.boundaryEdges == 6);
  CHECK(m->report.concaveEdges == 1);
  CHECK(m->report.flatEdges == 2);
  // a T-junction (three sheets on one edge) is non-manifold
  ToolMeshData t = scenes::cornerMesh(1.0);
  t.vertices.push_back({-1, 0, 0});
  t.triangles.push_back({0, 3, 6});
  Result<ToolMesh> n = buildToolMesh(t.vertices, t.triangles, "tee");
  REQUIRE(n.ok());
  CHECK(n->report.nonManifoldEdges == 1);
  CHECK_FALSE(n->closed);
}

TEST_CASE("loading errors name the file", "[tool][mesh]") {
  const std::string dir = test::scratchDir("errors");
  SECTION("missing file") {
    Result<ToolMesh> m = loadToolMesh(dir + "/nope.stl", 1.0);
    REQUIRE_FALSE(m.ok());
    CHECK(m.error().message.find("nope.stl") != std::string::npos);
    CHECK(m.error().message.find("cannot open") != std::string::npos);
  }
  SECTION("unsupported format") {
    const std::string p = dir + "/mesh.xyz123";
    std::ofstream(p) << "this is not a mesh\n";
    Result<ToolMesh> m = loadToolMesh(p, 1.0);
    REQUIRE_FALSE(m.ok());
    CHECK(m.error().message.find("mesh.xyz123") != std::string::npos);
    CHECK(m.error().message.find("cannot read") != std::string::npos);
  }
  SECTION("empty mesh") {
    const std::string p = dir + "/empty.obj";
    std::ofstream(p) << "# nothing\nv 0 0 0\nv 1 0 0\n";
    Result<ToolMesh> m = loadToolMesh(p, 1.0);
    REQUIRE_FALSE(m.ok());
    CHECK(m.error().message.find("empty.obj") != std::string::npos);
  }
  SECTION("degenerate-only mesh") {
    const std::string p = dir + "/flat.obj";
    std::ofstream(p) << "v 0 0 0\nv 1 0 0\nv 2 0 0\nv 3 0 0\nf 1 2 3\nf 2 3 4\n";
    Result<ToolMesh> m = loadToolMesh(p, 1.0);
    REQUIRE_FALSE(m.ok());
    CHECK(m.error().message.find("flat.obj") != std::string::npos);
    CHECK(m.error().message.find("degenerate") != std::string::npos);
  }
  SECTION("the shipped meshes load") {
    for (const char* f : {"plate.stl", "blade.stl", "bucket.stl"}) {
      Result<ToolMesh> m = loadToolMesh(std::string(DEM_SOURCE_DIR) + "/meshes/" + f, 1e-3);
      INFO(f << ": " << (m ? m->report.text() : m.error().message));
      REQUIRE(m.ok());
      CHECK(m->report.orientable);
      CHECK(m->report.nonManifoldEdges == 0);
    }
  }
}
