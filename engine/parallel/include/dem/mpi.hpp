#pragma once
// A World over the ranks of an MPI communicator (library dem::mpi; Open MPI from Debian).
// The domain is cut into slabs along x, one per rank, between the model's container walls;
// each rank steps the particles inside its slab and keeps, as ghosts, copies of the
// particles within a cutoff (the largest diameter plus the skin) of it, which its pairs read.
// The ghosts take their owners' state after every drift; at each neighbour rebuild (agreed by
// every rank) particles that left a slab move to their new rank with the history of their
// pair and wall contacts. Every rank sums its own particles' contacts in id order as the
// single-process World does, so the state is the same bits for any number of ranks.
//
// Every call on a decomposed World that steps it or changes its particles is collective: each
// rank makes it, in the same order. Destroy decomposed Worlds before MPI_Finalize.
//
// Runs decomposed today: particle pairs (friction, rolling), plane walls, gravity. A World
// with tools, output or analysis effects refuses to step decomposed (an error naming the
// effect); checkpoints, stats() and the tool wrench are this rank's, not reduced.
#include <mpi.h>

#include "dem/error.hpp"
#include "dem/particle_state.hpp"
#include "dem/world.hpp"

namespace dem {

// Decomposes `world` over the ranks of `comm` (the World keeps a duplicate of it). Every rank
// must hold the same particles, added in the same order, and be at the same step: each keeps
// those inside its slab. Collective. Errors (the same on every rank): no container to cut,
// a slab narrower than the cutoff (fewer ranks are needed), an effect that cannot run
// decomposed.
Status decompose(World& world, MPI_Comm comm);

// Every rank's own particles, gathered on `root` in id order (an empty state elsewhere).
// Collective.
ParticleState gatherParticles(const World& world, MPI_Comm comm, int root = 0);

}  // namespace dem
