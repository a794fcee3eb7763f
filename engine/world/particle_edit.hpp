#pragma once
// Editing a World's particle set between steps (inserting a tool into a prepared bed,
// deleting particles that left the domain). History is keyed by ids, so nothing else needs
// fixing: the next step rebuilds the lists and carries what remains.
#include <cstdint>
#include <vector>

#include "dem/world.hpp"

namespace dem {

// Removes the particles whose ids are listed; returns how many were removed.
std::size_t removeParticles(World& w, const std::vector<int64_t>& ids);

}  // namespace dem
