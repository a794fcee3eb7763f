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
      iOf[a] = 1.0 / p.invInertia[i];
    }
  }
  const bool tangential = model.effects.friction || model.effects.rolling;
  const bool rot = model.effects.rotation;
  double omega2 = 0.0, tc = std::numeric_limits<double>::infinity();
  auto consider = [&](const PairParams& pp, double invMeff, double rot2) {
    if (!pp.defined) return;
    omega2 = std::max(omega2, pp.kn * invMeff);
    if (tangential) omega2 = std::max(omega2, pp.kt * (invMeff + (rot ? rot2 : 0.0)));
    tc = std::min(tc, contactDuration(pp.kn, pp.e, 1.0 / invMeff));
  };
  for (int a = 0; a < nm; ++a) {
    if (!std::isfinite(mMin[a])) continue;
    for (int b = 0; b < nm; ++b) {
      const PairParams& pp = table.pair(a, b);
      if (std::isfinite(mMin[b])) {  // particle-particle
        consider(pp, 1.0 / mMin[a] + 1.0 / mMin[b],
                 rOf[a] * rOf[a] / iOf[a] + rOf[b] * rOf[b] / iOf[b]);
      } else if (table.material(b).density == 0.0) {  // particle-wall or particle-tool
        consider(pp, 1.0 / mMin[a], rOf[a] * rOf[a] / iOf[a]);
      }
    }
  }
  if (omega2 > 0.0) {
    out.contactTime = tc;
    out.stableLimit = 1.0 / std::sqrt(omega2);
    out.valid = true;
  }
  return out;
}

}  // namespace dem
