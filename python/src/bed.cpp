// Bed preparation and packing measures (dem/bed.hpp, dem/particle_file.hpp, dem/packing.hpp).
#include "bindings.hpp"
#include "dem/bed.hpp"
#include "dem/packing.hpp"
#include "dem/particle_file.hpp"

namespace dem::python {

namespace {

py::dict bedReportDict(const BedReport& r) {
  py::dict d;
  d["particles"] = r.particles;
  d["settle_time"] = r.settleTime;
  d["relax_time"] = r.relaxTime;
  d["settled"] = r.settled;
  d["kinetic_per_particle"] = r.kineticPerParticle;
  d["interrupted"] = r.interrupted;
  d["resumed"] = r.resumed;
  return d;
}

Aabb footprintOf(const WorldHandle& h, const py::object& lo, const py::object& hi) {
  // default: the model's container
  Aabb f = h.model()->container;
  if (!lo.is_none()) f.lo = lo.cast<Vec3>();
  if (!hi.is_none()) f.hi = hi.cast<Vec3>();
  return f;
}

}  // namespace

void bindBed(py::module_& m) {
  m.def("insert_random_particles", [](WorldHandle& h, const FallingBedSpec& spec) {
    check(insertRandomParticles(h.use(), spec));
  }, py::arg("world"), py::arg("spec"),
     "Inserts spec.count particles at random, non-overlapping positions in spec.region "
     "(dem::insertRandomParticles; deterministic for a seed).");
  m.def("prepare_falling_bed", [](WorldHandle& h, const FallingBedSpec& spec) {
    Result<BedReport> r = withoutGil(h, [&](World& w) { return prepareFallingBed(w, spec); });
    return bedReportDict(unwrap(std::move(r)));
  }, py::arg("world"), py::arg("spec"),
     "Inserts, settles and relaxes a bed by the falling method (dem::prepareFallingBed), with "
     "the GIL released; returns the report as a dict.");
  m.def("add_particles_from_file", [](WorldHandle& h, const FileBedSpec& spec) {
    return unwrap(io::addParticlesFromFile(h.use(), spec));
  }, py::arg("world"), py::arg("spec"),
     "Adds the particles of a particle file (dem::io::addParticlesFromFile); returns the count.");
  m.def("write_particle_file", [](WorldHandle& h, const std::string& path) {
    check(io::writeParticleFile(path, h.use()));
  }, py::arg("world"), py::arg("path"));
  m.def("measure_surface", [](WorldHandle& h, int nx, int ny, const py::object& lo,
                              const py::object& hi) {
    World& w = h.use();
    if (nx < 1 || ny < 1) raise("measure_surface: nx and ny must be at least 1");
    const SurfaceMap s = measureSurface(w.particles(), footprintOf(h, lo, hi), nx, ny);
    py::dict d;
    d["mean"] = s.mean();
    d["nx"] = s.nx;
    d["ny"] = s.ny;
    d["height"] = py::array_t<double>(py::ssize_t(s.height.size()), s.height.data());
    return d;
  }, py::arg("world"), py::arg("nx") = 8, py::arg("ny") = 4, py::arg("lo") = py::none(),
     py::arg("hi") = py::none(),
     "The free surface on an nx x ny grid over the footprint [lo, hi] (default: the model's "
     "container): a dict of mean (m), nx, ny and height (nx * ny column tops, m, in"
     " dem::SurfaceMap's order).");
  m.def("measure_packing", [](WorldHandle& h, double column, const py::object& lo,
                              const py::object& hi) {
    if (!(column > 0.0)) raise("measure_packing: column must be positive (m)");
    const PackingStats s = measurePacking(h.use(), footprintOf(h, lo, hi), column);
    py::dict d;
    d["phi"] = s.phi;
    d["phi_under_surface"] = s.phiUnderSurface;
    d["surface"] = s.surface;
    d["coordination"] = s.coordination;
    d["contacts"] = s.contacts;
    return d;
  }, py::arg("world"), py::arg("column"), py::arg("lo") = py::none(), py::arg("hi") = py::none());
}

}  // namespace dem::python
