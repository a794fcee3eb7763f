// The drag does not depend on the tessellation where the geometry is the same (issue 39): the
// plate as 12 triangles and as 14,000 (each face cut into 0.5 mm squares) pushed through one
// bed. A contact is one per feature neighbourhood (mesh_contact.hpp), so both meshes give each
// particle the same contacts; what may differ is round-off only, and only at the plate's
// edges: a face contact has the face's normal and plane, exactly the same on both meshes (the
// faces are axis-aligned and share their plane coordinates), while an edge contact's
// direction runs from a closest point computed on a different segment of the same edge.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <vector>

#include "dem/tool.hpp"
#include "dem/world.hpp"
#include "scenes/bead_box.hpp"
#include "scenes/tool_meshes.hpp"
#include "scenes/tool_scenes.hpp"

using namespace dem;

namespace {

constexpr double kR = 1e-3;

// the plate of the small scene: 5 (x) x 15 (y) x 40 (z) mm, its lower edge's centre at the origin
const Vec3 kLo(-0.0025, -0.0075, 0.0), kHi(0.0025, 0.0075, 0.04);

struct Run {
  std::vector<Wrench> wrench;  // per step
  std::vector<int> faceOnly;   // per step: 1 when every contact was a face contact
  std::size_t triangles = 0;
  int contacts = 0;            // the most in one step
};

// particles of radius 1 mm (+-5%) on a jittered lattice 2.1 mm apart (touching nothing at
// first), no gravity; the plate, upright at the origin, moves along x at 1 m/s into them
Run drag(const ToolMeshData& plate, int nx, int ny, int nz, const Vec3& lo, int steps) {
  World w(scenes::toolModel(true, true, false));
  scenes::latticeBed(w, nx, ny, nz, kR, 2.1e-3, lo, 4e-5, 0.0, 5);
  ToolSpec s = scenes::toolSpecFrom(plate);
  s.motion.kind = ToolMotionSpec::Kind::Ramp;
  s.motion.velocity = Vec3(1.0, 0, 0);
  s.motion.accelTime = 0.0;
  Result<ToolId> id = addTool(w, s);
  REQUIRE(id.ok());
  REQUIRE(w.setTimeStep(2e-6).ok());
  Run r;
  r.triangles = toolTriangleLoads(w, *id).size();
  for (int k = 0; k < steps; ++k) {
    REQUIRE(w.step(1).ok());
    r.wrench.push_back(toolWrench(w, *id).world);
    const std::vector<ToolContactInfo> c = toolContacts(w, *id);
    r.contacts = std::max(r.contacts, int(c.size()));
    r.faceOnly.push_back(std::all_of(c.begin(), c.end(), [](const ToolContactInfo& i) {
      return i.feature == 0;
    }));
  }
  return r;
}

bool same(const Wrench& a, const Wrench& b) {
  return std::memcmp(&a, &b, sizeof(Wrench)) == 0;
}

}  // namespace

TEST_CASE("the plate as 12 or as 14,000 triangles gives the same drag", "[tool][tessellation]") {
  const ToolMeshData coarse = scenes::boxMesh(kLo, kHi);
  const ToolMeshData fine = scenes::boxMesh(kLo, kHi, {10, 30, 80});
  const int steps = 3000;  // 6 mm
  SECTION("on its faces: the same bits, every step") {
    // 4 x 4 x 8 particles in front of the middle of the x+ face (y within 4.2 mm of its
    // centre line, z 10-27 mm): the face alone pushes them
    const Run a = drag(coarse, 4, 4, 8, Vec3(0.0026, -0.0042, 0.01), steps);
    const Run b = drag(fine, 4, 4, 8, Vec3(0.0026, -0.0042, 0.01), steps);
    CHECK(a.triangles == 12);
    CHECK(b.triangles == 14000);
    CHECK(a.contacts > 0);
    CHECK(a.contacts == b.contacts);
    int faceSteps = 0;
    for (int k = 0; k < steps; ++k) {
      if (!a.faceOnly[k] || !b.faceOnly[k]) break;
      ++faceSteps;
      INFO("step " << k);
      REQUIRE(same(a.wrench[k], b.wrench[k]));
    }
    CHECK(faceSteps == steps);
  }
  SECTION("through a bed, edges included: within round-off") {
    // 6 x 10 x 8 particles across the plate's whole width and below its lower edge
    const Run a = drag(coarse, 6, 10, 8, Vec3(0.0026, -0.0105, -0.006), steps);
    const Run b = drag(fine, 6, 10, 8, Vec3(0.0026, -0.0105, -0.006), steps);
    double peak = 0.0, diff = 0.0;
    int edgeSteps = 0;
    for (int k = 0; k < steps; ++k) {
      peak = std::max(peak, a.wrench[k].force.norm());
      diff = std::max(diff, (a.wrench[k].force - b.wrench[k].force).norm());
      edgeSteps += !a.faceOnly[k];
    }
    WARN("peak " << peak << " N, largest difference " << diff << " N, steps with edge contacts " << edgeSteps);
    CHECK(edgeSteps > 0);
    CHECK(peak > 0.0);
    CHECK(diff <= 1e-12 * peak);
  }
}
