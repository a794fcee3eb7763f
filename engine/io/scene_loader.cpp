// The YAML scene loader: loadScene / loadModel and their FromString forms (dem/scene.hpp,
// dem/model.hpp). The schema, its
// units and its defaults are documented key by key in docs/config.md; this file is the only
// place that reads it. Every key is checked (unknown keys, types, ranges, units) with the
// file, line and key path in the message, then Model::validate() checks the whole.
#include <algorithm>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>

#include "dem/model.hpp"
#include "dem/scene.hpp"
#include "io/mesh/mesh_loader.hpp"
#include "io/tool_config.hpp"
#include "io/yaml_reader.hpp"

namespace dem {

namespace {

using io::Range;
using io::YamlMap;
using io::YamlValue;

// Effect names, in the order of EffectSet.
constexpr const char* kEffectNames[] = {"gravity", "rotation", "friction", "rolling", "walls",
                                        "tools"};

// Resolves a material name written at v; fails naming the known materials.
int materialIndex(const Model& m, const YamlValue& v) {
  const std::string name = v.asString();
  const int i = m.materials.find(name);
  if (i >= 0) return i;
  std::string list;
  for (std::size_t k = 0; k < m.materials.size(); ++k)
    list += (list.empty() ? "" : ", ") + m.materials.material(int(k)).name;
  v.failExpected("the name of a material listed under 'materials' (" + list + ")");
}

// A material that particles are made of (it has a density).
int particleMaterial(const Model& m, const YamlValue& v) {
  const int i = materialIndex(m, v);
  if (!(m.materials.material(i).density > 0.0))
    v.fail("expected a particle material (one with a density), got '" + v.asString() +
           "', which has no density (a wall or tool material)");
  return i;
}

void readMaterials(Model& m, const YamlMap& root) {
  const YamlValue list = root.require("materials", "a list of {name, density} maps");
  for (const YamlValue& item : list.asList(1, "a non-empty list of {name, density} maps")) {
    const YamlMap mm = item.asMap();
    mm.allowKeys({"name", "density"});
    Material mat;
    mat.name = mm.string("name");
    if (m.materials.find(mat.name) >= 0)
      mm.require("name", "").fail("duplicate material name '" + mat.name + "'");
    // a density makes it a particle material; none makes it a wall or tool material
    mat.density = mm.optNumber("density", Range::positive("kg/m^3")).value_or(0.0);
    m.materials.add(mat);
  }
}

void readEffects(Model& m, const YamlMap& root, YamlValue& effectsAt) {
  effectsAt = root.require("effects", "a list of effect names (gravity, rotation, friction, "
                                      "rolling, walls), possibly empty []");
  bool* flags[] = {&m.effects.gravity, &m.effects.rotation, &m.effects.friction,
                   &m.effects.rolling, &m.effects.walls,    &m.effects.tools};
  for (const YamlValue& e : effectsAt.asList(0, "a list of effect names")) {
    const std::string name = e.asString();
    const auto* it = std::find_if(std::begin(kEffectNames), std::end(kEffectNames),
                                  [&](const char* n) { return name == n; });
    if (it == std::end(kEffectNames))
      e.failExpected("one of gravity, rotation, friction, rolling, walls, tools");
    bool& flag = *flags[it - std::begin(kEffectNames)];
    if (flag) e.fail("effect '" + name + "' is listed twice");
    flag = true;
  }
  if (m.effects.rolling && !m.effects.rotation)
    effectsAt.fail("'rolling' needs 'rotation' (rolling resistance acts on the spin); add "
                   "rotation to effects");
}

void readInteractions(Model& m, const YamlMap& root) {
  const YamlValue list = root.require("interactions", "a list of pair rows {pair, kn, kt, e, "
                                                      "mu_s, mu_r}");
  const bool needKt = m.effects.friction || m.effects.rolling;
  for (const YamlValue& row : list.asList(1, "a non-empty list of pair rows")) {
    const YamlMap r = row.asMap();
    r.allowKeys({"pair", "kn", "kt", "e", "mu_s", "mu_r"});
    const YamlValue pairAt = r.require("pair", "a list of two material names [a, b]");
    const std::vector<YamlValue> names = pairAt.asList(2, "a list of two material names [a, b]");
    if (names.size() != 2) pairAt.failExpected("a list of two material names [a, b]");
    const int a = materialIndex(m, names[0]), b = materialIndex(m, names[1]);
    if (m.materials.material(a).density <= 0.0 && m.materials.material(b).density <= 0.0)
      pairAt.fail("neither '" + names[0].asString() + "' nor '" + names[1].asString() +
                  "' has a density, so they never touch (walls and tools are not integrated); "
                  "expected a pair with at least one particle material");
    if (m.materials.pair(a, b).defined)
      pairAt.fail("duplicate row for pair [" + names[0].asString() + ", " + names[1].asString() +
                  "]");
    PairParams p;
    p.kn = r.number("kn", Range::positive("N/m"));
    p.kt = r.number("kt", needKt ? Range::positive("N/m") : Range::nonNegative("N/m"));
    p.e = r.number("e", Range::between(0.0, 1.0, true, false));
    p.muS = r.number("mu_s", Range::nonNegative());
    p.muR = r.number("mu_r", Range::nonNegative());
    m.materials.setPair(a, b, p);
  }
  // particle materials can all touch each other: every such pair needs its row
  const int n = int(m.materials.size());
  for (int a = 0; a < n; ++a)
    for (int b = a; b < n; ++b)
      if (m.materials.material(a).density > 0.0 && m.materials.material(b).density > 0.0 &&
          !m.materials.pair(a, b).defined)
        list.fail("missing row for pair [" + m.materials.material(a).name + ", " +
                  m.materials.material(b).name +
                  "] (both are particle materials, so they can touch); expected a row "
                  "{pair: [" + m.materials.material(a).name + ", " +
                  m.materials.material(b).name + "], kn, kt, e, mu_s, mu_r}");
}

// "x-" -> wall on the low x face, normal +x (into the box)
bool faceWall(const std::string& f, const Aabb& box, Wall& w) {
  if (f.size() != 2 || (f[0] != 'x' && f[0] != 'y' && f[0] != 'z') ||
      (f[1] != '-' && f[1] != '+'))
    return false;
  const int axis = f[0] - 'x';
  const bool low = f[1] == '-';
  w.name = f;
  w.normal = Vec3::Zero();
  w.normal[axis] = low ? 1.0 : -1.0;
  w.point = low ? box.lo : box.hi;
  return true;
}

Vec3 checkedHi(const YamlMap& box, const Vec3& lo, const Vec3& hi) {
  for (int c = 0; c < 3; ++c)
    if (!(hi[c] > lo[c])) {
      double div = 1.0;
      box.findLength("hi", div)->failExpected("hi > lo in every component (x, y, z)");
    }
  return hi;
}

void readContainer(Model& m, const YamlMap& root, const YamlValue& effectsAt,
                   bool& haveContainer) {
  auto c = root.find("container");
  haveContainer = c.has_value();
  if (!c) {
    if (m.effects.walls)
      effectsAt.fail("'walls' needs a 'container' with faces and a material; add a container "
                     "or remove 'walls'");
    return;
  }
  const YamlMap box = c->asMap();
  box.allowKeys({"lo", "lo_mm", "hi", "hi_mm", "faces", "material"});
  m.container.lo = box.lengthVec3("lo");
  m.container.hi = checkedHi(box, m.container.lo, box.lengthVec3("hi"));
  const YamlValue faces = box.require("faces", "a list of faces among x-, x+, y-, y+, z-, z+");
  const std::vector<YamlValue> list = faces.asList(0, "a list of faces among x-, x+, y-, y+, z-, z+");
  if (!list.empty() && !m.effects.walls)
    faces.fail("walls are listed but 'walls' is not in effects, so they would be ignored; "
               "expected faces: [] or 'walls' in effects");
  if (list.empty() && m.effects.walls)
    faces.failExpected("at least one face (x-, x+, y-, y+, z-, z+) because 'walls' is in effects");
  int material = -1;
  if (!list.empty()) material = materialIndex(m, box.require("material", "a material name"));
  else if (auto mat = box.find("material")) material = materialIndex(m, *mat);
  for (const YamlValue& f : list) {
    Wall w;
    if (!faceWall(f.asString(), m.container, w)) f.failExpected("one of x-, x+, y-, y+, z-, z+");
    for (const Wall& other : m.walls)
      if (other.name == w.name) f.fail("face '" + w.name + "' is listed twice");
    w.material = material;
    m.walls.push_back(w);
  }
  // every particle material can touch the walls: each needs its row with the wall material
  for (int a = 0; a < int(m.materials.size()) && !list.empty(); ++a)
    if (m.materials.material(a).density > 0.0 && !m.materials.pair(a, material).defined)
      box.require("material", "").fail(
          "no interactions row for pair [" + m.materials.material(a).name + ", " +
          m.materials.material(material).name + "], which the walls need; expected a row "
          "{pair: [" + m.materials.material(a).name + ", " + m.materials.material(material).name +
          "], kn, kt, e, mu_s, mu_r}");
}

SizeDistribution readSizes(const YamlMap& falling) {
  const YamlMap sizes = falling.require("sizes", "a map with one of uniform, fixed, table").asMap();
  sizes.allowKeys({"uniform", "fixed", "table", "table_mm"});
  SizeDistribution d;
  const std::string tableKey = sizes.has("table_mm") ? "table_mm" : "table";
  if (sizes.has("table") && sizes.has("table_mm"))
    sizes.find("table_mm")->fail("inconsistent units: both 'table' (m) and 'table_mm' (mm) are "
                                 "given; expected only one of them");
  const std::string kind = sizes.exactlyOne({"uniform", "fixed", tableKey.c_str()});
  if (kind == "uniform") {
    const YamlMap u = sizes.find("uniform")->asMap();
    u.allowKeys({"d_min", "d_min_mm", "d_max", "d_max_mm"});
    d.kind = SizeDistribution::Kind::Uniform;
    d.dMin = u.length("d_min", Range::positive());
    d.dMax = u.length("d_max", Range::positive());
    if (d.dMax < d.dMin) {
      double div = 1.0;
      u.findLength("d_max", div)->failExpected("d_max >= d_min");
    }
  } else if (kind == "fixed") {
    const YamlMap f = sizes.find("fixed")->asMap();
    f.allowKeys({"d", "d_mm"});
    d.kind = SizeDistribution::Kind::Fixed;
    d.dMin = d.dMax = f.length("d", Range::positive());
  } else {
    // rows [d, F]: d ascending (m, or mm under table_mm), F cumulative number fraction 0 -> 1
    const YamlValue t = *sizes.find(kind);
    const double div = kind == "table_mm" ? 1000.0 : 1.0;
    const std::string unit = div == 1.0 ? "m" : "mm";
    d.kind = SizeDistribution::Kind::Table;
    const std::string rowsExpected = "a list of at least 2 rows [d (" + unit + "), F]";
    for (const YamlValue& row : t.asList(2, rowsExpected)) {
      const std::vector<YamlValue> cells = row.asList(2, "a row [d (" + unit + "), F]");
      if (cells.size() != 2) row.failExpected("a row [d (" + unit + "), F]");
      const double dd = cells[0].asScaled(div, Range::positive("m"));
      const double ff = cells[1].asDouble(Range::between(0.0, 1.0));
      if (!d.tableD.empty() && !(dd > d.tableD.back()))
        cells[0].failExpected("a diameter larger than the previous row's (d ascending)");
      if (!d.tableF.empty() && ff < d.tableF.back())
        cells[1].failExpected("a fraction >= the previous row's (F ascending)");
      if (d.tableF.empty() && ff != 0.0)
        cells[1].failExpected("0 in the first row (F is the cumulative fraction, from 0 to 1)");
      d.tableD.push_back(dd);
      d.tableF.push_back(ff);
    }
    if (d.tableF.back() != 1.0)
      t.asList().back().asList()[1].failExpected(
          "1 in the last row (F is the cumulative fraction, from 0 to 1)");
    d.dMin = d.tableD.front();
    d.dMax = d.tableD.back();
  }
  return d;
}

void readFallingBed(const Model& m, FallingBedSpec& s, const YamlValue& at,
                    const YamlValue& effectsAt, bool haveContainer) {
  const YamlMap f = at.asMap();
  f.allowKeys({"count", "region", "sizes", "material", "seed", "initial_speed", "mu_s0", "mu_r0",
               "settle_time", "relax_kinetic", "max_relax_time", "checkpoint_interval",
               "layers"});
  if (!m.effects.gravity)
    effectsAt.fail("bed.falling needs 'gravity' in effects (the falling method settles the bed "
                   "under gravity)");
  s.count = f.integer("count", Range::atLeast(1));
  const YamlValue regionAt = f.require("region", "a map {lo, hi} (m, or lo_mm, hi_mm)");
  const YamlMap region = regionAt.asMap();
  region.allowKeys({"lo", "lo_mm", "hi", "hi_mm"});
  s.region.lo = region.lengthVec3("lo");
  s.region.hi = checkedHi(region, s.region.lo, region.lengthVec3("hi"));
  if (haveContainer) {
    // inside the container; above its top only when the top is open (particles pour in)
    const bool openTop = std::none_of(m.walls.begin(), m.walls.end(),
                                      [](const Wall& w) { return w.name == "z+"; });
    Aabb box = m.container;
    if (openTop) box.hi.z() = std::numeric_limits<double>::infinity();
    if (!(box.contains(s.region.lo) && box.contains(s.region.hi)))
      regionAt.failExpected(openTop ? "a region inside the container's footprint and above its "
                                      "floor (container lo, hi are the bounds; the top is open)"
                                    : "a region inside the container (container lo, hi are "
                                      "the bounds)");
  }
  s.sizes = readSizes(f);
  for (int c = 0; c < 3; ++c)
    if (s.region.size()[c] < s.sizes.maxDiameter())
      regionAt.failExpected("a region at least one largest diameter (" +
                            std::to_string(s.sizes.maxDiameter()) + " m) wide in x, y and z");
  s.material = particleMaterial(m, f.require("material", "a particle material name"));
  s.seed = uint64_t(f.integer("seed", Range::atLeast(0)));
  s.initialSpeed = f.number("initial_speed", Range::nonNegative("m/s"));
  s.muS0 = f.number("mu_s0", Range::nonNegative());
  s.muR0 = f.number("mu_r0", Range::nonNegative());
  s.settleTime = f.number("settle_time", Range::nonNegative("s"));
  s.relaxKinetic = f.number("relax_kinetic", Range::positive("J per particle"));
  s.maxRelaxTime = f.number("max_relax_time", Range::nonNegative("s"));
  s.checkpointInterval = f.number("checkpoint_interval", 0.0, Range::nonNegative("s"));
  s.layers = int(f.integer("layers", 1, Range::between(1, 1000)));
}

void readBed(const Model& m, BedSpec& out, const YamlMap& root, const YamlValue& effectsAt,
             bool haveContainer, const std::filesystem::path& baseDir) {
  auto b = root.find("bed");
  if (!b) return;
  const YamlMap bed = b->asMap();
  bed.allowKeys({"falling", "file"});
  const std::string kind = bed.exactlyOne({"falling", "file"});
  if (kind == "falling") {
    out.source = BedSpec::Source::Falling;
    readFallingBed(m, out.falling, *bed.find("falling"), effectsAt, haveContainer);
    return;
  }
  out.source = BedSpec::Source::File;
  const YamlMap f = bed.find("file")->asMap();
  f.allowKeys({"path", "material"});
  // relative paths are relative to the YAML file's folder, so a scene and its bed travel together
  const std::filesystem::path p = f.string("path");
  out.file.path = (p.is_absolute() ? p : baseDir / p).lexically_normal().string();
  if (auto mat = f.find("material")) out.file.material = particleMaterial(m, *mat);
}

void readTimeStep(Model& m, const YamlMap& root) {
  const YamlMap t = root.require("time_step", "a map with dt or fraction_of_contact_time").asMap();
  t.allowKeys({"dt", "fraction_of_contact_time"});
  if (t.exactlyOne({"dt", "fraction_of_contact_time"}) == "dt")
    m.timeStep.dt = t.number("dt", Range::positive("s"));
  else
    m.timeStep.fractionOfContactTime =
        t.number("fraction_of_contact_time", Range::between(0.0, 1.0, true, false));
}

void readNeighbor(Model& m, const YamlMap& root) {
  auto n = root.find("neighbor");
  if (!n) return;
  const YamlMap nb = n->asMap();
  nb.allowKeys({"skin", "skin_mm", "skin_fraction", "sort_every"});
  m.neighbor.skin = nb.optLength("skin", Range::positive()).value_or(m.neighbor.skin);
  m.neighbor.skinFraction = nb.number("skin_fraction", m.neighbor.skinFraction, Range::positive());
  m.neighbor.sortEvery =
      int(nb.integer("sort_every", m.neighbor.sortEvery, Range::between(0, 1e9)));
}

void readPrecision(Model& m, const YamlMap& root) {
  auto pr = root.find("precision");
  if (!pr) return;
  const YamlMap p = pr->asMap();
  p.allowKeys({"pair_results"});
  if (auto v = p.find("pair_results")) {
    const std::string s = v->asString();
    if (s == "single")
      m.precision.pairResults = PairResultPrecision::Single;
    else if (s == "double")
      m.precision.pairResults = PairResultPrecision::Double;
    else
      v->failExpected("single or double");
  }
}

void readOutput(OutputSpec& s, const YamlMap& root) {
  auto o = root.find("output");
  if (!o) return;
  const YamlMap out = o->asMap();
  out.allowKeys({"directory", "vtu_interval", "series_interval", "checkpoint_interval",
                 "progress_interval"});
  s.directory = out.optString("directory").value_or("");
  s.vtuInterval = out.number("vtu_interval", s.vtuInterval, Range::nonNegative("s"));
  s.seriesInterval = out.number("series_interval", s.seriesInterval, Range::nonNegative("s"));
  s.checkpointInterval =
      out.number("checkpoint_interval", s.checkpointInterval, Range::nonNegative("s"));
  s.progressInterval =
      out.number("progress_interval", s.progressInterval, Range::nonNegative("wall-clock s"));
  // files need a folder: an interval without one would silently write nothing
  if (s.directory.empty())
    for (const char* k : {"vtu_interval", "series_interval", "checkpoint_interval"})
      if (out.has(k))
        out.find(k)->fail("a file interval is given but output has no 'directory'; expected "
                          "directory: <folder> as well");
}

void readRun(RunSpec& s, const YamlMap& root) {
  auto r = root.find("run");
  if (!r) return;
  const YamlMap run = r->asMap();
  run.allowKeys({"duration"});
  s.duration = run.number("duration", Range::nonNegative("s"));
}

Scene buildScene(const std::string& text, const std::string& file,
                 const std::filesystem::path& baseDir) {
  const YamlValue doc = io::parseYaml(text, file);
  if (doc.node().IsNull()) doc.failExpected("a scene (a map with materials, interactions, ...)");
  const YamlMap root = doc.asMap();
  // plate_drag and sweep belong to the plate-drag study (study/plate_drag_config.cpp), which
  // reads the same file
  root.allowKeys({"name", "materials", "interactions", "effects", "gravity", "container", "bed",
                  "tools", "time_step", "neighbor", "precision", "output", "run", "plate_drag",
                  "sweep"});
  auto m = std::make_shared<Model>();
  m->sourceFile = file;
  m->name = root.optString("name").value_or("");
  readMaterials(*m, root);
  YamlValue effectsAt = doc;
  readEffects(*m, root, effectsAt);
  readInteractions(*m, root);
  if (auto g = root.find("gravity")) {
    if (!m->effects.gravity)
      g->fail("gravity is given but 'gravity' is not in effects, so it would be ignored; "
              "expected 'gravity' in effects or no gravity key");
    m->gravity = g->asVec3(1.0, "m/s^2");
  }
  bool haveContainer = false;
  readContainer(*m, root, effectsAt, haveContainer);
  Scene scene;
  readBed(*m, scene.bed, root, effectsAt, haveContainer, baseDir);
  if (auto t = root.find("tools")) {
    if (!m->effects.tools)
      t->fail("tools are given but 'tools' is not in effects, so they would be ignored; "
              "expected 'tools' in effects");
    readTools(*t, baseDir, *m);
  }
  readTimeStep(*m, root);
  readNeighbor(*m, root);
  readPrecision(*m, root);
  readOutput(scene.output, root);
  readRun(scene.run, root);
  // a tool's relative report CSV goes to the scene's output folder when it has one
  for (ToolSpec& t : m->tools)
    if (!t.report.csv.empty() && !scene.output.directory.empty() &&
        std::filesystem::path(t.report.csv).is_relative())
      t.report.csv = (std::filesystem::path(scene.output.directory) / t.report.csv).string();
  // the whole-model checks (shared with code-built models)
  if (Status s = m->validate(); !s) throw ErrorException(s.error().message);
  // each tool's mesh, read and built once for every World made from the model
  for (const ToolSpec& spec : m->tools) {
    std::shared_ptr<const ToolMesh> mesh;
    if (!spec.mesh.empty()) {
      Result<ToolMesh> r = loadToolMesh(spec.mesh, spec.scale);
      if (!r) throw ErrorException(m->sourceFile + ": tools: " + r.error().message);
      mesh = std::make_shared<const ToolMesh>(std::move(*r));
    }
    m->toolMeshes.push_back(std::move(mesh));
  }
  scene.model = std::move(m);
  return scene;
}

}  // namespace

Result<Scene> loadScene(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return Error{path + ": cannot open the scene file (missing or unreadable)"};
  std::ostringstream text;
  text << in.rdbuf();
  try {
    return buildScene(text.str(), path, std::filesystem::path(path).parent_path());
  } catch (const ErrorException& e) {
    return Error{e.what()};
  } catch (const YAML::Exception& e) {
    return Error{path + ": " + e.what()};  // should not happen: every access is checked
  }
}

Result<Scene> loadSceneFromString(const std::string& yaml, const std::string& name) {
  try {
    // no file, so relative bed paths are relative to the current directory
    return buildScene(yaml, name, std::filesystem::path());
  } catch (const ErrorException& e) {
    return Error{e.what()};
  } catch (const YAML::Exception& e) {
    return Error{name + ": " + e.what()};
  }
}

Result<std::shared_ptr<const Model>> loadModel(const std::string& path) {
  Result<Scene> s = loadScene(path);
  if (!s) return s.error();
  return s->model;
}

Result<std::shared_ptr<const Model>> loadModelFromString(const std::string& yaml,
                                                         const std::string& name) {
  Result<Scene> s = loadSceneFromString(yaml, name);
  if (!s) return s.error();
  return s->model;
}

}  // namespace dem
