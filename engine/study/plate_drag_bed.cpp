// The scenes of a plate drag and phase 1, its bed (study/plate_drag_phases.hpp).
#include <filesystem>

#include "io/binary_io.hpp"
#include "io/json.hpp"
#include "study/plate_drag_phases.hpp"

namespace dem {

namespace fs = std::filesystem;

namespace {

// The prepared bed of another folder (PlateDragOptions::bedDir): its packing from bed.json.
// With `fingerprint`, the bed must have been prepared for a bed of that fingerprint.
Result<RunReport> readBed(const std::string& dir, const std::string* fingerprint) {
  const std::string json = (fs::path(dir) / "bed.json").string();
  if (!fs::exists((fs::path(dir) / "bed.ckpt")))
    return Error{dir + ": no prepared bed (bed.ckpt) in this folder"};
  auto t = io::readFile(json);
  if (!t) return t.error();
  std::string fp;
  if (fingerprint && (!io::jsonValue(*t, "bed_fingerprint", fp) || fp != *fingerprint))
    return Error{json + ": bed_fingerprint: expected " + *fingerprint +
                 " (this scene's bed), got " + (fp.empty() ? std::string("none") : fp) +
                 ": the bed was prepared for another scene. A prepared bed serves the scenes that "
                 "differ from its own only in their tools and drag (the same bed, materials and "
                 "pairs, walls, gravity, effects, time step and neighbour settings)"};
  RunReport r;
  r.outDir = dir;
  r.phi0 = io::jsonNumber(*t, "phi0");
  r.coordination = io::jsonNumber(*t, "Z");
  r.surface = io::jsonNumber(*t, "surface_m");
  if (!io::jsonValue(*t, "engine_version", r.bedEngineVersion)) r.bedEngineVersion.clear();
  r.bedReused = true;
  return r;
}

}  // namespace

Scene plateDragScene(const Scene& scene, const Packing* k) {
  Scene out = scene;
  if (k) {
    FallingBedSpec& f = out.bed.falling;
    f.muS0 = k->muS0;
    f.muR0 = k->muR0;
    f.seed = k->seed;
    if (k->layers > 0) f.layers = k->layers;
    if (k->region) f.region = *k->region;
  }
  return out;
}

Scene plateDragBedScene(const Scene& scene) {
  Scene out = scene;
  auto m = std::make_shared<Model>(*scene.model);
  m->tools.clear();
  m->toolMeshes.clear();
  out.model = std::move(m);
  out.output.vtuInterval = 0.0;
  out.output.seriesInterval = 0.0;
  return out;
}

Result<RunReport> preparePlateDragBed(const Scene& scene, const PlateDragOptions& opt,
                                      const std::string& outDir) {
  RunOptions bo;
  bo.outDir = (fs::path(outDir) / "bed").string();
  bo.quiet = opt.quiet;
  bo.threads = opt.threads;
  bo.bedWallLimit = opt.wallLimit;
  if (opt.bedDir.empty()) return ensureBed(plateDragBedScene(scene), bo);
  // another run's bed; with bedDirSameScene it must be the one this scene would prepare
  const std::string sceneBed =
      opt.bedDirSameScene ? bedFingerprint(plateDragBedScene(scene)) : std::string();
  return readBed(opt.bedDir, opt.bedDirSameScene ? &sceneBed : nullptr);
}

}  // namespace dem
