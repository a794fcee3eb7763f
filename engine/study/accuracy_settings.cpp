#include "study/accuracy_settings.hpp"

#include <algorithm>
#include <cmath>

namespace dem {

TimeStepLimits limitsOf(const Model& m, const BedSizes& bed) {
  const ParticleState probe = lightestParticles(m, bed);
  if (probe.size() == 0) return {};
  return computeTimeStepLimits(m, m.materials, probe);
}

AccuracySettings settingsOf(const Model& m, const BedSizes& bed) {
  AccuracySettings s;
  const TimeStepLimits lim = limitsOf(m, bed);
  s.dtFraction = m.timeStep.dt > 0.0 && lim.valid ? m.timeStep.dt / lim.contactTime
                                                  : m.timeStep.fractionOfContactTime;
  const int mat = bed.material;
  s.kn = mat >= 0 && mat < int(m.materials.size()) ? m.materials.pair(mat, mat).kn : 0.0;
  s.skinFraction = m.neighbor.skin > 0.0 && bed.dMin > 0.0 ? m.neighbor.skin / bed.dMin
                                                           : m.neighbor.skinFraction;
  s.rolling = m.effects.rolling;
  s.rotation = m.effects.rotation;
  s.pairResults = m.precision.resolvedPairResults();
  return s;
}

AccuracySettings settingsOf(const Scene& sc) {
  return settingsOf(*sc.model, fallingBedSizes(*sc.model, sc.bed.falling));
}
TimeStepLimits limitsOf(const Scene& sc) {
  return limitsOf(*sc.model, fallingBedSizes(*sc.model, sc.bed.falling));
}

Status applySettings(Model& m, FallingBedSpec& bed, const AccuracySettings& s,
                     const AccuracySettings& ref) {
  m.timeStep.dt = 0.0;
  m.timeStep.fractionOfContactTime = s.dtFraction;
  if (s.kn != ref.kn && ref.kn > 0.0) {  // every row scaled: k_t/k_n and the rows' ratios kept
    const double f = s.kn / ref.kn;
    const int n = int(m.materials.size());
    for (int a = 0; a < n; ++a)
      for (int b = a; b < n; ++b) {
        PairParams p = m.materials.pair(a, b);
        if (!p.defined) continue;
        p.kn *= f;
        p.kt *= f;
        m.materials.setPair(a, b, p);
      }
  }
  if (s.sizeScale != 1.0) {  // same container and bed depth: count / scale^3
    SizeDistribution& z = bed.sizes;
    z.dMin *= s.sizeScale;
    z.dMax *= s.sizeScale;
    for (double& d : z.tableD) d *= s.sizeScale;
    bed.count = std::max<int64_t>(1, std::llround(double(bed.count) / std::pow(s.sizeScale, 3)));
  }
  m.neighbor.skin = 0.0;
  m.neighbor.skinFraction = s.skinFraction;
  m.effects.rotation = s.rotation;
  m.effects.rolling = s.rolling && s.rotation;  // rolling needs rotation
  m.precision.pairResults = s.pairResults;
  return m.validate();
}

}  // namespace dem
