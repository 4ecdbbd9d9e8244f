// The parts of the _covsim module, each defined in its own file and put together in module.cpp.
#pragma once

#include <pybind11/pybind11.h>

#include <memory>
#include <vector>

#include "covsim/io/scene.hpp"

namespace covsim::python {

namespace py = pybind11;

/// A resolved scene and the overrides it was loaded with (the run's summary.json lists them).
struct LoadedScene {
  Scene scene;
  std::vector<Override> overrides;
};

/// covsim.ControllerError (a RuntimeError): a Python controller failed; set by bind_errors.
extern PyObject* controller_error_type;

void bind_errors(py::module_& m);
void bind_scene(py::module_& m);
void bind_simulation(py::module_& m);

}  // namespace covsim::python
