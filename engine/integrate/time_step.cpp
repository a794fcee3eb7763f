#include "integrate/time_step.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

namespace dem {

double contactDuration(double k, double e, double m) {
  const double l = std::log(e);
  return std::sqrt(std::numbers::pi * std::numbers::pi + l * l) / std::sqrt(k / m);
}

double stepBound(double omega, double zeta) {
  // Velocity Verlet with the dashpot on the half-step velocity, for x'' = -omega^2 x -
  // 2 zeta omega x', is stable for dt omega < 2 (sqrt(1 + zeta^2) - zeta) (the amplification
  // matrix's eigenvalues leave the unit circle there); half of it is the bound we keep.
  return (std::sqrt(1.0 + zeta * zeta) - zeta) / omega;
}

TimeStepLimits computeTimeStepLimits(const Model& model, const MaterialTable& table,
                                     const ParticleState& p) {
  TimeStepLimits out;
  const int nm = int(table.size());
  // the lightest particle of each material, with its radius and inertia
  std::vector<double> mMin(nm, std::numeric_limits<double>::infinity()), rOf(nm, 0),
      iOf(nm, 0);
  for (std::size_t i = 0; i < p.size(); ++i) {
    const int a = p.material[i];
    const double m = 1.0 / p.invMass[i];
    if (m < mMin[a]) {
      mMin[a] = m;
      rOf[a] = p.radius[i];
      iOf[a] = 1.0 / p.invInertia(i);
    }
  }
  const bool friction = model.effects.friction, rot = model.effects.rotation;
  const bool rolling = model.effects.rolling && rot;
  double limit = std::numeric_limits<double>::infinity(), tc = limit;
  // One contact mode: stiffness k acting on the inverse mass invM, damped by the dashpot
  // cDamp sqrt(k mDamp) (Eqs. 9-10). Its damping ratio is zeta = cDamp/2 sqrt(mDamp invM).
  auto mode = [&](double k, double invM, double cDamp, double mDamp) {
    const double omega = std::sqrt(k * invM);
    const double zeta = 0.5 * cDamp * std::sqrt(mDamp * invM);
    limit = std::min(limit, stepBound(omega, zeta));
  };
  // invMeff: 1/m_i + 1/m_j (a wall: 1/m_i); rot2: r_i^2/I_i + r_j^2/I_j, the tangential
  // contact point's extra inverse mass from the spins; roll: r_roll (r_i/I_i + r_j/I_j), the
  // rolling velocity's inverse inertia (contact_law.hpp: v_r = r_roll n x (w_i - w_j)).
  auto consider = [&](const PairParams& pp, double invMeff, double rot2, double roll) {
    if (!pp.defined) return;
    const double mDamp = 1.0 / invMeff;  // the damping mass (contact_law.hpp)
    mode(pp.kn, invMeff, pp.cDamp, mDamp);
    if (friction) mode(pp.kt, invMeff + (rot ? rot2 : 0.0), pp.cDamp, mDamp);
    if (rolling) mode(pp.kt, roll, pp.cDamp, mDamp);
    tc = std::min(tc, contactDuration(pp.kn, pp.e, mDamp));
  };
  for (int a = 0; a < nm; ++a) {
    if (!std::isfinite(mMin[a])) continue;
    for (int b = 0; b < nm; ++b) {
      const PairParams& pp = table.pair(a, b);
      if (std::isfinite(mMin[b])) {  // particle-particle
        const double rRoll = rOf[a] * rOf[b] / (rOf[a] + rOf[b]);
        consider(pp, 1.0 / mMin[a] + 1.0 / mMin[b],
                 rOf[a] * rOf[a] / iOf[a] + rOf[b] * rOf[b] / iOf[b],
                 rRoll * (rOf[a] / iOf[a] + rOf[b] / iOf[b]));
      } else if (table.material(b).density == 0.0) {  // particle-wall or particle-tool
        consider(pp, 1.0 / mMin[a], rOf[a] * rOf[a] / iOf[a], rOf[a] * rOf[a] / iOf[a]);
      }
    }
  }
  if (std::isfinite(limit)) {
    out.contactTime = tc;
    out.stableLimit = limit;
    out.valid = true;
  }
  return out;
}

}  // namespace dem
