// Phase 6 of the plate drag (study/plate_drag_phases.hpp): the files a finished drag leaves,
// summary.json last, and the result read back from a finished run's summary.
#include <filesystem>

#include "dem/version.hpp"
#include "io/binary_io.hpp"
#include "io/json.hpp"
#include "study/plate_drag_phases.hpp"

namespace dem {

namespace fs = std::filesystem;

namespace {

// summary.json: the keys docs/config.md lists ("Outputs of one drag"), which the sweep and the
// accuracy study read back
std::string summaryJson(const PlateDragRun& run, const PlateDragResult& res,
                        const PlateDragMeasures& measures, const std::string& bedFolder) {
  const PlateDragSpec& d = run.drag;
  const Model& m = *run.scene.model;
  const FallingBedSpec& bed = run.scene.bed.falling;
  io::JsonWriter j;
  // the builds that ran the drag and prepared its bed (dem/version.hpp)
  j.string("engine_version", sourceVersion());
  j.string("bed_engine_version", res.bedEngineVersion.empty() ? "not recorded" : res.bedEngineVersion);
  j.integer("particles", res.particles);
  j.number("dt_s", res.dt);
  j.string("pair_results", pairResultPrecisionName(m.precision.resolvedPairResults()));
  j.integer("steps", res.steps);
  j.number("phi0", res.phi0);
  j.number("Z", res.Z);
  j.number("mean_drag_N", res.meanDrag);
  j.number("sigma_drag_N", res.sigmaDrag);
  j.number("sigma_over_mean", res.sigmaOverMean);
  j.number("fmax_N", res.fmax);
  j.number("f10_N", res.f10);
  j.number("fmax_over_f10", res.fmaxOverF10);
  j.numbers("steady_window_m", {d.steadyFrom, d.steadyTo});
  j.numbers("phi_f", res.phiF);
  for (std::size_t k = 0; k < res.phiF.size(); ++k)
    j.number(("phi_f_" + std::to_string(k)).c_str(), res.phiF[k]);
  if (!res.phiFCounted.empty()) {  // absent where the run resumed from older files
    j.numbers("phi_f_counted", res.phiFCounted);
    for (std::size_t k = 0; k < res.phiFCounted.size(); ++k)
      j.number(("phi_f_counted_" + std::to_string(k)).c_str(), res.phiFCounted[k]);
  }
  j.number("wall_time_s", res.wallTime);
  j.number("particle_steps_per_s", res.particleStepsPerSecond);
  j.number("particle_steps_per_cpu_s", res.particleStepsPerCpuSecond);
  j.integer("threads", res.threads);
  j.integer("drag_steps_this_call", res.stepsThisCall);
  j.integer("drag_steps_begun_ahead", res.stepsBegunAhead);
  j.number("yield_distance_m", d.yieldDistance);
  j.number("tip_depth_m", d.depth);
  j.number("speed_m_per_s", d.speed);
  j.number("mu_s0", bed.muS0);
  j.number("mu_r0", bed.muR0);
  j.integer("layers", bed.layers);
  {
    const Aabb& r = bed.region;
    j.numbers("bed_region_m", {r.lo.x(), r.lo.y(), r.lo.z(), r.hi.x(), r.hi.y(), r.hi.z()});
  }
  j.integer("removed_for_insertion", res.removedForInsertion);
  j.integer("steady_samples", measures.drag.steadySamples);
  if (run.probe) {  // the window-averaged shear band (analysis/shear_band.hpp); NaN: none found
    const ShearBand& b = run.probe->windowBand();
    j.boolean("shear_band_found", b.found);
    j.number("shear_band_position_m", b.position);
    j.number("shear_band_fwhm_m", b.fwhm);
    j.number("shear_band_fwhm_d50", b.fwhmD50);
    j.number("shear_band_phi_local", b.phiBand);
    j.number("flow_region_extent_m", b.flowExtent);
  }
  std::vector<double> ranges;
  for (const auto& r : d.phiRanges) ranges.insert(ranges.end(), {r[0], r[1]});
  j.numbers("phi_f_ranges_m", ranges);
  // cost and resolution (the accuracy study, docs/accuracy.md)
  j.number("max_overlap_over_d", res.maxOverlapOverD);
  j.number("peak_memory_bytes", res.peakMemoryBytes);
  j.number("drag_wall_time_s", res.dragWallTime);
  j.number("bed_wall_time_s", res.bedWallTime);
  // false: resumed from a checkpoint that did not record the earlier calls' wall time, so
  // wall_time_s and drag_wall_time_s cover the last call only
  j.boolean("wall_time_covers_all_calls", run.stepping.wallBefore >= 0.0);
  j.string("bed_folder", bedFolder);
  return j.text();
}

}  // namespace

Status writePlateDragOutputs(const PlateDragRun& run, const PlateDragResult& result,
                             const PlateDragMeasures& measures, const std::string& bedFolder) {
  if (Status s = io::writeFileAtomic(run.file("drag.csv"), dragCsv(run.series.samples())); !s)
    return s;
  if (Status s = io::writeFileAtomic(run.file("surface_after.csv"), profileCsv(measures.after)); !s)
    return s;
  if (Status s = io::writeFileAtomic(run.file("summary.json"),
                                     summaryJson(run, result, measures, bedFolder));
      !s)
    return s;
  std::error_code ec;
  fs::remove(run.file("drag.ckpt"), ec);
  fs::remove(run.file("drag_state.json"), ec);
  return {};
}

PlateDragResult readFinishedPlateDrag(const std::string& summaryPath, const PlateDragSpec& d) {
  PlateDragResult res;
  auto t = io::readFile(summaryPath);
  if (!t) return res;
  res.phi0 = io::jsonNumber(*t, "phi0");
  res.Z = io::jsonNumber(*t, "Z");
  res.meanDrag = io::jsonNumber(*t, "mean_drag_N");
  res.sigmaOverMean = io::jsonNumber(*t, "sigma_over_mean");
  res.fmaxOverF10 = io::jsonNumber(*t, "fmax_over_f10");
  for (std::size_t k = 0; k < d.phiRanges.size(); ++k)
    res.phiF.push_back(io::jsonNumber(*t, "phi_f_" + std::to_string(k)));
  if (t->find("\"phi_f_counted_0\"") != std::string::npos)
    for (std::size_t k = 0; k < d.phiRanges.size(); ++k)
      res.phiFCounted.push_back(io::jsonNumber(*t, "phi_f_counted_" + std::to_string(k)));
  res.particles = int64_t(io::jsonNumber(*t, "particles"));
  res.sigmaDrag = io::jsonNumber(*t, "sigma_drag_N");
  res.wallTime = io::jsonNumber(*t, "wall_time_s");
  res.particleStepsPerSecond = io::jsonNumber(*t, "particle_steps_per_s");
  if (t->find("\"particle_steps_per_cpu_s\"") != std::string::npos) {
    res.particleStepsPerCpuSecond = io::jsonNumber(*t, "particle_steps_per_cpu_s");
    res.threads = int(io::jsonNumber(*t, "threads"));
  }
  res.maxOverlapOverD = io::jsonNumber(*t, "max_overlap_over_d");
  res.peakMemoryBytes = io::jsonNumber(*t, "peak_memory_bytes");
  res.dragWallTime = io::jsonNumber(*t, "drag_wall_time_s");
  return res;
}

}  // namespace dem
