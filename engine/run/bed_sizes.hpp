#pragma once
// The lightest particles of a scene's bed (dem/scene.hpp's BedSizes, bedSizes), for sizing
// the time step before the bed exists.
#include <cstdint>
#include <vector>

#include "dem/error.hpp"
#include "dem/model.hpp"
#include "dem/scene.hpp"
#include "dem/particle_state.hpp"

namespace dem {

// One particle per material of the bed, its lightest: what computeTimeStepLimits needs to
// size the step as the run will (the run takes the lightest particle of each material).
ParticleState lightestParticles(const Model& m, const BedSizes& s);

}  // namespace dem
