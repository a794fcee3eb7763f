#pragma once
// The falling column: 2000 glass beads on a lattice that collapses into a bed on the floor of
// a 13 x 13 mm box, the world tests' contact-rich scene.
#include <cstdint>
#include <memory>

#include "dem/model.hpp"
#include "dem/world.hpp"

namespace dem::scenes {

// The column's box: 13 x 13 x 40 mm, g_z = -500 m/s^2, re-sorted every 3 builds
// (glassBoxModel; reproducibility_test, owned_forces_test, fused_steps_test).
std::shared_ptr<Model> fallingColumnModel();

// 2000 spheres (d = 0.9-1.1 mm) on a jittered lattice (10 x 10 x 20, `spacing` apart, the
// first at `offset` spacings from the origin) with random velocities (up to 0.1 m/s) and,
// with `spins`, random spins (up to 200 rad/s): a column that falls onto the floor of
// fallingColumnModel's box and onto itself; below a spacing of 1 mm, about a third of the
// neighbours touch from the start. Call it on a World with no particles yet (slot == id)
// (the tests of fallingColumnModel).
void fillFallingColumn(World& w, uint64_t seed, bool spins, double spacing = 1.12e-3,
                       double offset = 0.55);

}  // namespace dem::scenes
