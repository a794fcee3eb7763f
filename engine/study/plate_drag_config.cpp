// The plate_drag: and sweep: sections of a scene file (docs/config.md, "Plate drag").
// The rest of the file is the scene, read by loadModel.
#include <fstream>
#include <sstream>

#include "dem/tool.hpp"
#include "io/binary_io.hpp"
#include "io/yaml_reader.hpp"
#include "dem/studies/plate_drag.hpp"
#include "study/plate_drag_checks.hpp"

namespace dem {

namespace {

using io::Range;
using io::YamlMap;
using io::YamlValue;

// plate_drag.fields: the field probe (docs/fields.md). Lengths in D50 unless the key says mm.
FieldSpec parseFields(const YamlMap& f) {
  f.allowKeys({"rate", "section_every", "spacing_d50", "kernel", "width_d50", "phi_radius_d50",
               "band_from_d50", "flow_threshold", "window", "window_mm"});
  FieldSpec s;
  s.rate = f.number("rate", s.rate, Range::positive("Hz"));
  s.sectionEvery = int(f.integer("section_every", s.sectionEvery, Range::atLeast(0)));
  s.spacing = f.number("spacing_d50", s.spacing, Range::positive("D50"));
  if (auto k = f.find("kernel")) {
    const std::string v = k->asString();
    if (v == "gaussian") s.kernel = CgKernel::Gaussian;
    else if (v == "lucy") s.kernel = CgKernel::Lucy;
    else k->failExpected("gaussian or lucy");
  }
  s.width = f.number("width_d50", s.width, Range::positive("D50"));
  s.phiRadius = f.number("phi_radius_d50", s.phiRadius, Range::positive("D50"));
  s.bandFrom = f.number("band_from_d50", s.bandFrom, Range::nonNegative("D50"));
  s.flowThreshold = f.number("flow_threshold", s.flowThreshold, Range::between(0.0, 1.0, true, true));
  double div = 1.0;
  if (auto w = f.findLength("window", div)) {
    const auto win = w->asLengthRange(div);
    s.windowFrom = win[0];
    s.windowTo = win[1];
  }
  if (Status v = validateFieldSpec(s); !v) f.fail(v.error().message);
  return s;
}

// Where a value was written, "file:line: plate_drag.depth_mm", for the checks' messages.
PlateDragKeyOrigin originOf(const YamlValue& v, bool mm) {
  std::string w = v.where();
  if (w.size() >= 2 && w.compare(w.size() - 2, 2, ": ") == 0) w.resize(w.size() - 2);
  return {w, mm};
}

}  // namespace

void notePlateDragKeys(const YamlMap& d, PlateDragKeys& keys) {
  for (const char* k : {"depth", "distance", "steady_window", "yield_distance", "profile_bin"}) {
    double div = 1.0;
    if (auto v = d.findLength(k, div)) keys[k] = originOf(*v, div != 1.0);
  }
  for (const char* k : {"speed", "ramp_time", "average_rate", "relax_time"})
    if (auto v = d.find(k)) keys[k] = originOf(*v, false);
  double div = 1.0;
  if (auto r = d.findLength("phi_f_ranges", div)) {
    const auto list = r->asList();
    for (std::size_t k = 0; k < list.size(); ++k)
      keys["phi_f_ranges[" + std::to_string(k) + "]"] = originOf(list[k], div != 1.0);
  }
  if (auto f = d.find("fields"); f && f->isMap())
    if (auto w = f->asMap().findLength("window", div)) keys["fields.window"] = originOf(*w, div != 1.0);
}

namespace {

// The dragged tool's position in tools:, where the checks name the tool's placement.
void noteToolKey(const YamlMap& root, const std::string& tool, PlateDragKeys& keys) {
  auto tools = root.find("tools");
  if (!tools || !tools->isList()) return;
  for (const YamlValue& t : tools->asList()) {
    if (!t.isMap()) continue;
    const YamlMap m = t.asMap();
    auto name = m.find("name");
    if (!name || !name->isScalar() || name->node().Scalar() != tool) continue;
    double div = 1.0;
    auto p = m.findLength("position", div);
    keys["tool.position"] = p ? originOf(*p, div != 1.0) : originOf(t, false);
  }
}

void parseDrag(const YamlMap& d, PlateDragSpec& s) {
  d.allowKeys({"tool", "depth", "depth_mm", "speed", "ramp_time", "distance", "distance_mm",
               "relax_time", "steady_window", "steady_window_mm", "yield_distance",
               "yield_distance_mm", "average_rate", "phi_f_ranges", "phi_f_ranges_mm",
               "profile_bin", "profile_bin_mm", "checkpoint_interval", "fields"});
  s.tool = d.string("tool");
  s.depth = d.length("depth", Range::positive("m"));
  s.speed = d.number("speed", Range::positive("m/s"));
  s.rampTime = d.number("ramp_time", Range::nonNegative("s"));
  s.distance = d.length("distance", Range::positive("m"));
  s.relaxTime = d.number("relax_time", 0.0, Range::nonNegative("s"));
  double div = 1.0;
  auto w = d.findLength("steady_window", div);
  if (!w) d.fail("missing required key 'steady_window' (expected [from, to] in m, or steady_window_mm)");
  const auto win = w->asLengthRange(div);
  if (win[1] > s.distance * (1 + 1e-12))
    w->fail("the steady window ends beyond the drag distance " + std::to_string(s.distance) + " m");
  s.steadyFrom = win[0];
  s.steadyTo = win[1];
  s.yieldDistance = d.length("yield_distance", Range::positive("m"));
  if (s.yieldDistance > s.distance) d.fail("yield_distance: beyond the drag distance");
  s.averageRate = d.number("average_rate", 200.0, Range::positive("Hz"));
  auto r = d.findLength("phi_f_ranges", div);
  if (!r) d.fail("missing required key 'phi_f_ranges' (expected a list of [from, to] in m, or phi_f_ranges_mm)");
  for (const YamlValue& e : r->asList(1, "a list of [from, to] x ranges"))
    s.phiRanges.push_back(e.asLengthRange(div));
  if (auto b = d.optLength("profile_bin", Range::positive("m"))) s.profileBin = *b;
  s.checkpointInterval = d.number("checkpoint_interval", 0.0, Range::nonNegative("s"));
  if (auto f = d.find("fields")) s.fields = parseFields(f->asMap());
}

// A packing's own insertion region: {lo, hi} (m, or lo_mm, hi_mm), hi > lo, inside the scene's
// region's footprint in x and y (the container's checks were made on that one).
Aabb parseRegion(const YamlValue& at, const Aabb& sceneRegion) {
  const YamlMap r = at.asMap();
  r.allowKeys({"lo", "lo_mm", "hi", "hi_mm"});
  Aabb a{r.lengthVec3("lo"), r.lengthVec3("hi")};
  for (int c = 0; c < 3; ++c)
    if (!(a.hi[c] > a.lo[c])) at.failExpected("hi > lo in every component (x, y, z)");
  for (int c = 0; c < 2; ++c)
    if (a.lo[c] < sceneRegion.lo[c] || a.hi[c] > sceneRegion.hi[c])
      at.failExpected("a region within bed.falling.region's footprint in x and y");
  if (a.lo.z() < sceneRegion.lo.z())
    at.failExpected("a region no lower than bed.falling.region");
  return a;
}

void parseSweep(const YamlMap& sw, const Scene& scene, std::vector<Packing>& out) {
  sw.allowKeys({"packings"});
  for (const YamlValue& e : sw.require("packings", "a list of {mu_s0, mu_r0, seed}").asList(1)) {
    const YamlMap p = e.asMap();
    p.allowKeys({"mu_s0", "mu_r0", "seed", "layers", "region"});
    Packing k;
    k.muS0 = p.number("mu_s0", Range::nonNegative());
    k.muR0 = p.number("mu_r0", Range::nonNegative());
    k.seed = uint64_t(p.integer("seed", 1, Range::atLeast(0)));
    k.layers = int(p.integer("layers", 0, Range::between(1, 1000)));
    if (auto r = p.find("region")) k.region = parseRegion(*r, scene.bed.falling.region);
    out.push_back(k);
  }
}

}  // namespace

Result<PlateDragConfig> loadPlateDragConfig(const std::string& path) {
  PlateDragConfig cfg;
  cfg.file = path;
  auto scene = loadScene(path);
  if (!scene) return scene.error();
  cfg.scene = std::move(*scene);
  auto text = io::readFile(path);
  if (!text) return text.error();
  try {
    const YamlMap root = io::parseYaml(*text, path).asMap();
    const YamlMap drag = root.require("plate_drag", "the plate-drag section").asMap();
    parseDrag(drag, cfg.drag);
    notePlateDragKeys(drag, cfg.keys);
    noteToolKey(root, cfg.drag.tool, cfg.keys);
    if (auto sw = root.find("sweep")) parseSweep(sw->asMap(), cfg.scene, cfg.sweep);
    bool found = false;
    for (const ToolSpec& t : cfg.scene.model->tools) found |= t.name == cfg.drag.tool;
    if (!found)
      root.require("plate_drag", "").asMap().require("tool", "").fail(
          "no tool named '" + cfg.drag.tool + "' in the scene's tools: list");
    if (!cfg.scene.model->effects.tools)
      root.value().fail("plate_drag: the scene's effects must list 'tools'");
  } catch (const ErrorException& e) {
    return Error{e.what()};
  }
  // valid YAML, but can the drag give its measures? (issue 41)
  const PlateDragFindings found = checkPlateDragConfig(cfg);
  if (!found.ok()) return Error{found.message()};
  cfg.warnings = found.warnings;
  return cfg;
}

}  // namespace dem
