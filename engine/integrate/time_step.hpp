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
  // The step the engine refuses to exceed: 1/omega_max, half of velocity Verlet's bound
  // 2/omega for the stiffest single contact mode (normal, or tangential coupled with the
  // rotation of both spheres), leaving a factor 2 for the stiffening of many simultaneous
  // contacts in a packed bed.
  double stableLimit = 0.0;
  bool valid = false;  // false when there are no particles to judge by
};

// Limits for the particles present (smallest mass per material).
TimeStepLimits computeTimeStepLimits(const Model& model, const MaterialTable& table,
                                     const ParticleState& p);

// The contact time of a linear spring-dashpot with restitution e, stiffness k, mass m.
double contactDuration(double k, double e, double m);

}  // namespace dem
