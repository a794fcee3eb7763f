#pragma once
// Glass beads in a closed box with every effect on: the world tests' scene.
#include <memory>

#include "dem/math.hpp"
#include "dem/model.hpp"

namespace dem::scenes {

// Glass beads (k_n 1e4 N/m, e 0.5, mu_s 0.3, mu_r 0.03) in a box of walls from the origin to
// `hi`, every effect on, under a gravity g_z (strong, so that a column collapses into a dense,
// contact-rich bed within a test), re-sorted every `sortEvery` builds (so that slot order
// really changes); dt 0.05 t_c (fallingColumnModel, reproducibility_test's pressed lattice).
std::shared_ptr<Model> glassBoxModel(const Vec3& hi, double gz, int sortEvery);

}  // namespace dem::scenes
