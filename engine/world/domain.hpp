#pragma once
// A World's part of a decomposed domain (ranks of an MPI job: engine/parallel/). The step
// calls it at the places step_pipeline.cpp names: after the drift (the ghosts' state from
// their owners, and the rebuild criterion agreed by every rank) and in the rebuild (particles
// that left this rank's part move to their owner with their contact history; the ghosts a
// rank's pairs read are made again). A World without one is the whole domain. The calls are
// once a step or a rebuild, never per contact.
#include <cstddef>

#include "contact/pair_history.hpp"
#include "dem/error.hpp"

namespace dem {

class WorldCore;

class Domain {
 public:
  virtual ~Domain() = default;
  // After the drift: the positions, velocities and spins of this rank's ghosts from their
  // owners, so that the pair forces read the owners' state.
  virtual void updateGhosts(WorldCore& w) = 0;
  // The rebuild criterion over every rank: the largest of `moved2` (NaN where any rank's is).
  virtual double agreeOnDisplacement(double moved2) = 0;
  // In the rebuild, after the pair history left the list by ids (`carried`), before the list
  // is built: the ghosts dropped, particles that left this rank's part sent to their owners
  // and those that arrived taken (with the pair and wall history of their contacts), the
  // owned particles re-sorted when `sort`, and the ghosts appended after them.
  virtual void redistribute(WorldCore& w, CarriedHistory& carried, bool sort) = 0;
  // Whether the World's effects can run decomposed (an error naming the first that cannot).
  virtual Status supports(const WorldCore& w) const = 0;
};

}  // namespace dem
