// The compiled Model and the Scene description (dem/model.hpp, dem/scene.hpp, dem/run.hpp's
// cost estimate): loading them, with errors that name file:line:key, and reading them.
#include "bindings.hpp"
#include "dem/run.hpp"
#include "dem/scene.hpp"

namespace dem::python {

namespace {

// the Model is immutable once built and shared by every World: Python holds it by the same
// shared_ptr, with read-only properties (the const is cast away only for pybind11's holder)
using ModelPtr = std::shared_ptr<Model>;
ModelPtr mutableHolder(std::shared_ptr<const Model> m) { return std::const_pointer_cast<Model>(m); }

py::dict effectsDict(const EffectSet& e) {
  py::dict d;
  d["gravity"] = e.gravity;
  d["rotation"] = e.rotation;
  d["friction"] = e.friction;
  d["rolling"] = e.rolling;
  d["walls"] = e.walls;
  d["tools"] = e.tools;
  return d;
}

py::dict bedSizesDict(const BedSizes& s) {
  py::dict d;
  d["count"] = s.count;
  d["d_min"] = s.dMin;
  d["d_median"] = s.dMedian;
  d["d_max"] = s.dMax;
  d["material"] = s.material;
  d["r_min_of"] = s.rMinOf;
  return d;
}

py::dict costDict(const CostEstimate& c) {
  py::dict d;
  d["sizes"] = bedSizesDict(c.sizes);
  d["particles"] = c.particles;
  d["contact_time"] = c.contactTime;
  d["stable_step_limit"] = c.stableStepLimit;
  d["dt"] = c.dt;
  d["run_steps"] = c.runSteps;
  d["prepare_steps_max"] = c.prepareStepsMax;
  d["memory_bytes"] = c.memoryBytes;
  return d;
}

}  // namespace

void bindModelScene(py::module_& m) {
  py::class_<Aabb>(m, "Aabb", "An axis-aligned box [lo, hi], m.")
      .def(py::init<>())
      .def(py::init([](const Vec3& lo, const Vec3& hi) { return Aabb{lo, hi}; }),
           py::arg("lo"), py::arg("hi"))
      .def_property("lo", [](const Aabb& o) { return Vec3(o.lo); },
                    [](Aabb& o, const Vec3& v) { o.lo = v; })
      .def_property("hi", [](const Aabb& o) { return Vec3(o.hi); },
                    [](Aabb& o, const Vec3& v) { o.hi = v; })
      .def("size", &Aabb::size)
      .def("__repr__", [](const Aabb& b) {
        return "Aabb(lo=[" + std::to_string(b.lo.x()) + ", " + std::to_string(b.lo.y()) + ", " +
               std::to_string(b.lo.z()) + "], hi=[" + std::to_string(b.hi.x()) + ", " +
               std::to_string(b.hi.y()) + ", " + std::to_string(b.hi.z()) + "])";
      });

  py::class_<Model, ModelPtr>(m, "Model",
      "The compiled physics of a scene (dem::Model): immutable, shared by any number of Worlds.")
      .def_property_readonly("name", [](const Model& x) { return x.name; })
      .def_property_readonly("source_file", [](const Model& x) { return x.sourceFile; })
      .def_property_readonly("effects", [](const Model& x) { return effectsDict(x.effects); })
      .def_property_readonly("gravity", [](const Model& x) { return x.gravity; })
      .def_property_readonly("container", [](const Model& x) { return x.container; })
      .def_property_readonly("materials", [](const Model& x) {
        py::list l;
        for (std::size_t i = 0; i < x.materials.size(); ++i) {
          py::dict d;
          d["name"] = x.materials.material(int(i)).name;
          d["density"] = x.materials.material(int(i)).density;
          l.append(d);
        }
        return l;
      }, "The material table in index order: dicts of name and density (kg/m^3; 0 for walls "
         "and tools).")
      .def("material_index", [](const Model& x, const std::string& name) {
        const int k = x.materials.find(name);
        if (k < 0) raise("the model has no material '" + name + "'");
        return k;
      }, py::arg("name"))
      .def_property_readonly("walls", [](const Model& x) {
        py::list l;
        for (const Wall& w : x.walls) {
          py::dict d;
          d["name"] = w.name;
          d["point"] = w.point;
          d["normal"] = w.normal;
          d["material"] = w.material;
          l.append(d);
        }
        return l;
      })
      .def_property_readonly("tools", [](const Model& x) { return x.tools; },
          "The scene's tools: list (copies of the ToolSpecs; change a copy and pass it to "
          "add_tool).")
      .def_property_readonly("time_step", [](const Model& x) {
        py::dict d;
        d["dt"] = x.timeStep.dt;
        d["fraction_of_contact_time"] = x.timeStep.fractionOfContactTime;
        return d;
      });

  m.def("load_model", [](const std::string& path) { return mutableHolder(unwrap(loadModel(path))); },
        py::arg("path"), "Reads a scene file's physics (dem::loadModel). Raises dem.Error naming "
        "file:line and the key.");
  m.def("load_model_from_string", [](const std::string& yaml, const std::string& name) {
    return mutableHolder(unwrap(loadModelFromString(yaml, name)));
  }, py::arg("yaml"), py::arg("name") = "<string>");

  py::class_<SizeDistribution> sizes(m, "SizeDistribution");
  py::enum_<SizeDistribution::Kind>(sizes, "Kind")
      .value("Fixed", SizeDistribution::Kind::Fixed)
      .value("Uniform", SizeDistribution::Kind::Uniform)
      .value("Table", SizeDistribution::Kind::Table);
  sizes.def(py::init<>())
      .def_readwrite("kind", &SizeDistribution::kind)
      .def_readwrite("d_min", &SizeDistribution::dMin)
      .def_readwrite("d_max", &SizeDistribution::dMax)
      .def_readwrite("table_d", &SizeDistribution::tableD)
      .def_readwrite("table_f", &SizeDistribution::tableF)
      .def("median", &SizeDistribution::median);

  py::class_<FallingBedSpec>(m, "FallingBedSpec", "The falling method's bed (dem::FallingBedSpec; SI).")
      .def(py::init<>())
      .def_readwrite("count", &FallingBedSpec::count)
      .def_readwrite("region", &FallingBedSpec::region)
      .def_readwrite("sizes", &FallingBedSpec::sizes)
      .def_readwrite("material", &FallingBedSpec::material)
      .def_readwrite("seed", &FallingBedSpec::seed)
      .def_readwrite("initial_speed", &FallingBedSpec::initialSpeed)
      .def_readwrite("mu_s0", &FallingBedSpec::muS0)
      .def_readwrite("mu_r0", &FallingBedSpec::muR0)
      .def_readwrite("settle_time", &FallingBedSpec::settleTime)
      .def_readwrite("relax_kinetic", &FallingBedSpec::relaxKinetic)
      .def_readwrite("max_relax_time", &FallingBedSpec::maxRelaxTime)
      .def_readwrite("layers", &FallingBedSpec::layers)
      .def_readwrite("checkpoint_interval", &FallingBedSpec::checkpointInterval);

  py::class_<FileBedSpec>(m, "FileBedSpec", "A bed read from a particle file (dem::FileBedSpec).")
      .def(py::init<>())
      .def_readwrite("path", &FileBedSpec::path)
      .def_readwrite("material", &FileBedSpec::material)
      .def_readwrite("density", &FileBedSpec::density);

  py::class_<BedSpec> bed(m, "BedSpec");
  py::enum_<BedSpec::Source>(bed, "Source")
      .value("None_", BedSpec::Source::None)
      .value("Falling", BedSpec::Source::Falling)
      .value("File", BedSpec::Source::File);
  bed.def(py::init<>())
      .def_readwrite("source", &BedSpec::source)
      .def_readwrite("falling", &BedSpec::falling)
      .def_readwrite("file", &BedSpec::file);

  py::class_<Scene>(m, "Scene", "A scene file's whole content (dem::Scene): the model and how it runs.")
      .def_property_readonly("model", [](const Scene& s) { return mutableHolder(s.model); })
      .def_readwrite("bed", &Scene::bed)
      .def_property("run_duration", [](const Scene& s) { return s.run.duration; },
                    [](Scene& s, double d) { s.run.duration = d; })
      .def_property("output_directory", [](const Scene& s) { return s.output.directory; },
                    [](Scene& s, const std::string& d) { s.output.directory = d; });

  m.def("load_scene", [](const std::string& path) { return unwrap(loadScene(path)); },
        py::arg("path"), "Reads a scene file (dem::loadScene). Raises dem.Error naming file:line "
        "and the key.");
  m.def("load_scene_from_string", [](const std::string& yaml, const std::string& name) {
    return unwrap(loadSceneFromString(yaml, name));
  }, py::arg("yaml"), py::arg("name") = "<string>");
  m.def("bed_sizes", [](const Scene& s) { return bedSizesDict(unwrap(bedSizes(s))); },
        py::arg("scene"), "The bed's particles before it exists (dem::bedSizes), as a dict.");
  m.def("estimate_cost", [](const Scene& s) {
    Result<CostEstimate> c = [&] {
      py::gil_scoped_release release;
      return estimateCost(s);
    }();
    return costDict(unwrap(std::move(c)));
  }, py::arg("scene"), "What a run will cost before it starts (dem::estimateCost), as a dict: "
     "particles, contact_time, stable_step_limit, dt, run_steps, prepare_steps_max, memory_bytes, sizes.");
  m.def("non_default_settings", &nonDefaultSettings, py::arg("scene"));
}

}  // namespace dem::python
