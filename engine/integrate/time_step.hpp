#pragma once
// Time-step limits from the stiffest contact a scene can form.
#include "dem/material.hpp"
#include "dem/model.hpp"
#include "dem/particle_state.hpp"

namespace dem {

struct TimeStepLimits {
  // Duration of the shortest binary contact (damped linear oscillator of the smallest
  // particles): t_c = sqrt(pi^2 + ln(e)^2) / sqrt(k_n / m_eff).
  double contactTime = 0.0;
  // The step the engine refuses to exceed: the smallest over the contact modes (normal;
  // tangential coupled with both spheres' spins; rolling) of half of velocity Verlet's bound
  // for that damped mode, (sqrt(1 + zeta^2) - zeta) / omega (stepBound), leaving a factor 2
  // for the stiffening of many simultaneous contacts in a packed bed. Undamped, 1/omega;
  // strong damping (low e) lowers it: at e = 0.1 the tangential mode's zeta is 1.1 and the
  // bound 0.39/omega.
  double stableLimit = 0.0;
  bool valid = false;  // false when there are no particles to judge by
};

// Limits for the particles present (smallest mass per material).
TimeStepLimits computeTimeStepLimits(const Model& model, const MaterialTable& table,
                                     const ParticleState& p);

// Half of velocity Verlet's stability bound for a mode of angular frequency omega and damping
// ratio zeta (the dashpot sees the half-step velocity): (sqrt(1 + zeta^2) - zeta) / omega.
double stepBound(double omega, double zeta);

// The contact time of a linear spring-dashpot with restitution e, stiffness k, mass m.
double contactDuration(double k, double e, double m);

}  // namespace dem
