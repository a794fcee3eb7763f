// Phase 6 of the plate drag (study/plate_drag_phases.hpp): the files a finished drag leaves,
// summary.json last, and the result read back from a finished run's summary.
#include <cmath>
#include <filesystem>
#include <limits>
#include <map>

#include "dem/version.hpp"
#include "io/binary_io.hpp"
#include "io/json.hpp"
#include "study/plate_drag_phases.hpp"

namespace dem {

namespace fs = std::filesystem;

namespace {

using Reasons = std::map<std::string, std::string>;

// The shear band's measures that the probe found no value for (NaN), with why.
Reasons shearBandReasons(const ShearBand& b) {
  Reasons r;
  const std::string none =
      "no shear band in the window-averaged shear-rate profile: no peak with both half-maximum "
      "crossings inside the search range (docs/fields.md)";
  for (const char* k : {"shear_band_position_m", "shear_band_fwhm_m", "shear_band_fwhm_d50"})
    r[k] = b.found ? "the band's half-maximum crossings were not both found" : none;
  r["shear_band_phi_local"] = b.found ? "no phi_local sample inside the band" : none;
  r["flow_region_extent_m"] =
      "|v|/V does not fall below fields.flow_threshold inside the profile, or there is no speed profile";
  return r;
}

// Writes summary.json's measures: a number, or null with <key>_invalid_reason beside it.
class SummaryWriter {
 public:
  SummaryWriter(io::JsonWriter& j, const Reasons& a, const Reasons& b) : j_(j), a_(a), b_(b) {}
  void measure(const std::string& key, double v) {
    j_.number(key.c_str(), v);
    if (!std::isfinite(v)) reason(key);
  }
  void measures(const std::string& key, const std::vector<double>& v) {
    j_.numbers(key.c_str(), v);
    for (double x : v)
      if (!std::isfinite(x)) return reason(key);
  }
  Reasons extra;  // reasons the writer itself knows (the shear band's)

 private:
  void reason(const std::string& key) {
    std::string why = "not computed";
    for (const Reasons* r : std::initializer_list<const Reasons*>{&a_, &b_, &extra})
      if (auto it = r->find(key); it != r->end()) {
        why = it->second;
        break;
      }
    j_.string((key + "_invalid_reason").c_str(), why);
  }
  io::JsonWriter& j_;
  const Reasons &a_, &b_;
};

}  // namespace

// summary.json: the keys docs/config.md lists ("Outputs of one drag"), which the sweep and the
// accuracy study read back
std::string plateDragSummaryJson(const PlateDragRun& run, const PlateDragResult& res,
                                 const PlateDragMeasures& measures, const std::string& bedFolder) {
  const PlateDragSpec& d = run.drag;
  const Model& m = *run.scene.model;
  const FallingBedSpec& bed = run.scene.bed.falling;
  io::JsonWriter j;
  SummaryWriter w(j, res.invalid, measures.invalid);
  // the builds that ran the drag and prepared its bed (dem/version.hpp)
  j.string("engine_version", sourceVersion());
  j.string("bed_engine_version", res.bedEngineVersion.empty() ? "not recorded" : res.bedEngineVersion);
  j.integer("particles", res.particles);
  j.number("dt_s", res.dt);
  j.string("pair_results", pairResultPrecisionName(m.precision.resolvedPairResults()));
  j.integer("steps", res.steps);
  w.measure("phi0", res.phi0);
  w.measure("Z", res.Z);
  w.measure("mean_drag_N", res.meanDrag);
  w.measure("sigma_drag_N", res.sigmaDrag);
  w.measure("sigma_over_mean", res.sigmaOverMean);
  w.measure("fmax_N", res.fmax);
  w.measure("f10_N", res.f10);
  w.measure("fmax_over_f10", res.fmaxOverF10);
  j.numbers("steady_window_m", {d.steadyFrom, d.steadyTo});
  j.numbers("phi_f", res.phiF);
  for (std::size_t k = 0; k < res.phiF.size(); ++k) w.measure("phi_f_" + std::to_string(k), res.phiF[k]);
  if (!res.phiFCounted.empty()) {  // absent where the run resumed from older files
    j.numbers("phi_f_counted", res.phiFCounted);
    for (std::size_t k = 0; k < res.phiFCounted.size(); ++k)
      w.measure("phi_f_counted_" + std::to_string(k), res.phiFCounted[k]);
  }
  j.number("wall_time_s", res.wallTime);
  w.measure("particle_steps_per_s", res.particleStepsPerSecond);
  w.measure("particle_steps_per_cpu_s", res.particleStepsPerCpuSecond);
  j.integer("threads", res.threads);
  j.integer("drag_steps_this_call", res.stepsThisCall);
  j.integer("drag_steps_begun_ahead", res.stepsBegunAhead);
  j.number("yield_distance_m", d.yieldDistance);
  j.number("tip_depth_m", d.depth);
  j.number("speed_m_per_s", d.speed);
  // the falling bed's settings; a bed read from a file has none
  const bool falling = run.scene.bed.source == BedSpec::Source::Falling;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  for (const char* k : {"mu_s0", "mu_r0", "layers", "bed_region_m"})
    w.extra[k] = "the bed is not a falling bed (bed.file): it has no packing friction, layers or insertion region";
  w.measure("mu_s0", falling ? bed.muS0 : nan);
  w.measure("mu_r0", falling ? bed.muR0 : nan);
  w.measure("layers", falling ? double(bed.layers) : nan);
  {
    const Aabb& r = bed.region;
    const std::vector<double> region = {r.lo.x(), r.lo.y(), r.lo.z(), r.hi.x(), r.hi.y(), r.hi.z()};
    w.measures("bed_region_m", falling ? region : std::vector<double>(6, nan));
  }
  j.integer("removed_for_insertion", res.removedForInsertion);
  j.integer("steady_samples", measures.drag.steadySamples);
  if (run.probe) {  // the window-averaged shear band (analysis/shear_band.hpp); NaN: none found
    const ShearBand& b = run.probe->windowBand();
    for (const auto& [k, why] : shearBandReasons(b)) w.extra[k] = why;
    j.boolean("shear_band_found", b.found);
    w.measure("shear_band_position_m", b.position);
    w.measure("shear_band_fwhm_m", b.fwhm);
    w.measure("shear_band_fwhm_d50", b.fwhmD50);
    w.measure("shear_band_phi_local", b.phiBand);
    w.measure("flow_region_extent_m", b.flowExtent);
  }
  std::vector<double> ranges;
  for (const auto& r : d.phiRanges) ranges.insert(ranges.end(), {r[0], r[1]});
  j.numbers("phi_f_ranges_m", ranges);
  // cost and resolution (the accuracy study, docs/accuracy.md)
  w.measure("max_overlap_over_d", res.maxOverlapOverD);
  w.measure("peak_memory_bytes", res.peakMemoryBytes);
  j.number("drag_wall_time_s", res.dragWallTime);
  j.number("bed_wall_time_s", res.bedWallTime);
  // false: resumed from a checkpoint that did not record the earlier calls' wall time, so
  // wall_time_s and drag_wall_time_s cover the last call only
  j.boolean("wall_time_covers_all_calls", run.stepping.wallBefore >= 0.0);
  j.string("bed_folder", bedFolder);
  return j.text();
}

Status writePlateDragOutputs(const PlateDragRun& run, const PlateDragResult& result,
                             const PlateDragMeasures& measures, const std::string& bedFolder) {
  if (Status s = io::writeFileAtomic(run.file("drag.csv"), dragCsv(run.series.samples())); !s)
    return s;
  if (Status s = io::writeFileAtomic(run.file("surface_after.csv"), profileCsv(measures.after)); !s)
    return s;
  if (Status s = io::writeFileAtomic(run.file("summary.json"),
                                     plateDragSummaryJson(run, result, measures, bedFolder));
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
  // the reasons beside the measures that are null (NaN above)
  const std::string tail = "_invalid_reason";
  std::size_t at = 0;
  while ((at = t->find(tail + "\": ", at)) != std::string::npos) {
    const std::size_t open = t->rfind('"', at);
    const std::string key = t->substr(open + 1, at - open - 1);
    std::string why;
    if (io::jsonValue(*t, key + tail, why)) res.invalid[key] = why;
    at += tail.size();
  }
  return res;
}

}  // namespace dem
