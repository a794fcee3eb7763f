// The module `dem`: the engine's public API for Python hosts (docs/python.md). Each
// bind*() lives beside the part of the API it binds.
#include <omp.h>

#include "bindings.hpp"
#include "dem/version.hpp"

PYBIND11_MODULE(dem, m) {
  namespace py = pybind11;
  using namespace dem::python;
  m.doc() = "dem: a discrete element engine for terramechanics (soft spheres, mesh tools).";
  m.attr("__version__") = DEM_VERSION;
  // the commit the engine was built from (dem::sourceVersion), for results' provenance
  m.attr("source_version") = dem::sourceVersion();
  // every dem::Error of the engine arrives as this, with the engine's message (file:line: key)
  py::register_exception<PyError>(m, "Error", PyExc_RuntimeError);

  // OpenMP's thread count is process-wide, as in the C++ programs' --threads
  m.def("set_num_threads", [](int n) {
    if (n < 1) raise("set_num_threads: the count must be at least 1, not " + std::to_string(n));
    omp_set_num_threads(n);
  }, py::arg("n"), "OpenMP threads for the engine's parallel loops (process-wide).");
  m.def("get_num_threads", [] { return omp_get_max_threads(); });

  bindModelScene(m);
  bindWorld(m);
  bindBed(m);
  bindTools(m);
  bindStudies(m);
}
