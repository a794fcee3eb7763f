#pragma once
// What the binding files share: the error boundary (a dem::Error becomes dem.Error, a Python
// RuntimeError, with the same message), the conversions of quaternions, and the World's
// holder, which refuses a second thread while one steps.
#include <pybind11/eigen.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <atomic>
#include <memory>
#include <stdexcept>
#include <string>
#include <utility>

#include "dem/error.hpp"
#include "dem/math.hpp"
#include "dem/model.hpp"
#include "dem/world.hpp"

namespace dem::python {

namespace py = pybind11;

// Thrown by the bindings and translated by pybind11 into dem.Error (module.cpp registers it).
struct PyError : std::runtime_error {
  explicit PyError(const std::string& m) : std::runtime_error(m) {}
};

[[noreturn]] inline void raise(const std::string& message) { throw PyError(message); }
inline void check(const Status& s) {
  if (!s) raise(s.error().message);
}
template <class T>
T unwrap(Result<T>&& r) {
  if (!r) raise(r.error().message);
  return std::move(r.value());
}

// Quaternions cross the boundary as (w, x, y, z): Eigen's constructor order, and that of
// scipy's scalar-first convention. A quaternion that is not unit (to 1e-6) is refused rather
// than normalised, since it is most likely (x, y, z, w) by mistake.
Quat toQuat(const py::object& o);
py::array_t<double> fromQuat(const Quat& q);

// The World as Python holds it. A World is used from one thread at a time: while step() (or
// another call that releases the GIL) runs, every other call on the same World from another
// thread raises dem.Error instead of racing it. Several Worlds may step in parallel threads.
class WorldHandle {
 public:
  explicit WorldHandle(std::shared_ptr<const Model> model) : model_(model), world_(std::move(model)) {}
  WorldHandle(std::shared_ptr<const Model> model, World&& w)
      : model_(std::move(model)), world_(std::move(w)) {}
  // the shared Model the World was built from (World::model() gives only a reference)
  const std::shared_ptr<const Model>& model() const { return model_; }

  // The World for a call that holds the GIL throughout.
  World& use() {
    if (busy_.load(std::memory_order_acquire)) raise(kBusy);
    return world_;
  }
  // Marks the World busy for a call that releases the GIL (construct it with the GIL held).
  class Busy {
   public:
    explicit Busy(WorldHandle& h) : h_(h) {
      bool expected = false;
      if (!h_.busy_.compare_exchange_strong(expected, true)) raise(kBusy);
    }
    ~Busy() { h_.busy_.store(false, std::memory_order_release); }
    Busy(const Busy&) = delete;
    Busy& operator=(const Busy&) = delete;
    World& world() { return h_.world_; }

   private:
    WorldHandle& h_;
  };

 private:
  static constexpr const char* kBusy =
      "this World is in use by another thread (a World is used from one thread at a time)";
  std::shared_ptr<const Model> model_;
  World world_;
  std::atomic<bool> busy_{false};
};

// Runs f(world) with the World marked busy and the GIL released; a dem::Status it returns
// becomes dem.Error.
template <class F>
auto withoutGil(WorldHandle& h, F&& f) {
  WorldHandle::Busy busy(h);
  py::gil_scoped_release release;
  return f(busy.world());
}

void bindModelScene(py::module_& m);
void bindWorld(py::module_& m);
void bindParticles(py::module_& m, py::class_<WorldHandle>& world);
void bindBed(py::module_& m);
void bindTools(py::module_& m);
void bindStudies(py::module_& m);

}  // namespace dem::python
