// The `tools:` list of a scene file (engine/io/tool_config.cpp), then addModelTools.
#include <catch2/catch.hpp>

#include "dem/model.hpp"
#include "dem/tool.hpp"
#include "dem/world.hpp"
#include "io/tool_config.hpp"
#include "scenes/tool_scenes.hpp"
#include "tool/tool_effect.hpp"
#include "tool/tool_mesh.hpp"

using namespace dem;

namespace {

Status parse(const std::string& yaml, Model& m) {
  return parseTools(YAML::Load(yaml), "scene.yaml", std::filesystem::path(DEM_SOURCE_DIR), m);
}

}  // namespace

TEST_CASE("a tools: list becomes ToolSpecs, and the World gets the tools", "[tool][config]") {
  auto m = scenes::toolModel(true, true, true);
  const Status s = parse(R"(
- name: plate
  mesh: meshes/plate.stl
  scale: 0.001
  material: steel
  position_mm: [-100, 0, 60]
  orientation: {axis: [0, 0, 1], angle_deg: 90}
  motion: {kind: ramp, velocity: [0.1, 0, 0], accel_time: 0.1}
  report: {point_mm: [0, 0, 0], rate: 200}
- name: bucket
  mesh: meshes/bucket.stl
  scale: 0.001
  material: steel
  sides: shell
  motion:
    kind: waypoints
    waypoints:
      - {time: 0, position: [0, 0, 0.1]}
      - {time: 0.5, position: [0.05, 0, 0.05], orientation: [0.9238795, 0, 0.3826834, 0]}
)", *m);
  REQUIRE(s.ok());
  REQUIRE(m->tools.size() == 2);
  const ToolSpec& p = m->tools[0];
  CHECK(p.position.x() == Approx(-0.1));
  CHECK(p.scale == 0.001);
  CHECK(p.material == 1);
  CHECK(p.motion.kind == ToolMotionSpec::Kind::Ramp);
  CHECK(p.motion.accelTime == 0.1);
  CHECK(std::abs(p.orientation.toRotationMatrix()(1, 0) - 1.0) < 1e-12);
  CHECK(m->tools[1].sides == ToolSpec::Sides::Shell);
  CHECK(m->tools[1].motion.waypoints.size() == 2);
  World w(m);
  REQUIRE(addModelTools(w).ok());
  CHECK(toolCount(w) == 2);
  CHECK(findTool(w, "bucket").index == 1);
  CHECK(toolMeshReport(w, findTool(w, "plate")).find("closed") != std::string::npos);
}

TEST_CASE("tools: errors name the file, line and key", "[tool][config]") {
  auto m = scenes::toolModel(false, false, false);
  SECTION("a particle material") {
    const Status s = parse("- {mesh: meshes/plate.stl, material: glass}\n", *m);
    REQUIRE_FALSE(s.ok());
    CHECK(s.error().message.find("scene.yaml:1") != std::string::npos);
    CHECK(s.error().message.find("material") != std::string::npos);
  }
  SECTION("an unknown key") {
    const Status s = parse("- mesh: meshes/plate.stl\n  material: steel\n  velocity: 3\n", *m);
    REQUIRE_FALSE(s.ok());
    CHECK(s.error().message.find("scene.yaml:3") != std::string::npos);
    CHECK(s.error().message.find("velocity") != std::string::npos);
  }
  SECTION("a bad motion kind") {
    const Status s = parse("- {mesh: meshes/plate.stl, material: steel, motion: {kind: fly}}\n", *m);
    REQUIRE_FALSE(s.ok());
    CHECK(s.error().message.find("fixed, ramp, waypoints, host") != std::string::npos);
  }
  SECTION("a missing mesh file is reported when the tool is added") {
    REQUIRE(parse("- {mesh: meshes/none.stl, material: steel}\n", *m).ok());
    World w(m);
    const Status s = addModelTools(w);
    REQUIRE_FALSE(s.ok());
    CHECK(s.error().message.find("none.stl") != std::string::npos);
  }
}

// loadModel reads, welds and indexes each tool's mesh once: every World made from the model
// holds that mesh, not a copy read again (a tool-shape study makes many Worlds of one model).
TEST_CASE("a loaded scene builds each tool's mesh once, shared by every World made from it",
          "[tool][config]") {
  auto m = loadModel(std::string(DEM_SOURCE_DIR) + "/configs/plate_drag_small.yaml");
  REQUIRE(m.ok());
  const Model& model = **m;
  REQUIRE(model.tools.size() == 1);
  REQUIRE(model.toolMeshes.size() == 1);
  REQUIRE(model.toolMeshes[0] != nullptr);
  CHECK(model.toolMeshes[0]->triangles() == 12);  // the plate: a box
  World a(*m), b(*m);
  REQUIRE(addModelTools(a).ok());
  REQUIRE(addModelTools(b).ok());
  CHECK(&toolEffect(a, ToolId{0})->mesh() == model.toolMeshes[0].get());
  CHECK(&toolEffect(b, ToolId{0})->mesh() == model.toolMeshes[0].get());
}

TEST_CASE("a scene whose tool names a missing mesh does not load, and says which file",
          "[tool][config]") {
  const std::string yaml = R"(
materials:
  - {name: glass, density: 2500}
  - {name: steel}
interactions:
  - {pair: [glass, glass], kn: 1.0e4, kt: 2.5e3, e: 0.5, mu_s: 0.3, mu_r: 0.0}
  - {pair: [glass, steel], kn: 1.0e4, kt: 2.5e3, e: 0.5, mu_s: 0.3, mu_r: 0.0}
effects: [gravity, tools]
tools:
  - {mesh: meshes/none.stl, material: steel}
time_step: {dt: 1.0e-6}
)";
  auto m = loadModelFromString(yaml, "missing_mesh.yaml");
  REQUIRE_FALSE(m.ok());
  INFO(m.error().message);
  CHECK(m.error().message.find("missing_mesh.yaml: tools: ") != std::string::npos);
  CHECK(m.error().message.find("none.stl") != std::string::npos);
}
