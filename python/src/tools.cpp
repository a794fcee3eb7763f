// Mesh tools (dem/tool.hpp): their specs, adding them, driving them (prescribed motion or
// host targets with substeps), and what they report: the wrench, its impulse-consistent mean,
// the contacts and the per-triangle loads as arrays. Free functions taking the World first,
// as in C++. Vec3 members are properties that return copies (writable arrays the caller owns:
// pybind11's default, a read-only view of the member, would refuse `pose.position[2] = z`).
#include <string>

#include "bindings.hpp"
#include "dem/tool.hpp"

namespace dem::python {

namespace {

// An id the World does not have is refused here, before the engine sees it.
ToolId checked(World& w, const ToolId& id) {
  if (id.index < 0 || id.index >= toolCount(w))
    raise("tool id " + std::to_string(id.index) + " is not one of this World's " +
          std::to_string(toolCount(w)) + " tools");
  return id;
}

// the model's built mesh for a spec of its tools: list (same file, same scale), so that
// add_tool with a spec taken from model.tools reads nothing again (dem::addTool's overload)
std::shared_ptr<const ToolMesh> modelMeshFor(const Model& m, const ToolSpec& spec) {
  if (spec.mesh.empty()) return nullptr;
  for (std::size_t k = 0; k < m.tools.size() && k < m.toolMeshes.size(); ++k)
    if (m.tools[k].mesh == spec.mesh && m.tools[k].scale == spec.scale) return m.toolMeshes[k];
  return nullptr;
}

py::dict wrenchDict(const ToolWrench& w) {
  py::dict d;
  d["time"] = w.time;
  d["point"] = w.point;
  d["force"] = w.world.force;
  d["torque"] = w.world.torque;
  d["tool_force"] = w.tool.force;
  d["tool_torque"] = w.tool.torque;
  return d;
}

}  // namespace

void bindTools(py::module_& m) {
  py::class_<ToolId>(m, "ToolId", "A tool of one World (its index in the order added).")
      .def(py::init<>())
      .def(py::init([](int32_t i) { return ToolId{i}; }), py::arg("index"))
      .def_readwrite("index", &ToolId::index)
      .def("valid", &ToolId::valid)
      .def("__int__", [](const ToolId& t) { return t.index; })
      .def("__eq__", [](const ToolId& a, const ToolId& b) { return a.index == b.index; })
      .def("__repr__", [](const ToolId& t) { return "ToolId(" + std::to_string(t.index) + ")"; });
  py::implicitly_convertible<int, ToolId>();

  py::class_<ToolPose>(m, "ToolPose",
      "A rigid pose and twist, world frame: position (m), orientation (w, x, y, z), velocity "
      "(m/s), angular_velocity (rad/s).")
      .def(py::init<>())
      .def_property("position", [](const ToolPose& o) { return Vec3(o.position); },
                    [](ToolPose& o, const Vec3& v) { o.position = v; })
      .def_property("orientation", [](const ToolPose& p) { return fromQuat(p.orientation); },
                    [](ToolPose& p, const py::object& q) { p.orientation = toQuat(q); })
      .def_property("velocity", [](const ToolPose& o) { return Vec3(o.velocity); },
                    [](ToolPose& o, const Vec3& v) { o.velocity = v; })
      .def_property("angular_velocity", [](const ToolPose& o) { return Vec3(o.angularVelocity); },
                    [](ToolPose& o, const Vec3& v) { o.angularVelocity = v; });

  py::class_<ToolWaypoint>(m, "ToolWaypoint")
      .def(py::init<>())
      .def(py::init([](double t, const Vec3& x, const py::object& q) {
             return ToolWaypoint{t, x, q.is_none() ? Quat::Identity() : toQuat(q)};
           }), py::arg("time"), py::arg("position"), py::arg("orientation") = py::none())
      .def_readwrite("time", &ToolWaypoint::time)
      .def_property("position", [](const ToolWaypoint& o) { return Vec3(o.position); },
                    [](ToolWaypoint& o, const Vec3& v) { o.position = v; })
      .def_property("orientation", [](const ToolWaypoint& w) { return fromQuat(w.orientation); },
                    [](ToolWaypoint& w, const py::object& q) { w.orientation = toQuat(q); });

  py::class_<ToolMotionSpec> motion(m, "ToolMotionSpec");
  py::enum_<ToolMotionSpec::Kind>(motion, "Kind")
      .value("Fixed", ToolMotionSpec::Kind::Fixed)
      .value("Ramp", ToolMotionSpec::Kind::Ramp)
      .value("Waypoints", ToolMotionSpec::Kind::Waypoints)
      .value("Host", ToolMotionSpec::Kind::Host);
  motion.def(py::init<>())
      .def_readwrite("kind", &ToolMotionSpec::kind)
      .def_readwrite("delay", &ToolMotionSpec::delay)
      .def_property("velocity", [](const ToolMotionSpec& o) { return Vec3(o.velocity); },
                    [](ToolMotionSpec& o, const Vec3& v) { o.velocity = v; })
      .def_readwrite("accel_time", &ToolMotionSpec::accelTime)
      .def_readwrite("waypoints", &ToolMotionSpec::waypoints);

  py::class_<ToolReportSpec>(m, "ToolReportSpec")
      .def(py::init<>())
      .def_property("point", [](const ToolReportSpec& o) { return Vec3(o.point); },
                    [](ToolReportSpec& o, const Vec3& v) { o.point = v; })
      .def_readwrite("csv", &ToolReportSpec::csv)
      .def_readwrite("rate", &ToolReportSpec::rate);

  py::class_<ToolSpec> spec(m, "ToolSpec",
      "A mesh tool (dem::ToolSpec): a mesh file (or vertices and triangles), its scale to "
      "metres, the initial pose, the material index, the motion and the report.");
  py::enum_<ToolSpec::Sides>(spec, "Sides")
      .value("Auto", ToolSpec::Sides::Auto)
      .value("Solid", ToolSpec::Sides::Solid)
      .value("Shell", ToolSpec::Sides::Shell);
  spec.def(py::init<>())
      .def_readwrite("name", &ToolSpec::name)
      .def_readwrite("mesh", &ToolSpec::mesh)
      .def_property("vertices",
          [](const ToolSpec& s) {
            py::array_t<double> a({py::ssize_t(s.meshData.vertices.size()), py::ssize_t(3)});
            auto o = a.mutable_unchecked<2>();
            for (std::size_t i = 0; i < s.meshData.vertices.size(); ++i)
              for (int c = 0; c < 3; ++c) o(py::ssize_t(i), c) = s.meshData.vertices[i][c];
            return a;
          },
          [](ToolSpec& s, py::array_t<double, py::array::c_style | py::array::forcecast> a) {
            if (a.ndim() != 2 || a.shape(1) != 3) raise("vertices must be an (N, 3) array");
            auto v = a.unchecked<2>();
            s.meshData.vertices.clear();
            for (py::ssize_t i = 0; i < a.shape(0); ++i)
              s.meshData.vertices.emplace_back(v(i, 0), v(i, 1), v(i, 2));
          }, "A mesh given in code: (N, 3) vertices in mesh units (used when mesh is empty).")
      .def_property("triangles",
          [](const ToolSpec& s) {
            py::array_t<int32_t> a({py::ssize_t(s.meshData.triangles.size()), py::ssize_t(3)});
            auto o = a.mutable_unchecked<2>();
            for (std::size_t i = 0; i < s.meshData.triangles.size(); ++i)
              for (int c = 0; c < 3; ++c) o(py::ssize_t(i), c) = s.meshData.triangles[i][std::size_t(c)];
            return a;
          },
          [](ToolSpec& s, py::array_t<int32_t, py::array::c_style | py::array::forcecast> a) {
            if (a.ndim() != 2 || a.shape(1) != 3) raise("triangles must be an (M, 3) array");
            auto v = a.unchecked<2>();
            s.meshData.triangles.clear();
            for (py::ssize_t i = 0; i < a.shape(0); ++i)
              s.meshData.triangles.push_back({v(i, 0), v(i, 1), v(i, 2)});
          }, "(M, 3) vertex indices (the mesh checks refuse indices out of range).")
      .def_readwrite("scale", &ToolSpec::scale)
      .def_property("position", [](const ToolSpec& o) { return Vec3(o.position); },
                    [](ToolSpec& o, const Vec3& v) { o.position = v; })
      .def_property("orientation", [](const ToolSpec& s) { return fromQuat(s.orientation); },
                    [](ToolSpec& s, const py::object& q) { s.orientation = toQuat(q); })
      .def_readwrite("material", &ToolSpec::material)
      .def_readwrite("sides", &ToolSpec::sides)
      .def_readwrite("motion", &ToolSpec::motion)
      .def_readwrite("report", &ToolSpec::report);

  m.def("add_tool", [](WorldHandle& h, const ToolSpec& s) {
    World& w = h.use();
    return unwrap(addTool(w, s, modelMeshFor(w.model(), s)));
  }, py::arg("world"), py::arg("spec"),
     "Adds a tool (dem::addTool); a spec with the file and scale of one of the model's tools "
     "uses the mesh the model built. Raises dem.Error naming the file or the check that failed.");
  m.def("add_model_tools", [](WorldHandle& h) { check(addModelTools(h.use())); }, py::arg("world"),
        "Adds every tool of the model's tools: list, in order (once, before stepping).");
  m.def("tool_count", [](WorldHandle& h) { return toolCount(h.use()); }, py::arg("world"));
  m.def("find_tool", [](WorldHandle& h, const std::string& name) -> py::object {
    const ToolId id = findTool(h.use(), name);
    return id.valid() ? py::cast(id) : py::none();
  }, py::arg("world"), py::arg("name"), "The tool of that name, or None.");
  m.def("tool_spec", [](WorldHandle& h, const ToolId& id) {
    World& w = h.use();
    return *toolSpec(w, checked(w, id));
  }, py::arg("world"), py::arg("tool"));
  m.def("tool_mesh_report", [](WorldHandle& h, const ToolId& id) {
    World& w = h.use();
    return toolMeshReport(w, checked(w, id));
  }, py::arg("world"), py::arg("tool"));
  m.def("tool_triangle_count", [](WorldHandle& h, const ToolId& id) {
    World& w = h.use();
    return toolTriangleCount(w, checked(w, id));
  }, py::arg("world"), py::arg("tool"));
  m.def("tool_pose", [](WorldHandle& h, const ToolId& id) {
    World& w = h.use();
    return toolPose(w, checked(w, id));
  }, py::arg("world"), py::arg("tool"));
  m.def("set_tool_pose", [](WorldHandle& h, const ToolId& id, const ToolPose& p) {
    World& w = h.use();
    check(setToolPose(w, checked(w, id), p));
  }, py::arg("world"), py::arg("tool"), py::arg("pose"));
  m.def("set_tool_target", [](WorldHandle& h, const ToolId& id, const Vec3& x,
                              const py::object& q, int64_t steps) {
    World& w = h.use();
    check(setToolTarget(w, checked(w, id), x, q.is_none() ? Quat::Identity() : toQuat(q), steps));
  }, py::arg("world"), py::arg("tool"), py::arg("position"), py::arg("orientation") = py::none(),
     py::arg("steps") = 1,
     "The tool reaches (position, orientation) at the end of the next `steps` steps (host "
     "motion). orientation None: identity.");
  m.def("tool_wrench", [](WorldHandle& h, const ToolId& id) {
    World& w = h.use();
    return wrenchDict(toolWrench(w, checked(w, id)));
  }, py::arg("world"), py::arg("tool"),
     "Force and torque of the last step: a dict of time, point, force, torque (world, N and "
     "N m about the report point), tool_force, tool_torque (tool-frame components).");
  m.def("tool_mean_wrench", [](WorldHandle& h, const ToolId& id) {
    World& w = h.use();
    return wrenchDict(toolMeanWrench(w, checked(w, id)));
  }, py::arg("world"), py::arg("tool"),
     "The impulse-consistent mean since the last reset_tool_mean or set_tool_target.");
  m.def("reset_tool_mean", [](WorldHandle& h, const ToolId& id) {
    World& w = h.use();
    resetToolMean(w, checked(w, id));
  }, py::arg("world"), py::arg("tool"));
  m.def("step_tool_to", [](WorldHandle& h, const ToolId& id, const Vec3& x, const py::object& q,
                           int64_t steps) {
    checked(h.use(), id);
    if (steps < 1) raise("step_tool_to: steps must be at least 1, not " + std::to_string(steps));
    const Quat r = q.is_none() ? Quat::Identity() : toQuat(q);
    ToolWrench mean;
    check(withoutGil(h, [&](World& w) { return stepToolTo(w, id, x, r, steps, &mean); }));
    return wrenchDict(mean);
  }, py::arg("world"), py::arg("tool"), py::arg("position"), py::arg("orientation") = py::none(),
     py::arg("steps") = 1,
     "set_tool_target + World.step(steps) + tool_mean_wrench in one call, with the GIL "
     "released: returns the mean wrench over the substeps (a dict as tool_wrench's).");
  m.def("tool_contacts", [](WorldHandle& h, const ToolId& id) {
    World& w = h.use();
    const std::vector<ToolContactInfo> c = toolContacts(w, checked(w, id));
    const py::ssize_t n = py::ssize_t(c.size());
    py::array_t<int64_t> particle(n);
    py::array_t<int32_t> triangle(n), feature(n);
    py::array_t<double> point({n, py::ssize_t(3)}), normal({n, py::ssize_t(3)}),
        force({n, py::ssize_t(3)}), overlap(n);
    auto P = point.mutable_unchecked<2>(), N = normal.mutable_unchecked<2>(),
         F = force.mutable_unchecked<2>();
    for (py::ssize_t i = 0; i < n; ++i) {
      const ToolContactInfo& k = c[std::size_t(i)];
      particle.mutable_at(i) = k.particle;
      triangle.mutable_at(i) = k.triangle;
      feature.mutable_at(i) = k.feature;
      overlap.mutable_at(i) = k.overlap;
      for (int a = 0; a < 3; ++a) {
        P(i, a) = k.point[a];
        N(i, a) = k.normal[a];
        F(i, a) = k.force[a];
      }
    }
    py::dict d;
    d["particle"] = particle;
    d["triangle"] = triangle;
    d["feature"] = feature;
    d["point"] = point;
    d["normal"] = normal;
    d["overlap"] = overlap;
    d["force"] = force;
    return d;
  }, py::arg("world"), py::arg("tool"),
     "The last step's particle-tool contacts as arrays (copies): particle id, triangle, "
     "feature (0 face, 1 edge, 2 vertex), point (N, 3), normal (N, 3), overlap, force on the "
     "particle (N, 3).");
  m.def("tool_triangle_loads", [](WorldHandle& h, const ToolId& id) {
    World& w = h.use();
    const std::vector<TriangleLoad> l = toolTriangleLoads(w, checked(w, id));
    const py::ssize_t n = py::ssize_t(l.size());
    py::array_t<double> normal(n), shear(n), force({n, py::ssize_t(3)});
    auto F = force.mutable_unchecked<2>();
    for (py::ssize_t i = 0; i < n; ++i) {
      normal.mutable_at(i) = l[std::size_t(i)].normal;
      shear.mutable_at(i) = l[std::size_t(i)].shear;
      for (int a = 0; a < 3; ++a) F(i, a) = l[std::size_t(i)].force[a];
    }
    py::dict d;
    d["normal"] = normal;
    d["shear"] = shear;
    d["force"] = force;
    return d;
  }, py::arg("world"), py::arg("tool"),
     "The last step's load per triangle of the repaired mesh (on the tool, world): normal "
     "(T,) N, shear (T,) N, force (T, 3) N. Copies.");
  m.def("write_tool_vtu", [](WorldHandle& h, const ToolId& id, const std::string& path) {
    World& w = h.use();
    check(writeToolVtu(w, checked(w, id), path));
  }, py::arg("world"), py::arg("tool"), py::arg("path"));
  m.def("tool_safe_speed", [](WorldHandle& h, const ToolId& id) {
    World& w = h.use();
    return toolSafeSpeed(w, checked(w, id));
  }, py::arg("world"), py::arg("tool"));
  m.def("tool_warnings", [](WorldHandle& h, const ToolId& id) {
    World& w = h.use();
    return toolWarnings(w, checked(w, id));
  }, py::arg("world"), py::arg("tool"));
}

}  // namespace dem::python
