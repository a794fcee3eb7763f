#include <cmath>
#include <sstream>

#include "dem/model.hpp"

namespace dem {

Status Model::validate() const {
  const std::string where = sourceFile.empty() ? std::string("<model>") : sourceFile;
  auto fail = [&](const std::string& what) { return Status(Error{where + ": " + what}); };
  if (materials.size() == 0) return fail("materials: at least one material is required");
  if (effects.rolling && !effects.rotation)
    return fail("effects: 'rolling' needs 'rotation' (rolling resistance acts on the spin)");
  const int n = int(materials.size());
  bool anyParticle = false;
  for (int a = 0; a < n; ++a) anyParticle |= materials.material(a).density > 0.0;
  if (!anyParticle) return fail("materials: no material has a density, so none can be a particle");
  for (int a = 0; a < n; ++a) {
    if (materials.material(a).density <= 0.0) continue;  // walls and tools never touch each other
    for (int b = 0; b < n; ++b) {
      const PairParams& p = materials.pair(a, b);
      const std::string pair = "interactions: pair (" + materials.material(a).name + ", " +
                               materials.material(b).name + ")";
      if (!p.defined) continue;  // checked where the pair is actually used (walls, tools, beds)
      if (!(p.kn > 0.0)) return fail(pair + ": kn must be > 0 N/m");
      if ((effects.friction || effects.rolling) && !(p.kt > 0.0))
        return fail(pair + ": kt must be > 0 N/m when friction or rolling is on");
      if (!(p.e > 0.0 && p.e <= 1.0)) return fail(pair + ": e must be in (0, 1]");
      if (p.muS < 0.0 || p.muR < 0.0) return fail(pair + ": friction must be >= 0");
    }
  }
  for (const Wall& w : walls) {
    if (w.material < 0) return fail("walls: wall '" + w.name + "' has no material");
    if (std::fabs(w.normal.norm() - 1.0) > 1e-9)
      return fail("walls: wall '" + w.name + "' normal must be a unit vector");
    for (int a = 0; a < n; ++a)
      if (materials.material(a).density > 0.0 && !materials.pair(a, w.material).defined)
        return fail("interactions: no pair row for (" + materials.material(a).name + ", " +
                    materials.material(w.material).name + ") needed by wall '" + w.name + "'");
  }
  if (timeStep.dt <= 0.0 && timeStep.fractionOfContactTime <= 0.0)
    return fail("time_step: give dt (s) or fraction_of_contact_time");
  if (neighbor.skin < 0.0 || neighbor.skinFraction <= 0.0)
    return fail("neighbor: skin must be positive");
  return {};
}

}  // namespace dem
