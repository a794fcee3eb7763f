#include "run/bed_sizes.hpp"

#include <algorithm>

#include "dem/particle_file.hpp"

namespace dem {

BedSizes fallingBedSizes(const Model& m, const FallingBedSpec& f) {
  BedSizes s;
  s.count = f.count;
  s.dMin = f.sizes.minDiameter();
  s.dMedian = f.sizes.median();
  s.dMax = f.sizes.maxDiameter();
  s.material = f.material;
  s.rMinOf.assign(m.materials.size(), 0.0);
  if (f.material >= 0 && f.material < int(m.materials.size())) s.rMinOf[f.material] = 0.5 * s.dMin;
  return s;
}

Result<BedSizes> bedSizes(const Scene& sc) {
  const Model& m = *sc.model;
  if (sc.bed.source == BedSpec::Source::Falling) {
    const int mat = sc.bed.falling.material;
    if (mat < 0 || mat >= int(m.materials.size()))
      return Error{m.sourceFile + ": bed.material: not a material of the scene"};
    return fallingBedSizes(m, sc.bed.falling);
  }
  if (sc.bed.source != BedSpec::Source::File)
    return Error{m.sourceFile + ": bed: the scene gives no bed (method 'falling' or a file)"};
  auto recs = io::readBedFile(m, sc.bed.file);
  if (!recs) return recs.error();
  if (recs->empty())
    return Error{sc.bed.file.path + ": expected at least one particle, the file has none"};
  BedSizes s;
  s.count = int64_t(recs->size());
  s.rMinOf.assign(m.materials.size(), 0.0);
  std::vector<int64_t> countOf(m.materials.size(), 0);
  std::vector<double> d;
  d.reserve(recs->size());
  for (const io::ParticleRecord& r : *recs) {
    d.push_back(2.0 * r.radius);
    double& rMin = s.rMinOf[std::size_t(r.material)];
    rMin = rMin > 0.0 ? std::min(rMin, r.radius) : r.radius;
    ++countOf[std::size_t(r.material)];
  }
  s.material = int(std::max_element(countOf.begin(), countOf.end()) - countOf.begin());
  const auto [lo, hi] = std::minmax_element(d.begin(), d.end());
  s.dMin = *lo;
  s.dMax = *hi;
  // the diameter half the particles are below (for an even count, the larger of the middle two)
  std::nth_element(d.begin(), d.begin() + std::ptrdiff_t(d.size() / 2), d.end());
  s.dMedian = d[d.size() / 2];
  return s;
}

ParticleState lightestParticles(const Model& m, const BedSizes& s) {
  ParticleState probe;
  for (std::size_t a = 0; a < s.rMinOf.size() && a < m.materials.size(); ++a)
    if (s.rMinOf[a] > 0.0)
      probe.add(0, 0, 0, 0, s.rMinOf[a], m.materials.material(int(a)).density, int(a));
  return probe;
}

}  // namespace dem
