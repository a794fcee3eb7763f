#pragma once
// Scenes for mesh tools: glass spheres with a steel tool material, and tools made from the
// meshes of tool_meshes.hpp.
#include <memory>

#include "dem/model.hpp"
#include "dem/tool.hpp"
#include "scenes/materials.hpp"

namespace dem::scenes {

// Glass spheres (kBeadMaterial) and steel (kWallMaterial, walls and tools): k_n as given,
// k_t = k_n / 4, mu_s 0.3, mu_r 0.03; friction, rolling and gravity (9.81 m/s^2) as asked,
// rotation with either of the first two; dt 1e-6 s (the tool tests, tool_config_test,
// fields_test's blade, tool_bench).
std::shared_ptr<Model> toolModel(bool friction, bool rolling, bool gravity, double kn = 1e5,
                                 double e = 0.9);

// The mass of a glass sphere of radius r, kg (the tool tests' resting spheres).
double glassSphereMass(double r);

// A tool of mesh `d` and `material` at the origin, unnamed, not moving (the tool tests, the
// hard tool and guard tests, fields_test).
ToolSpec toolSpecFrom(const ToolMeshData& d, int material = kWallMaterial);

// A 40 x 40 mm blade-like sheet tilted 0.2 rad about x, ramping to (0.05, 0, 0.02) m/s in
// 2 ms: the moving tool of the small poured scenes (tool_force_test, tool_report_test).
ToolSpec rampingSheet();

}  // namespace dem::scenes
