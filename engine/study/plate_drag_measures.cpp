// Phase 5 of the plate drag (study/plate_drag_phases.hpp): the paper's measures (§4) of the
// drag series and of the surface the drag left.
#include <cstddef>

#include "study/plate_drag_phases.hpp"

namespace dem {

PlateDragMeasures measurePlateDrag(const PlateDragSpec& d, double phi0,
                                   const std::vector<DragSample>& series,
                                   const SurfaceProfile& before, SurfaceProfile after, double bin,
                                   const SweptSection& section) {
  PlateDragMeasures out;
  out.drag = summarizeDrag(series, d.steadyFrom, d.steadyTo, d.yieldDistance);
  out.after = std::move(after);
  const SurfaceProfile& a = out.after;
  const bool counted = before.volume.size() == before.x.size() && a.x.size() == before.x.size();
  const double w0 = section.width, W = section.containerWidth;
  // phi_f counted: the same balance with the particle volume each section gained or lost,
  // counted from the particles (the pile ahead of the plate carries swept material out of
  // the sections behind it, which the surface alone reads as compaction)
  for (const auto& r : d.phiRanges) {
    double dh = 0.0, dv = 0.0;
    int n = 0;
    for (std::size_t i = 0; i < a.x.size() && i < before.x.size(); ++i) {
      const double rel = a.x[i] - section.x0;
      if (rel >= r[0] && rel <= r[1]) {
        dh += a.hFull[i] - before.hFull[i];
        if (counted) dv += a.volume[i] - before.volume[i];
        ++n;
      }
    }
    out.phiF.push_back(n ? volumeFractionAfterDrag(phi0, w0 * d.depth, W * dh / n) : 0.0);
    if (counted)  // dv over the range's length n bin: the particle area change
      out.phiFCounted.push_back(
          n ? volumeFractionAfterDragCounted(phi0, w0 * d.depth, W * dh / n, dv / (n * bin))
            : 0.0);
  }
  return out;
}

PlateDragMeasures measurePlateDrag(const PlateDragRun& run, double phi0) {
  const ParticleState& p = run.world->particles();
  const Aabb& container = run.scene.model->container;
  const SurfaceProfile& before = run.before;
  // the surface after on the bins of the one before, in the band the plate started in
  const Aabb wb0 = plateStartBounds(run);
  const double bin = before.x.size() > 1 ? before.x[1] - before.x[0] : 2.0 * p.meanDiameter();
  SurfaceProfile after = surfaceProfile(p, container, 0.5 * (wb0.lo.y() + wb0.hi.y()),
                                        0.5 * (wb0.hi.y() - wb0.lo.y()), bin);
  countParticleVolume(p, container, after);
  SweptSection section;
  section.x0 = run.state.x0;
  section.width = wb0.hi.y() - wb0.lo.y();
  section.containerWidth = container.hi.y() - container.lo.y();
  return measurePlateDrag(run.drag, phi0, run.series.samples(), before, std::move(after), bin,
                          section);
}

}  // namespace dem
