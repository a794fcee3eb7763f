// The `tools:` list of a scene file (tool_config.hpp, docs/tools.md).
#include "io/tool_config.hpp"

#include <cmath>

namespace dem {

namespace {

using io::Range;
using io::YamlMap;
using io::YamlValue;

// orientation: [w, x, y, z] (unit quaternion) or {axis: [x, y, z], angle_deg: a}
Quat readOrientation(const YamlValue& v) {
  if (v.isList()) {
    const std::vector<YamlValue> c = v.asList(4, "a quaternion [w, x, y, z]");
    if (c.size() != 4) v.failExpected("a quaternion [w, x, y, z]");
    Quat q(c[0].asDouble(), c[1].asDouble(), c[2].asDouble(), c[3].asDouble());
    if (!(q.norm() > 1e-12)) v.failExpected("a non-zero quaternion [w, x, y, z]");
    return q.normalized();
  }
  const YamlMap m = v.asMap();
  m.allowKeys({"axis", "angle_deg"});
  const Vec3 axis = m.vec3("axis", "");
  if (!(axis.norm() > 1e-12)) m.require("axis", "").failExpected("a non-zero axis [x, y, z]");
  const double a = m.number("angle_deg", Range::any("degrees"));
  return Quat(Eigen::AngleAxisd(a * M_PI / 180.0, axis.normalized()));
}

ToolMotionSpec readMotion(const YamlValue& at) {
  const YamlMap m = at.asMap();
  m.allowKeys({"kind", "delay", "velocity", "accel_time", "waypoints"});
  ToolMotionSpec s;
  const YamlValue kindAt = m.require("kind", "one of fixed, ramp, waypoints, host");
  const std::string kind = kindAt.asString();
  s.delay = m.number("delay", 0.0, Range::nonNegative("s"));
  auto only = [&](const char* key, bool allowed) {
    if (!allowed && m.has(key))
      m.find(key)->fail(std::string("'") + key + "' does not apply to motion kind '" + kind + "'");
  };
  if (kind == "fixed") {
    s.kind = ToolMotionSpec::Kind::Fixed;
  } else if (kind == "host") {
    s.kind = ToolMotionSpec::Kind::Host;
  } else if (kind == "ramp") {
    s.kind = ToolMotionSpec::Kind::Ramp;
    s.velocity = m.vec3("velocity", "m/s");
    s.accelTime = m.number("accel_time", Range::nonNegative("s"));
  } else if (kind == "waypoints") {
    s.kind = ToolMotionSpec::Kind::Waypoints;
    const YamlValue list = m.require("waypoints", "a list of {time, position, orientation}");
    for (const YamlValue& item : list.asList(1, "a non-empty list of {time, position, orientation}")) {
      const YamlMap w = item.asMap();
      w.allowKeys({"time", "position", "position_mm", "orientation"});
      ToolWaypoint p;
      p.time = w.number("time", Range::nonNegative("s"));
      if (!s.waypoints.empty() && !(p.time > s.waypoints.back().time))
        w.require("time", "").failExpected("a time larger than the previous waypoint's");
      p.position = w.lengthVec3("position");
      if (auto o = w.find("orientation")) p.orientation = readOrientation(*o);
      s.waypoints.push_back(p);
    }
  } else {
    kindAt.failExpected("one of fixed, ramp, waypoints, host");
  }
  only("velocity", s.kind == ToolMotionSpec::Kind::Ramp);
  only("accel_time", s.kind == ToolMotionSpec::Kind::Ramp);
  only("waypoints", s.kind == ToolMotionSpec::Kind::Waypoints);
  return s;
}

}  // namespace

void readTools(const YamlValue& list, const std::filesystem::path& baseDir, Model& m) {
  for (const YamlValue& item : list.asList(0, "a list of tools {name, mesh, material, ...}")) {
    const YamlMap t = item.asMap();
    t.allowKeys({"name", "mesh", "scale", "material", "sides", "position", "position_mm",
                 "orientation", "motion", "report"});
    ToolSpec s;
    s.name = t.optString("name").value_or("tool" + std::to_string(m.tools.size()));
    for (const ToolSpec& o : m.tools)
      if (o.name == s.name) t.require("name", "").fail("duplicate tool name '" + s.name + "'");
    const std::filesystem::path p = t.string("mesh");
    s.mesh = (p.is_absolute() ? p : baseDir / p).lexically_normal().string();
    s.scale = t.number("scale", 1.0, Range::positive("m per mesh unit"));
    // the material: a name without density, with a pair row for every particle material
    const YamlValue matAt = t.require("material", "a tool material name (one without density)");
    const std::string mat = matAt.asString();
    s.material = m.materials.find(mat);
    if (s.material < 0) matAt.failExpected("the name of a material listed under 'materials'");
    if (m.materials.material(s.material).density > 0.0)
      matAt.fail("material '" + mat + "' has a density (a particle material); expected a tool "
                 "material, one without density");
    for (int a = 0; a < int(m.materials.size()); ++a)
      if (m.materials.material(a).density > 0.0 && !m.materials.pair(a, s.material).defined)
        matAt.fail("no interactions row for pair [" + m.materials.material(a).name + ", " + mat +
                   "], which this tool needs; expected a row {pair: [" +
                   m.materials.material(a).name + ", " + mat + "], kn, kt, e, mu_s, mu_r}");
    if (auto sd = t.find("sides")) {
      const std::string v = sd->asString();
      if (v == "auto") s.sides = ToolSpec::Sides::Auto;
      else if (v == "solid") s.sides = ToolSpec::Sides::Solid;
      else if (v == "shell") s.sides = ToolSpec::Sides::Shell;
      else sd->failExpected("one of auto, solid, shell");
    }
    s.position = t.optLengthVec3("position").value_or(Vec3::Zero());
    if (auto o = t.find("orientation")) s.orientation = readOrientation(*o);
    if (auto mo = t.find("motion")) s.motion = readMotion(*mo);
    if (auto r = t.find("report")) {
      const YamlMap rep = r->asMap();
      rep.allowKeys({"point", "point_mm", "csv", "rate"});
      s.report.point = rep.optLengthVec3("point").value_or(Vec3::Zero());
      s.report.csv = rep.optString("csv").value_or("");
      s.report.rate = rep.number("rate", s.report.rate, Range::positive("Hz"));
    }
    m.tools.push_back(std::move(s));
  }
}

Status parseTools(const YAML::Node& list, const std::string& file,
                  const std::filesystem::path& baseDir, Model& m) {
  try {
    readTools(io::YamlValue(list, std::make_shared<const std::string>(file), "tools"), baseDir, m);
  } catch (const ErrorException& e) {
    return Error{e.what()};
  } catch (const YAML::Exception& e) {
    return Error{file + ": tools: " + e.what()};
  }
  return {};
}

}  // namespace dem
