// The World (dem/world.hpp): built from a Model, stepped by the host with the GIL released,
// its clock and time step, diagnostics and checkpoints. The particle arrays are particles.cpp's.
#include <cmath>
#include <string>

#include "bindings.hpp"
#include "dem/tool.hpp"

namespace dem::python {

namespace {

py::dict statsDict(const WorldStats& s) {
  py::dict d;
  d["time"] = s.time;
  d["step"] = s.step;
  d["particles"] = s.particles;
  d["kinetic_translational"] = s.kineticTranslational;
  d["kinetic_rotational"] = s.kineticRotational;
  d["potential_gravity"] = s.potentialGravity;
  d["elastic_contact"] = s.elasticContact;
  d["contacts"] = s.contacts;
  d["wall_contacts"] = s.wallContacts;
  d["max_overlap"] = s.maxOverlap;
  d["max_overlap_relative"] = s.maxOverlapRelative;
  d["max_speed"] = s.maxSpeed;
  return d;
}

// A material given by index or by name; it must be a particle material (one with a density),
// else the World would integrate a particle of infinite inverse mass.
int particleMaterial(const Model& model, const py::object& material) {
  int k = -1;
  if (py::isinstance<py::str>(material)) {
    const std::string name = material.cast<std::string>();
    k = model.materials.find(name);
    if (k < 0) raise("the model has no material '" + name + "'");
  } else {
    k = material.cast<int>();
  }
  if (k < 0 || std::size_t(k) >= model.materials.size())
    raise("material index " + std::to_string(k) + " is not in the model's table of " +
          std::to_string(model.materials.size()));
  if (!(model.materials.material(k).density > 0.0))
    raise("material '" + model.materials.material(k).name +
          "' has no density: it is a wall or tool material, not a particle material");
  return k;
}

void checkParticle(const Vec3& x, double r, const Vec3& v) {
  if (!x.allFinite() || !v.allFinite()) raise("a particle's position and velocity must be finite");
  if (!(r > 0.0) || !std::isfinite(r))
    raise("a particle's radius must be a positive number, not " + std::to_string(r));
}

// The tools a saved World had, added again in order just before its state is restored.
Result<World> loadWithTools(std::shared_ptr<const Model> model, const std::string& path,
                            const std::vector<ToolSpec>& tools, bool modelTools) {
  Status added;
  Result<World> w = World::loadCheckpoint(model, path, [&](World& world) {
    if (modelTools && added) added = addModelTools(world);
    for (const ToolSpec& t : tools)
      if (added) {
        Result<ToolId> id = addTool(world, t);
        if (!id) added = Status(id.error());
      }
  });
  if (!added) return added.error();
  return w;
}

}  // namespace

void bindWorld(py::module_& m) {
  py::class_<WorldHandle> world(m, "World",
      "The simulation state and its step (dem::World). Built from a Model, which it keeps "
      "alive. Used from one thread at a time: a call from a second thread while one steps "
      "raises dem.Error.");
  world
      .def(py::init([](std::shared_ptr<Model> model) {
             if (!model) raise("World needs a Model (load_model or load_scene(...).model)");
             return new WorldHandle(std::shared_ptr<const Model>(std::move(model)));
           }), py::arg("model"))
      .def_property_readonly("model", [](WorldHandle& h) {
        return std::const_pointer_cast<Model>(h.model());
      }, "The Model the World was built from (shared, not a copy).")
      .def("add_particle", [](WorldHandle& h, const Vec3& x, double r, const py::object& material,
                              const py::object& velocity) {
        World& w = h.use();
        const int k = particleMaterial(w.model(), material);
        // (None rather than a zero vector as the default: the module imports without numpy)
        const Vec3 v = velocity.is_none() ? Vec3(Vec3::Zero()) : velocity.cast<Vec3>();
        checkParticle(x, r, v);
        return w.addParticle(x, r, k, v);
      }, py::arg("position"), py::arg("radius"), py::arg("material"),
         py::arg("velocity") = py::none(),
         "Adds a particle (m, m, material index or name, m/s); returns its id. Invalidates the "
         "particle views.")
      .def("add_particles", [](WorldHandle& h,
                               py::array_t<double, py::array::c_style | py::array::forcecast> x,
                               py::array_t<double, py::array::c_style | py::array::forcecast> r,
                               const py::object& material, const py::object& velocity) {
        World& w = h.use();
        if (x.ndim() != 2 || x.shape(1) != 3) raise("add_particles: positions must be an (N, 3) array");
        const py::ssize_t n = x.shape(0);
        if (r.ndim() != 1 || r.shape(0) != n) raise("add_particles: radii must be an (N,) array");
        py::array_t<double, py::array::c_style | py::array::forcecast> v;
        if (!velocity.is_none()) {
          v = velocity.cast<py::array_t<double, py::array::c_style | py::array::forcecast>>();
          if (v.ndim() != 2 || v.shape(0) != n || v.shape(1) != 3)
            raise("add_particles: velocities must be an (N, 3) array like the positions");
        }
        // one material for all, or one per particle
        std::vector<int> mats;
        if (py::isinstance<py::str>(material) || py::isinstance<py::int_>(material)) {
          mats.assign(std::size_t(n), particleMaterial(w.model(), material));
        } else {
          py::list l = py::list(material);
          if (py::ssize_t(l.size()) != n)
            raise("add_particles: materials must be one material or one per particle");
          for (py::handle e : l) mats.push_back(particleMaterial(w.model(), py::reinterpret_borrow<py::object>(e)));
        }
        // every particle is checked before the first is added: on an error nothing is added
        auto xs = x.unchecked<2>();
        auto rs = r.unchecked<1>();
        auto vel = [&](py::ssize_t i) {
          return velocity.is_none() ? Vec3(Vec3::Zero())
                                    : Vec3(v.at(i, 0), v.at(i, 1), v.at(i, 2));
        };
        for (py::ssize_t i = 0; i < n; ++i)
          checkParticle(Vec3(xs(i, 0), xs(i, 1), xs(i, 2)), rs(i), vel(i));
        py::array_t<int64_t> ids(n);
        auto out = ids.mutable_unchecked<1>();
        for (py::ssize_t i = 0; i < n; ++i)
          out(i) = w.addParticle(Vec3(xs(i, 0), xs(i, 1), xs(i, 2)), rs(i), mats[std::size_t(i)], vel(i));
        return ids;
      }, py::arg("positions"), py::arg("radii"), py::arg("material"),
         py::arg("velocities") = py::none(),
         "Adds N particles from arrays: positions (N, 3) m, radii (N,) m, one material (index "
         "or name) or one per particle, velocities (N, 3) m/s or None. Returns their ids. "
         "All are checked before any is added. Invalidates the particle views.")
      .def("particle_count", [](WorldHandle& h) { return h.use().particleCount(); })
      .def("__len__", [](WorldHandle& h) { return h.use().particleCount(); })
      .def("resolve_time_step", [](WorldHandle& h) { check(h.use().resolveTimeStep()); },
           "Resolves the time step from the model for the particles present; raises dem.Error "
           "above the stability limit.")
      .def("set_time_step", [](WorldHandle& h, double dt) { check(h.use().setTimeStep(dt)); },
           py::arg("dt"))
      .def("set_time_step_unchecked", [](WorldHandle& h, double dt) {
        check(h.use().setTimeStepUnchecked(dt));
      }, py::arg("dt"))
      .def_property_readonly("dt", [](WorldHandle& h) { return h.use().dt(); }, "s")
      .def_property_readonly("contact_time", [](WorldHandle& h) { return h.use().contactTime(); })
      .def_property_readonly("stable_step_limit", [](WorldHandle& h) { return h.use().stableStepLimit(); })
      .def("step", [](WorldHandle& h, int64_t n) {
        if (n < 0) raise("step: the count must not be negative, not " + std::to_string(n));
        check(withoutGil(h, [n](World& w) { return w.step(n); }));
      }, py::arg("n") = 1,
         "Advances n steps with the GIL released (other Python threads run meanwhile). "
         "Invalidates the particle views.")
      .def_property_readonly("time", [](WorldHandle& h) { return h.use().time(); }, "s")
      .def_property_readonly("step_count", [](WorldHandle& h) { return h.use().stepCount(); })
      .def("set_friction", [](WorldHandle& h, double muS, double muR) { h.use().setFriction(muS, muR); },
           py::arg("mu_s"), py::arg("mu_r"))
      .def("restore_friction", [](WorldHandle& h) { h.use().restoreFriction(); })
      .def("evaluate_forces", [](WorldHandle& h) {
        check(withoutGil(h, [](World& w) { return w.evaluateForces(); }));
      })
      .def("stats", [](WorldHandle& h) { return statsDict(h.use().stats()); },
           "Diagnostics now (dem::WorldStats) as a dict: time, step, particles, energies (J), "
           "contacts, wall_contacts, max_overlap (m), max_overlap_relative, max_speed (m/s).")
      .def("neighbor_stats", [](WorldHandle& h) {
        const World::NeighborStats s = h.use().neighborStats();
        py::dict d;
        d["rebuilds"] = s.rebuilds;
        d["pairs"] = s.pairs;
        d["cell"] = s.cell;
        d["skin"] = s.skin;
        return d;
      })
      .def("max_overlap", [](WorldHandle& h) { return h.use().maxOverlap(); })
      .def("save_checkpoint", [](WorldHandle& h, const std::string& path) {
        check(h.use().saveCheckpoint(path));
      }, py::arg("path"), "Binary checkpoint, written atomically; a World loaded from it "
         "continues bit-identically.")
      .def_static("load_checkpoint", [](std::shared_ptr<Model> model, const std::string& path,
                                        const std::vector<ToolSpec>& tools, bool modelTools) {
        if (!model) raise("load_checkpoint needs a Model");
        Result<World> w = loadWithTools(model, path, tools, modelTools);
        return new WorldHandle(model, unwrap(std::move(w)));
      }, py::arg("model"), py::arg("path"), py::arg("tools") = std::vector<ToolSpec>{},
         py::arg("model_tools") = false,
         "Loads a checkpoint saved by save_checkpoint. A World that had tools when it was "
         "saved needs them again, in the order they were added: model_tools=True adds the "
         "model's (add_model_tools), then each ToolSpec of `tools`.");

  bindParticles(m, world);
}

}  // namespace dem::python
