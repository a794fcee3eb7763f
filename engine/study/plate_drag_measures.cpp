// Phase 5 of the plate drag (study/plate_drag_phases.hpp): the paper's measures (§4) of the
// drag series and of the surface the drag left.
#include <cmath>
#include <cstddef>
#include <cstdio>
#include <limits>

#include "study/plate_drag_checks.hpp"
#include "study/plate_drag_phases.hpp"

namespace dem {

namespace {

std::string mm(double v) {
  char b[40];
  std::snprintf(b, sizeof b, "%.4g mm", v * 1e3);
  return b;
}

// "[a mm, b mm]"
std::string mmRange(double a, double b) {
  char t[80];
  std::snprintf(t, sizeof t, "[%.4g mm, %.4g mm]", a * 1e3, b * 1e3);
  return t;
}

// The force measures summarizeDrag cannot give, NaN with why: a window without samples, a
// spread of one, a ratio over 0, a yield window the series does not cover.
void markDragMeasures(const PlateDragSpec& d, const std::vector<DragSample>& series,
                      PlateDragMeasures& out) {
  DragSummary& s = out.drag;
  auto bad = [&](double& v, const char* key, const std::string& why) {
    v = kNaN;
    out.invalid[key] = why;
  };
  const std::string reach =
      series.empty() ? std::string("the series holds no sample")
                     : "the series' samples run from X = " + mm(series.front().X) + " to " +
                           mm(series.back().X);
  const std::string window = mmRange(d.steadyFrom, d.steadyTo);
  if (s.steadySamples == 0) {
    const std::string why = "no averaged sample in the steady window " + window + " (" + reach + ")";
    bad(s.meanDrag, "mean_drag_N", why);
    bad(s.sigmaDrag, "sigma_drag_N", why);
    bad(s.sigmaOverMean, "sigma_over_mean", why);
  } else if (s.steadySamples == 1) {
    const std::string why = "one averaged sample in the steady window " + window + ": no spread";
    bad(s.sigmaDrag, "sigma_drag_N", why);
    bad(s.sigmaOverMean, "sigma_over_mean", why);
  } else if (s.meanDrag == 0.0) {
    bad(s.sigmaOverMean, "sigma_over_mean", "<F_D> is 0: no ratio to it");
  }
  // the yield window [0, yield_distance]: F_max needs a sample in it, F_D at its end one
  // on either side of it
  const bool inWindow = !series.empty() && series.front().X <= d.yieldDistance;
  const bool beyond = !series.empty() && series.back().X > d.yieldDistance;
  if (!inWindow || !beyond) {
    const std::string why =
        !inWindow ? "no averaged sample at X <= the yield distance " + mm(d.yieldDistance) + " (" + reach + ")"
                  : "the series ends at X = " + mm(series.back().X) +
                        ", short of the yield distance " + mm(d.yieldDistance);
    bad(s.fmax, "fmax_N", why);
    bad(s.f10, "f10_N", why);
    bad(s.fmaxOverF10, "fmax_over_f10", why);
  } else if (s.f10 == 0.0) {
    bad(s.fmaxOverF10, "fmax_over_f10", "F_D at the yield distance is 0: no ratio to it");
  }
}

// phi_f of one range, or NaN with why in `invalid` under `key`
double phiOrWhy(double phi, int bins, double phi0, double bulk, const std::string& range,
                const std::string& key, std::map<std::string, std::string>& invalid) {
  auto g = [](double v) {
    char b[40];
    std::snprintf(b, sizeof b, "%.4g", v);
    return std::string(b);
  };
  std::string why;
  if (bins == 0) why = "no profile bin in the range " + range;
  else if (!std::isfinite(phi0)) why = "phi0 is n/a";
  else if (!(bulk > 0.0)) why = "the surface in the range " + range + " fell by more than the swept section is deep";
  else if (!(phi >= kMinPacking && phi <= kMaxPacking))
    why = "the surface balance gives " + g(phi) + " in the range " + range +
          ", not a packing fraction a bed can have (" + g(kMinPacking) + " to " + g(kMaxPacking) +
          "): the surface change there is not a steady trough's (a short drag, or the pile ahead of the plate)";
  if (why.empty()) return phi;
  invalid[key] = why;
  return kNaN;
}

}  // namespace

PlateDragMeasures measurePlateDrag(const PlateDragSpec& d, double phi0,
                                   const std::vector<DragSample>& series,
                                   const SurfaceProfile& before, SurfaceProfile after, double bin,
                                   const SweptSection& section) {
  PlateDragMeasures out;
  out.drag = summarizeDrag(series, d.steadyFrom, d.steadyTo, d.yieldDistance);
  markDragMeasures(d, series, out);
  out.after = std::move(after);
  const SurfaceProfile& a = out.after;
  const bool counted = before.volume.size() == before.x.size() && a.x.size() == before.x.size();
  const double w0 = section.width, W = section.containerWidth;
  // phi_f counted: the same balance with the particle volume each section gained or lost,
  // counted from the particles (the pile ahead of the plate carries swept material out of
  // the sections behind it, which the surface alone reads as compaction)
  for (std::size_t k = 0; k < d.phiRanges.size(); ++k) {
    const auto& r = d.phiRanges[k];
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
    const std::string range = mmRange(r[0], r[1]);
    const double sweptArea = w0 * d.depth, areaChange = n ? W * dh / n : 0.0;
    const double bulk = sweptArea + areaChange;
    const std::string K = std::to_string(k);
    out.phiF.push_back(phiOrWhy(n ? volumeFractionAfterDrag(phi0, sweptArea, areaChange) : kNaN,
                                n, phi0, bulk, range, "phi_f_" + K, out.invalid));
    if (counted)  // dv over the range's length n bin: the particle area change
      out.phiFCounted.push_back(phiOrWhy(
          n ? volumeFractionAfterDragCounted(phi0, sweptArea, areaChange, dv / (n * bin)) : kNaN,
          n, phi0, bulk, range, "phi_f_counted_" + K, out.invalid));
  }
  return out;
}

void takeMeasures(const PlateDragMeasures& m, PlateDragResult& res) {
  res.meanDrag = m.drag.meanDrag;
  res.sigmaDrag = m.drag.sigmaDrag;
  res.sigmaOverMean = m.drag.sigmaOverMean;
  res.fmax = m.drag.fmax;
  res.f10 = m.drag.f10;
  res.fmaxOverF10 = m.drag.fmaxOverF10;
  res.phiF = m.phiF;
  res.phiFCounted = m.phiFCounted;
  res.invalid.insert(m.invalid.begin(), m.invalid.end());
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
