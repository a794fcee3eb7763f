#pragma once
// The compiled physics of a scene: everything that does not change while a World runs.
// Built once (from YAML by loadModel or loadScene, or in code) and shared by any number of
// Worlds (MuJoCo's mjModel). How a scene is run (its bed, its length, its files) is the
// scene description's (dem/scene.hpp).
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "dem/error.hpp"
#include "dem/material.hpp"
#include "dem/math.hpp"
#include "dem/size_distribution.hpp"
#include "dem/tool.hpp"

namespace dem {

struct ToolMesh;  // a tool's built mesh (engine internals)

// The scene's optional physics. Only what is listed runs (see effect.hpp).
struct EffectSet {
  bool gravity = false;
  bool rotation = false;   // integrate angular velocity; torques from contacts
  bool friction = false;   // tangential spring-dashpot with Coulomb slider, Eqs. (3)-(4)
  bool rolling = false;    // Iwashita-Oda rolling resistance, Eqs. (7)-(8); needs rotation
  bool walls = false;      // plane walls
  bool tools = false;      // mesh tools
};

// A half-space wall: particles live on the side the normal points to.
struct Wall {
  std::string name;
  Vec3 point = Vec3::Zero();
  Vec3 normal = Vec3::UnitZ();  // unit, into the domain
  int material = -1;
};

struct TimeStepSpec {
  double dt = 0.0;                     // s; 0 means: use fractionOfContactTime
  double fractionOfContactTime = 0.0;  // dt = fraction * smallest contact time
};

struct NeighborSpec {
  double skin = 0.0;      // m; 0 means: skinFraction * smallest diameter
  double skinFraction = 0.2;
  int sortEvery = 20;     // re-sort particles (spatial_sort.hpp) every N rebuilds (0: never)
};

// The precision in which a contact's results (its force, and with rotation its torque
// directions) travel from the contact law to the particles' sums (contact/pair_forces.hpp).
// The law, the contact history and every sum are double either way. Single halves the bytes
// of the per-contact result arenas, the step's largest traffic after the particle state, and
// rounds each contact's force to 6e-8 of itself before the sum; both sides of a contact read
// the same value, so momentum stays exactly conserved in either. What each costs and moves
// is measured in docs/precision.md (bench/pair_precision.sh).
enum class PairResultPrecision : uint8_t { Single, Double };

// The build's default (CMake DEM_PAIR_RESULTS, "single" unless configured otherwise).
PairResultPrecision defaultPairResultPrecision();
// "single" / "double"
const char* pairResultPrecisionName(PairResultPrecision p);

struct PrecisionSpec {
  // unset: the build's default (defaultPairResultPrecision)
  std::optional<PairResultPrecision> pairResults;
  PairResultPrecision resolvedPairResults() const {
    return pairResults.value_or(defaultPairResultPrecision());
  }
};

struct Model {
  std::string sourceFile;  // for messages
  std::string name;
  MaterialTable materials;
  EffectSet effects;
  Vec3 gravity = Vec3(0, 0, -9.81);
  Aabb container;          // the box the walls were made from (informational)
  std::vector<Wall> walls;
  std::vector<ToolSpec> tools;  // mesh tools (dem/tool.hpp); added to a World by addModelTools
  // tools[k]'s mesh, read, welded and indexed once (loadModel does it) and shared by every
  // World the model makes; null, or absent, where addModelTools reads the file itself
  std::vector<std::shared_ptr<const ToolMesh>> toolMeshes;
  TimeStepSpec timeStep;
  NeighborSpec neighbor;
  PrecisionSpec precision;

  // Checks consistency (pair rows for every material pair that can touch, rolling needs
  // rotation, positive stiffness, ...). Loaders call it; code-built models should too.
  Status validate() const;
};

// Reads a scene file's physics from YAML (loadScene, dem/scene.hpp, reads the rest too).
// Errors name the file, line, key and what was expected.
Result<std::shared_ptr<const Model>> loadModel(const std::string& path);
Result<std::shared_ptr<const Model>> loadModelFromString(const std::string& yaml,
                                                         const std::string& name = "<string>");

}  // namespace dem
