#pragma once
// Rigid mesh tools (plate, blade, bucket): a triangle mesh that moves through the bed on a
// prescribed or host-driven path, touches particles with the same contact law as particle
// pairs (Kobayakawa et al. 2018, Eqs. 2-10, with the pair row (particle material, tool
// material)), and reports its force and torque. See docs/tools.md.
//
// Host loop (the embedding API):
//
//   dem::World world(model);                       // a model with a (particle, tool) pair row
//   dem::ToolSpec spec;                            // or model.tools, through addModelTools
//   spec.mesh = "meshes/plate.stl"; spec.scale = 1e-3; spec.material = plateMaterial;
//   dem::Result<dem::ToolId> plate = dem::addTool(world, spec);
//   for (...) {
//     dem::setToolTarget(world, *plate, pose, k);   // reached at the end of the next k steps
//     world.step(k);                                // pose interpolated across the substeps
//     dem::ToolWrench f = dem::toolMeanWrench(world, *plate);   // impulse-consistent mean
//   }
//
// or dem::stepToolTo(world, plate, pose, k, &mean), which does the three calls at once.
//
// Units: SI (m, s, N, N m, rad). Frames: the tool frame is the mesh's own frame after
// scaling; the tool pose (position, orientation) maps it into the world. Every function
// here is for one World; nothing is global, and several Worlds with tools may live in one
// process. Results do not depend on the OpenMP thread count. None of these functions is
// thread-safe against a concurrent World::step of the same World.
#include <array>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "dem/error.hpp"
#include "dem/math.hpp"

namespace dem {

struct ToolMesh;  // a tool's built mesh (engine internals; Model::toolMeshes)

class World;

// A rigid pose and its twist (world frame): the tool frame's origin, its orientation, and
// the velocity of the origin (m/s) and the angular velocity (rad/s).
struct ToolPose {
  Vec3 position = Vec3::Zero();
  Quat orientation = Quat::Identity();
  Vec3 velocity = Vec3::Zero();
  Vec3 angularVelocity = Vec3::Zero();
};

// One waypoint of a stroke: the pose the tool frame has at `time` (s after the motion's
// start). Between waypoints the position is interpolated linearly and the orientation by
// slerp on SO(3), so the velocity and angular velocity are the exact derivatives of the path
// (constant within a segment). Before the first waypoint the tool holds the first pose, after
// the last the last one.
struct ToolWaypoint {
  double time = 0.0;
  Vec3 position = Vec3::Zero();
  Quat orientation = Quat::Identity();
};

// How a tool moves. Times are measured from the moment the tool is added to the World plus
// `delay`.
struct ToolMotionSpec {
  enum class Kind {
    Fixed,      // stays at the spec pose
    Ramp,       // the paper's drag: uniform acceleration from rest to `velocity` over
                // `accelTime`, then constant velocity (Kobayakawa et al. 2018 §3)
    Waypoints,  // a stroke through `waypoints`
    Host,       // driven by the host through setToolPose / setToolTarget
  };
  Kind kind = Kind::Fixed;
  double delay = 0.0;                 // s before the motion starts
  Vec3 velocity = Vec3::Zero();       // Ramp: final velocity, m/s (world frame)
  double accelTime = 0.0;             // Ramp: s from rest to `velocity`; 0: a jump
  std::vector<ToolWaypoint> waypoints;  // Waypoints: at least 1, times strictly increasing
};

// What a tool reports.
struct ToolReportSpec {
  // The point torques are taken about, in the tool frame (m); it moves with the tool.
  Vec3 point = Vec3::Zero();
  // CSV of the force and torque averaged (impulse-consistently) over 1/rate s; empty: none.
  // Columns: see docs/tools.md. A relative path is relative to the current directory.
  std::string csv;
  double rate = 200.0;  // Hz (the paper averages the drag force at 200 Hz)
};

// A mesh given in code instead of a file: vertices in mesh units (scaled by ToolSpec::scale)
// and triangles as vertex indices. It goes through the same welding, repair and checks.
struct ToolMeshData {
  std::vector<Vec3> vertices;
  std::vector<std::array<int32_t, 3>> triangles;
};

struct ToolSpec {
  std::string name;          // unique among a World's tools; "tool<N>" when empty
  std::string mesh;          // file read through assimp (STL ascii/binary, OBJ, PLY, ...)
  ToolMeshData meshData;     // used instead of `mesh` when `mesh` is empty
  double scale = 1.0;        // mesh units to metres (1e-3 for a mesh in millimetres)
  Vec3 position = Vec3::Zero();          // initial pose of the tool frame, m
  Quat orientation = Quat::Identity();
  int material = -1;         // index in the model's material table (a material without density)
  // Mesh topology. Auto: a closed, consistently wound (watertight) mesh is a solid that
  // pushes out particles found inside it; an open one is a two-sided shell with side memory.
  enum class Sides { Auto, Solid, Shell };
  Sides sides = Sides::Auto;
  ToolMotionSpec motion;
  ToolReportSpec report;
};

// A tool of one World (index in the order tools were added). Functions given an id that the
// World does not have return an error or an empty value.
struct ToolId {
  int32_t index = -1;
  bool valid() const { return index >= 0; }
};

// Force and torque on the tool from the particles: world components, and the same vectors
// in tool-frame components. Torque about the report point (ToolReportSpec::point).
struct ToolWrench {
  double time = 0.0;                 // s: end of the step (or of the averaging window)
  Vec3 point = Vec3::Zero();         // report point, world frame, m
  Wrench world;                      // N, N m
  Wrench tool;                       // the same in tool-frame components
};

// One particle-tool contact of the last step (diagnostics and tests).
struct ToolContactInfo {
  int64_t particle = -1;             // particle id
  int32_t triangle = -1;             // triangle index in the repaired mesh
  int feature = 0;                   // 0 face, 1 edge, 2 vertex
  Vec3 point = Vec3::Zero();         // closest point on the tool, world, m
  Vec3 normal = Vec3::Zero();        // from the tool to the particle, world, unit
  double overlap = 0.0;              // m
  Vec3 force = Vec3::Zero();         // on the particle, N, world
};

// Load per triangle of the last step (on the tool, world components).
struct TriangleLoad {
  double normal = 0.0;               // N, along the triangle normal pressing into the tool
  double shear = 0.0;                // N, magnitude of the in-plane part
  Vec3 force = Vec3::Zero();         // N, total
};

// Adds a tool: reads the mesh (errors name the file), welds, repairs and checks it, and
// registers the tool's effect. The World must have a pair row (particle material, tool
// material) for every particle material. What the mesh checks repaired is in toolMeshReport.
Result<ToolId> addTool(World& world, const ToolSpec& spec);
// The same with the mesh the model built for this spec's file and scale
// (Model::toolMeshes): nothing is read again. A null mesh reads the file.
Result<ToolId> addTool(World& world, const ToolSpec& spec, std::shared_ptr<const ToolMesh> mesh);
// Adds every tool of world.model().tools, in order. Call it once, before stepping.
Status addModelTools(World& world);

int toolCount(const World& world);
ToolId findTool(const World& world, const std::string& name);
const ToolSpec* toolSpec(const World& world, ToolId id);
// The mesh diagnostics and what was repaired, as readable lines.
std::string toolMeshReport(const World& world, ToolId id);
// Triangles and vertices of the repaired mesh (tool frame, metres).
std::size_t toolTriangleCount(const World& world, ToolId id);

// The pose and twist now.
ToolPose toolPose(const World& world, ToolId id);
// Host-driven: the tool is at `pose` now and moves on with its constant twist until told
// otherwise. The forces of the current step were computed at the old pose, so they are
// recomputed (one extra force pass); prefer setToolTarget in a loop.
Status setToolPose(World& world, ToolId id, const ToolPose& pose);
// Host-driven: the tool moves from its pose now to (position, orientation), reached exactly
// at the end of the next `steps` steps, interpolated linearly and by slerp (constant twist),
// then holds still. The tool's motion kind becomes Host.
Status setToolTarget(World& world, ToolId id, const Vec3& position, const Quat& orientation,
                     int64_t steps);

// Force and torque of the last step.
ToolWrench toolWrench(const World& world, ToolId id);
// Mean force and torque since the last resetToolMean (or setToolTarget, which resets it),
// impulse-consistent: the impulse the particles gave the tool over those steps (velocity
// Verlet's two half kicks per step) divided by their duration. Zero before any step.
ToolWrench toolMeanWrench(const World& world, ToolId id);
void resetToolMean(World& world, ToolId id);
// setToolTarget + world.step(steps) + toolMeanWrench in one call.
Status stepToolTo(World& world, ToolId id, const Vec3& position, const Quat& orientation,
                  int64_t steps, ToolWrench* mean = nullptr);

// Contacts and per-triangle loads of the last step; the loads are indexed like the repaired
// mesh's triangles.
std::vector<ToolContactInfo> toolContacts(const World& world, ToolId id);
std::vector<TriangleLoad> toolTriangleLoads(const World& world, ToolId id);
// Writes the mesh at its current pose with the last step's per-triangle loads as a .vtu
// (ParaView), atomically.
Status writeToolVtu(const World& world, ToolId id, const std::string& path);

// Tunnelling check. The fastest surface point of the tool must move less than 0.2 of the
// smallest particle radius per step, and a particle hit at that speed must not overlap
// more than one radius (speed <= r_min sqrt(k_n / m_min)). Returns that speed, m/s, for the
// particles present (0 when there are none). The engine warns once per tool (stderr and
// toolWarnings) when the tool is faster, saying which step would be safe.
double toolSafeSpeed(const World& world, ToolId id);
std::vector<std::string> toolWarnings(const World& world, ToolId id);

}  // namespace dem
