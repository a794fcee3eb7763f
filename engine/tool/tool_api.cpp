// The public tool API (dem/tool.hpp): thin functions over the World's ToolEffects. Adding a
// tool is here too, with its files read and written through ToolFiles (tool_add.hpp;
// run/add_tool.cpp binds them for dem::addTool); writeToolVtu is output/tool_vtu.cpp's.
#include <filesystem>
#include <set>

#include "dem/tool.hpp"
#include "dem/world.hpp"
#include "tool/tool_add.hpp"
#include "tool/tool_effect.hpp"
#include "world/world_core.hpp"

namespace dem {

namespace {

// the tools of a world, in the order they were added
std::vector<ToolEffect*> toolsOf(const World& w) {
  std::vector<ToolEffect*> out;
  for (const auto& e : w.effects())
    if (auto* t = dynamic_cast<ToolEffect*>(e.get())) out.push_back(t);
  return out;
}

ToolEffect* toolAt(const World& w, ToolId id) {
  if (id.index < 0) return nullptr;
  const auto all = toolsOf(w);
  return id.index < int32_t(all.size()) ? all[id.index] : nullptr;
}

}  // namespace

Error noTool(ToolId id) {
  return Error{"tool id " + std::to_string(id.index) + ": no such tool in this world"};
}

namespace {

// A tool from its spec and, when the model built it already, its mesh (else read here).
Result<ToolId> addToolWithMesh(World& world, const ToolSpec& specIn,
                               std::shared_ptr<const ToolMesh> built, const ToolFiles& files) {
  WorldCore& core = coreOf(world);
  const MaterialTable& mt = core.model().materials;
  ToolSpec spec = specIn;
  const int index = int(toolsOf(world).size());
  if (spec.name.empty()) spec.name = "tool" + std::to_string(index);
  const std::string who = "tool '" + spec.name + "'";
  for (ToolEffect* t : toolsOf(world))
    if (t->spec().name == spec.name) return Error{who + ": a tool of that name exists already"};
  if (spec.material < 0 || spec.material >= int(mt.size()))
    return Error{who + ": material index " + std::to_string(spec.material) +
                 " is not in the material table"};
  if (mt.material(spec.material).density > 0.0)
    return Error{who + ": material '" + mt.material(spec.material).name +
                 "' has a density (a particle material); a tool's material has none"};
  for (int a = 0; a < int(mt.size()); ++a)
    if (mt.material(a).density > 0.0 && !mt.pair(a, spec.material).defined)
      return Error{who + ": no pair row (" + mt.material(a).name + ", " +
                   mt.material(spec.material).name + "); every particle material needs one"};
  if (!(spec.scale > 0.0)) return Error{who + ": scale must be > 0 (mesh units to metres)"};
  if (!(spec.orientation.norm() > 0.0)) return Error{who + ": orientation quaternion is zero"};
  const ToolMotionSpec& mo = spec.motion;
  if (mo.delay < 0.0) return Error{who + ": motion delay must be >= 0 s"};
  if (mo.kind == ToolMotionSpec::Kind::Ramp && !(mo.accelTime >= 0.0))
    return Error{who + ": ramp accel_time must be >= 0 s"};
  if (mo.kind == ToolMotionSpec::Kind::Waypoints) {
    if (mo.waypoints.empty()) return Error{who + ": a waypoint motion needs at least one waypoint"};
    for (std::size_t k = 1; k < mo.waypoints.size(); ++k)
      if (!(mo.waypoints[k].time > mo.waypoints[k - 1].time))
        return Error{who + ": waypoint times must increase strictly (waypoint " +
                     std::to_string(k) + ")"};
  }
  if (!(spec.report.rate >= 0.0)) return Error{who + ": report rate must be >= 0 Hz"};
  // the mesh
  std::shared_ptr<const ToolMesh> shared = std::move(built);
  if (!shared) {
    Result<ToolMesh> mesh = [&]() -> Result<ToolMesh> {
      if (!spec.mesh.empty()) return files.readMesh(spec.mesh, spec.scale);
      std::vector<Vec3> v = spec.meshData.vertices;
      for (Vec3& p : v) p *= spec.scale;
      return buildToolMesh(v, spec.meshData.triangles, who + " (mesh given in code)");
    }();
    if (!mesh) return mesh.error();
    shared = std::make_shared<const ToolMesh>(std::move(*mesh));
  }
  if (spec.sides == ToolSpec::Sides::Solid && !shared->closed)
    return Error{(spec.mesh.empty() ? who : spec.mesh) +
                 ": sides: solid needs a closed, consistently wound mesh; this one is open (" +
                 std::to_string(shared->report.boundaryEdges) + " boundary, " +
                 std::to_string(shared->report.nonManifoldEdges) + " non-manifold edges)"};
  std::unique_ptr<ToolReportSink> report =
      spec.report.csv.empty() ? nullptr : files.openReport(spec.report.csv);
  core.addEffect(std::make_unique<ToolEffect>(core, spec, shared, std::move(report)));
  ToolEffect* t = toolAt(world, ToolId{index});
  if (Status s = t->csvStatus(); !s) return s.error();
  return ToolId{index};
}

}  // namespace

Result<ToolId> addTool(World& world, const ToolSpec& spec, const ToolFiles& files) {
  return addToolWithMesh(world, spec, nullptr, files);
}

Result<ToolId> addTool(World& world, const ToolSpec& spec, std::shared_ptr<const ToolMesh> mesh,
                       const ToolFiles& files) {
  return addToolWithMesh(world, spec, std::move(mesh), files);
}

Status addModelTools(World& world, const ToolFiles& files) {
  const Model& m = world.model();
  for (std::size_t k = 0; k < m.tools.size(); ++k) {
    Result<ToolId> r = addToolWithMesh(world, m.tools[k],
                                       k < m.toolMeshes.size() ? m.toolMeshes[k] : nullptr, files);
    if (!r) return Error{(m.sourceFile.empty() ? std::string() : m.sourceFile + ": tools: ") +
                         r.error().message};
  }
  return {};
}

const ToolEffect* toolEffect(const World& world, ToolId id) { return toolAt(world, id); }

int toolCount(const World& world) { return int(toolsOf(world).size()); }

ToolId findTool(const World& world, const std::string& name) {
  const auto all = toolsOf(world);
  for (std::size_t k = 0; k < all.size(); ++k)
    if (all[k]->spec().name == name) return ToolId{int32_t(k)};
  return {};
}

const ToolSpec* toolSpec(const World& world, ToolId id) {
  const ToolEffect* t = toolAt(world, id);
  return t ? &t->spec() : nullptr;
}

std::string toolMeshReport(const World& world, ToolId id) {
  const ToolEffect* t = toolAt(world, id);
  if (!t) return {};
  return t->mesh().source + ": " + t->mesh().report.text() +
         (t->solid() ? "treated as a solid\n" : "treated as a two-sided shell\n");
}

std::size_t toolTriangleCount(const World& world, ToolId id) {
  const ToolEffect* t = toolAt(world, id);
  return t ? t->mesh().triangles() : 0;
}

ToolPose toolPose(const World& world, ToolId id) {
  const ToolEffect* t = toolAt(world, id);
  return t ? t->pose() : ToolPose{};
}

Status setToolPose(World& world, ToolId id, const ToolPose& pose) {
  ToolEffect* t = toolAt(world, id);
  if (!t) return noTool(id);
  if (!(pose.orientation.norm() > 0.0)) return Error{"setToolPose: zero orientation quaternion"};
  t->setPose(coreOf(world), pose);
  return {};
}

Status setToolTarget(World& world, ToolId id, const Vec3& x, const Quat& q, int64_t steps) {
  ToolEffect* t = toolAt(world, id);
  if (!t) return noTool(id);
  if (steps < 1) return Error{"setToolTarget: steps must be >= 1"};
  if (!(q.norm() > 0.0)) return Error{"setToolTarget: zero orientation quaternion"};
  t->setTarget(coreOf(world), x, q, steps);
  return {};
}

ToolWrench toolWrench(const World& world, ToolId id) {
  const ToolEffect* t = toolAt(world, id);
  return t ? t->wrench() : ToolWrench{};
}

ToolWrench toolMeanWrench(const World& world, ToolId id) {
  const ToolEffect* t = toolAt(world, id);
  return t ? t->meanWrench() : ToolWrench{};
}

void resetToolMean(World& world, ToolId id) {
  if (ToolEffect* t = toolAt(world, id)) t->resetMean();
}

Status stepToolTo(World& world, ToolId id, const Vec3& x, const Quat& q, int64_t steps,
                  ToolWrench* mean) {
  if (Status s = setToolTarget(world, id, x, q, steps); !s) return s;
  if (Status s = world.step(steps); !s) return s;
  if (mean) *mean = toolMeanWrench(world, id);
  return {};
}

std::vector<ToolContactInfo> toolContacts(const World& world, ToolId id) {
  const ToolEffect* t = toolAt(world, id);
  return t ? t->contacts() : std::vector<ToolContactInfo>{};
}

std::vector<TriangleLoad> toolTriangleLoads(const World& world, ToolId id) {
  const ToolEffect* t = toolAt(world, id);
  return t ? t->triangleLoads() : std::vector<TriangleLoad>{};
}

double toolSafeSpeed(const World& world, ToolId id) {
  const ToolEffect* t = toolAt(world, id);
  return t ? t->safeSpeed(coreOf(world)) : 0.0;
}

std::vector<std::string> toolWarnings(const World& world, ToolId id) {
  const ToolEffect* t = toolAt(world, id);
  return t ? t->warnings() : std::vector<std::string>{};
}

}  // namespace dem
