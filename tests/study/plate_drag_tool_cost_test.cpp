// The estimate's tool share and fineness warning (engine/study/plate_drag_tool_cost.cpp):
// timed on the scene's own mesh, and a mesh far finer than the particles is named with the
// triangle size that gives the same forces.
#include <catch2/catch.hpp>

#include <cmath>
#include <memory>
#include <string>

#include "scenes/tool_meshes.hpp"
#include "dem/studies/plate_drag.hpp"
#include "tool/tool_mesh.hpp"

namespace {
const std::string kScene = std::string(DEM_SOURCE_DIR) + "/tests/study/tiny_scene.yaml";

// the tool's estimate for the tiny scene with its plate's mesh replaced (metres)
dem::ToolCostEstimate withMesh(const dem::PlateDragConfig& cfg, const dem::PlateDragEstimate& e,
                               const dem::ToolMeshData& d) {
  auto mesh = dem::buildToolMesh(d.vertices, d.triangles, "<test>");
  REQUIRE(mesh.ok());
  auto m = std::make_shared<dem::Model>(*cfg.scene.model);
  m->toolMeshes[0] = std::make_shared<const dem::ToolMesh>(std::move(*mesh));
  return dem::estimateToolCost(*m, cfg.drag, e.bed, e.dt);
}
}  // namespace

TEST_CASE("the estimate counts the tool, timed on its own mesh") {
  auto cfg = dem::loadPlateDragConfig(kScene);
  REQUIRE(cfg.ok());
  auto e = dem::estimatePlateDrag(*cfg, 1);
  REQUIRE(e.ok());
  REQUIRE(e->tool.calibrated);
  CHECK(e->tool.name == "plate");
  CHECK(e->tool.triangles == 12);
  CHECK(e->tool.blockParticles > 100);
  CHECK(e->tool.secondsPerStep >= 0.0);
  CHECK(e->toolSeconds == Approx(e->tool.secondsPerStep * double(e->dragSteps)));
  // the plate's 12 triangles are coarser than its particles: no warning
  CHECK_FALSE(e->tool.tooFine);
}

TEST_CASE("a mesh far finer than the particles is warned about, with the size that does as well") {
  auto cfg = dem::loadPlateDragConfig(kScene);
  REQUIRE(cfg.ok());
  auto e = dem::estimatePlateDrag(*cfg, 1);  // (the scene's sizes and time step)
  REQUIRE(e.ok());
  const double d = e->bed.dMedian;  // 3 mm
  SECTION("a flat plate in 0.25 mm squares: flat, so any size keeps its forces") {
    const auto t = withMesh(*cfg, *e, dem::scenes::boxMesh(dem::Vec3(-0.0025, -0.0075, 0),
                                                         dem::Vec3(0.0025, 0.0075, 0.04), {20, 60, 160}));
    CHECK(t.triangles == 56000);
    CHECK(t.perFootprint > 4.0);
    CHECK(std::isinf(t.curvatureRadius));
    CHECK(t.tooFine);
  }
  SECTION("a sphere of 12.5 mm: 327,680 triangles are far finer than needed, 1,280 are not") {
    const auto fine = withMesh(*cfg, *e, dem::scenes::icosphereMesh(0.0125, 7));
    CHECK(fine.curvatureRadius == Approx(0.0125).epsilon(0.05));
    // facets that sag 1e-3 d from the sphere: h = sqrt(8 R 1e-3 d)
    CHECK(fine.sameForcesEdge == Approx(std::sqrt(8.0 * 0.0125 * 1e-3 * d)).epsilon(0.05));
    CHECK(fine.tooFine);
    CHECK(fine.sameForcesTriangles < 0.1 * double(fine.triangles));
    CHECK(fine.calibrated);
    const auto coarse = withMesh(*cfg, *e, dem::scenes::icosphereMesh(0.0125, 3));
    CHECK_FALSE(coarse.tooFine);
  }
}
