#pragma once
// The materials every glass-bead scene starts from: one contact law's parameters, and a model
// of beads and a wall material that touch by that law.
#include <memory>
#include <string>

#include "dem/material.hpp"
#include "dem/model.hpp"

namespace dem::scenes {

constexpr double kGlassDensity = 2610.0;  // kg/m^3, the glass beads of the tests
constexpr int kBeadMaterial = 0;          // the beads' index in beadsAndWallModel's table
constexpr int kWallMaterial = 1;          // the walls' and tools' index there

// One pair's contact parameters: springs k_n, k_t (N/m), restitution e, sliding and rolling
// friction (every scene here and the tests that build their own pairs).
PairParams pairParams(double kn, double kt, double e, double muS = 0.0, double muR = 0.0);

// A model of two materials, `beads` (kBeadMaterial) and `wall` of no density (kWallMaterial:
// walls and tools), bead-bead and bead-wall pairs both by `law`; nothing else set (the scenes
// of this folder, dem_bench, fields_bench and the tests with a scene of their own).
std::shared_ptr<Model> beadsAndWallModel(const Material& beads, const std::string& wall,
                                         const PairParams& law);

}  // namespace dem::scenes
