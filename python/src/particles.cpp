// The particle state as NumPy arrays without copies: read-only views onto the World's
// std::vector<double> storage (dem::ParticleState, structure of arrays).
//
// Lifetime: a view is valid until the next call that steps the World or adds particles
// (step, step_tool_to, prepare_falling_bed, add_particle(s), evaluate_forces, a re-sort
// swaps the arrays for new ones), exactly as World::particles() in C++. Each view keeps its
// World alive (its base object), so it never outlives the memory's owner; read again after
// a step. World.particles is a cheap object that makes the views when asked, so holding it
// across steps is safe.
#include <string>

#include "bindings.hpp"

namespace dem::python {

namespace {

// What World.particles gives: the views are made on access, from the state as it is then.
struct ParticleView {
  py::object world;  // the WorldHandle, kept alive by this object and by every array
};

template <class T>
py::array view(const py::object& owner, const std::vector<T>& v) {
  py::array a(py::dtype::of<T>(), {py::ssize_t(v.size())}, {py::ssize_t(sizeof(T))},
              v.data(), owner);
  // writing would bypass World::editParticles, which rebuilds the list and forces after a change
  a.attr("setflags")(py::arg("write") = false);
  return a;
}

template <auto Member>
py::array field(const ParticleView& p) {
  WorldHandle& h = p.world.cast<WorldHandle&>();
  return view(p.world, h.use().particles().*Member);
}

// (N, 3) copies, for the common case of wanting positions as rows
py::array_t<double> stacked(const std::vector<double>& a, const std::vector<double>& b,
                            const std::vector<double>& c) {
  py::array_t<double> out({py::ssize_t(a.size()), py::ssize_t(3)});
  auto o = out.mutable_unchecked<2>();
  for (std::size_t i = 0; i < a.size(); ++i) {
    o(py::ssize_t(i), 0) = a[i];
    o(py::ssize_t(i), 1) = b[i];
    o(py::ssize_t(i), 2) = c[i];
  }
  return out;
}

}  // namespace

void bindParticles(py::module_& m, py::class_<WorldHandle>& world) {
  using PS = ParticleState;
  py::class_<ParticleView>(m, "Particles",
      "The World's particle arrays (dem::ParticleState) in the engine's slot order, which a "
      "re-sort changes: follow a particle by id. Each attribute is a read-only NumPy view of "
      "the engine's own storage (no copy), valid until the next call that steps the World or "
      "adds particles; read it again after one. The views keep the World alive.")
      .def_property_readonly("x", &field<&PS::x>, "m")
      .def_property_readonly("y", &field<&PS::y>, "m")
      .def_property_readonly("z", &field<&PS::z>, "m")
      .def_property_readonly("vx", &field<&PS::vx>, "m/s")
      .def_property_readonly("vy", &field<&PS::vy>, "m/s")
      .def_property_readonly("vz", &field<&PS::vz>, "m/s")
      .def_property_readonly("wx", &field<&PS::wx>, "rad/s")
      .def_property_readonly("wy", &field<&PS::wy>, "rad/s")
      .def_property_readonly("wz", &field<&PS::wz>, "rad/s")
      .def_property_readonly("fx", &field<&PS::fx>, "N, of the last step")
      .def_property_readonly("fy", &field<&PS::fy>, "N, of the last step")
      .def_property_readonly("fz", &field<&PS::fz>, "N, of the last step")
      .def_property_readonly("tx", &field<&PS::tx>, "N m, of the last step")
      .def_property_readonly("ty", &field<&PS::ty>, "N m, of the last step")
      .def_property_readonly("tz", &field<&PS::tz>, "N m, of the last step")
      .def_property_readonly("radius", &field<&PS::radius>, "m")
      .def_property_readonly("inv_mass", &field<&PS::invMass>, "1/kg")
      .def_property_readonly("material", &field<&PS::material>, "material index (int32)")
      .def_property_readonly("id", &field<&PS::id>, "particle id (int64), fixed for life")
      .def("positions", [](const ParticleView& p) {
        const PS& s = p.world.cast<WorldHandle&>().use().particles();
        return stacked(s.x, s.y, s.z);
      }, "Positions as an (N, 3) array: a copy (the storage is one array per component).")
      .def("velocities", [](const ParticleView& p) {
        const PS& s = p.world.cast<WorldHandle&>().use().particles();
        return stacked(s.vx, s.vy, s.vz);
      }, "Velocities as an (N, 3) array: a copy.")
      .def("angular_velocities", [](const ParticleView& p) {
        const PS& s = p.world.cast<WorldHandle&>().use().particles();
        return stacked(s.wx, s.wy, s.wz);
      }, "Angular velocities as an (N, 3) array: a copy.")
      .def("__len__", [](const ParticleView& p) {
        return p.world.cast<WorldHandle&>().use().particleCount();
      });

  world.def_property_readonly("particles", [](py::object self) { return ParticleView{self}; },
      "The particle arrays as zero-copy read-only views (dem.Particles).");
}

}  // namespace dem::python
