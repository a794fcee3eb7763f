// The plate-drag study (dem/studies/plate_drag.hpp): its config, one drag or a sweep with
// the results as dicts, and its cost estimate. Each call releases the GIL for its run.
#include <cmath>

#include "bindings.hpp"
#include "dem/studies/plate_drag.hpp"

namespace dem::python {

namespace {

// a measure that could not be computed is NaN in C++; None here, with its reason in "invalid"
py::object measure(double v) { return std::isfinite(v) ? py::object(py::float_(v)) : py::none(); }

py::dict resultDict(const PlateDragResult& r) {
  py::dict d;
  d["out_dir"] = r.outDir;
  d["already_finished"] = r.alreadyFinished;
  d["interrupted"] = r.interrupted;
  d["particles"] = r.particles;
  d["dt"] = r.dt;
  d["steps"] = r.steps;
  d["phi0"] = measure(r.phi0);
  d["Z"] = measure(r.Z);
  d["bed_engine_version"] = r.bedEngineVersion;
  d["mean_drag"] = measure(r.meanDrag);
  d["sigma_drag"] = measure(r.sigmaDrag);
  d["sigma_over_mean"] = measure(r.sigmaOverMean);
  d["fmax"] = measure(r.fmax);
  d["f10"] = measure(r.f10);
  d["fmax_over_f10"] = measure(r.fmaxOverF10);
  py::list phiF, phiFCounted;
  for (double v : r.phiF) phiF.append(measure(v));
  for (double v : r.phiFCounted) phiFCounted.append(measure(v));
  d["phi_f"] = phiF;
  d["phi_f_counted"] = phiFCounted;
  d["wall_time"] = r.wallTime;
  d["particle_steps_per_second"] = r.particleStepsPerSecond;
  d["particle_steps_per_cpu_second"] = r.particleStepsPerCpuSecond;
  d["threads"] = r.threads;
  d["steps_this_call"] = r.stepsThisCall;
  d["steps_begun_ahead"] = r.stepsBegunAhead;
  d["removed_for_insertion"] = r.removedForInsertion;
  d["drag_wall_time"] = r.dragWallTime;
  d["bed_wall_time"] = r.bedWallTime;
  d["max_overlap_over_d"] = measure(r.maxOverlapOverD);
  d["peak_memory_bytes"] = r.peakMemoryBytes;
  d["invalid"] = r.invalid;
  return d;
}

PlateDragOptions options(const std::string& outDir, bool resume, bool overwrite, int threads,
                         bool quiet, const std::string& bedDir, double wallLimit,
                         bool warningsAreErrors) {
  PlateDragOptions o;
  o.outDir = outDir;
  o.resume = resume;
  o.overwrite = overwrite;
  o.threads = threads;
  o.quiet = quiet;
  o.bedDir = bedDir;
  o.bedDirSameScene = !bedDir.empty();  // a tool variant through a saved bed of this scene
  o.wallLimit = wallLimit;
  o.warningsAreErrors = warningsAreErrors;
  return o;
}

}  // namespace

void bindStudies(py::module_& m) {
  py::class_<PlateDragSpec>(m, "PlateDragSpec", "The drag (dem::PlateDragSpec), SI: m, m/s, s.")
      .def(py::init<>())
      .def_readwrite("tool", &PlateDragSpec::tool)
      .def_readwrite("depth", &PlateDragSpec::depth)
      .def_readwrite("speed", &PlateDragSpec::speed)
      .def_readwrite("ramp_time", &PlateDragSpec::rampTime)
      .def_readwrite("distance", &PlateDragSpec::distance)
      .def_readwrite("relax_time", &PlateDragSpec::relaxTime)
      .def_readwrite("steady_from", &PlateDragSpec::steadyFrom)
      .def_readwrite("steady_to", &PlateDragSpec::steadyTo)
      .def_readwrite("yield_distance", &PlateDragSpec::yieldDistance)
      .def_readwrite("average_rate", &PlateDragSpec::averageRate)
      .def_readwrite("phi_ranges", &PlateDragSpec::phiRanges)
      .def_readwrite("profile_bin", &PlateDragSpec::profileBin)
      .def_readwrite("checkpoint_interval", &PlateDragSpec::checkpointInterval);

  py::class_<PlateDragConfig>(m, "PlateDragConfig",
      "A plate-drag scene (dem::PlateDragConfig): the scene, the drag and the sweep. Edits "
      "are not checked again: load_plate_drag_config checked the file's values.")
      .def_readonly("file", &PlateDragConfig::file)
      .def_readwrite("scene", &PlateDragConfig::scene)
      .def_readwrite("drag", &PlateDragConfig::drag)
      .def_property_readonly("sweep_size", [](const PlateDragConfig& c) { return c.sweep.size(); })
      .def_readonly("warnings", &PlateDragConfig::warnings);

  m.def("load_plate_drag_config", [](const std::string& path) {
    return unwrap(loadPlateDragConfig(path));
  }, py::arg("path"), "Reads a plate-drag scene (dem::loadPlateDragConfig); raises dem.Error "
     "with every refused key's file:line message.");
  m.def("run_plate_drag", [](const PlateDragConfig& cfg, const std::string& outDir, bool resume,
                             bool overwrite, int threads, bool quiet, const std::string& bedDir,
                             double wallLimit, bool warningsAreErrors) {
    const PlateDragOptions o = options(outDir, resume, overwrite, threads, quiet, bedDir,
                                       wallLimit, warningsAreErrors);
    Result<PlateDragResult> r = [&] {
      py::gil_scoped_release release;
      return runPlateDrag(cfg, o);
    }();
    return resultDict(unwrap(std::move(r)));
  }, py::arg("config"), py::arg("out_dir"), py::kw_only(), py::arg("resume") = true,
     py::arg("overwrite") = false, py::arg("threads") = 0, py::arg("quiet") = true,
     py::arg("bed_dir") = "", py::arg("wall_limit") = -1.0,
     py::arg("warnings_are_errors") = false,
     "One drag of the scene's packing (dem::runPlateDrag) into out_dir, with the GIL "
     "released; returns the summary as a dict (a measure that cannot be computed is None, "
     "its reason in summary['invalid']).");
  m.def("run_plate_drag_sweep", [](const PlateDragConfig& cfg, const std::string& outDir,
                                   bool resume, bool overwrite, int threads, bool quiet,
                                   const std::vector<int>& packings, bool collectOnly) {
    PlateDragOptions o = options(outDir, resume, overwrite, threads, quiet, "", -1.0, false);
    o.packings = packings;
    o.collectOnly = collectOnly;
    Result<SweepResult> r = [&] {
      py::gil_scoped_release release;
      return runPlateDragSweep(cfg, o);
    }();
    const SweepResult s = unwrap(std::move(r));
    py::dict d;
    py::list runs;
    for (const PlateDragResult& x : s.runs) runs.append(resultDict(x));
    d["runs"] = runs;
    d["interrupted"] = s.interrupted;
    d["missing"] = s.missing;
    d["phi_c"] = measure(s.phiC);
    d["phi_c_err"] = measure(s.phiCErr);
    d["phi_c_invalid"] = s.phiCInvalid;
    return d;
  }, py::arg("config"), py::arg("out_dir"), py::kw_only(), py::arg("resume") = true,
     py::arg("overwrite") = false, py::arg("threads") = 0, py::arg("quiet") = true,
     py::arg("packings") = std::vector<int>{}, py::arg("collect_only") = false);
  m.def("estimate_plate_drag", [](const PlateDragConfig& cfg, int threads,
                                  const std::string& bedDir) {
    Result<PlateDragEstimate> r = [&] {
      py::gil_scoped_release release;
      return estimatePlateDrag(cfg, threads, bedDir);
    }();
    const PlateDragEstimate e = unwrap(std::move(r));
    py::dict d;
    d["particles"] = e.particles;
    d["dt"] = e.dt;
    d["prepare_steps"] = e.prepareSteps;
    d["drag_steps"] = e.dragSteps;
    d["particle_steps"] = e.particleSteps;
    d["memory_bytes"] = e.memoryBytes;
    d["measured_particle_steps_per_second"] = e.measuredParticleStepsPerSecond;
    d["projected_seconds"] = e.projectedSeconds;
    d["calibration_particles"] = e.calibrationParticles;
    return d;
  }, py::arg("config"), py::arg("threads") = 0, py::arg("bed_dir") = "",
     "The plate drag's cost before running (dem::estimatePlateDrag; runs a short calibration).");
}

}  // namespace dem::python
