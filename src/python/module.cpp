// The compiled half of the covsim package; covsim/__init__.py is its Python face.
#include <pybind11/stl.h>

#include <filesystem>
#include <string>

#include "bindings.hpp"
#include "covsim/app/simulation.hpp"
#include "covsim/io/assets.hpp"
#include "covsim/io/output_dir.hpp"
#include "covsim/io/scene.hpp"

namespace covsim::python {

PyObject* controller_error_type = nullptr;

namespace {

// The refusals name `covsim run`'s options; from Python the same choice is an argument.
std::string python_spelling(std::string message) {
  const std::string flag = "--overwrite";
  const std::string argument = "overwrite=True";
  for (std::size_t at = message.find(flag); at != std::string::npos;
       at = message.find(flag, at + argument.size())) {
    message.replace(at, flag.size(), argument);
  }
  return message;
}

}  // namespace

void bind_errors(py::module_& m) {
  // A class of the module, not a pybind11 exception wrapper: it takes attributes (robot,
  // step) and a __cause__ like any Python exception.
  controller_error_type =
      PyErr_NewExceptionWithDoc("covsim._covsim.ControllerError",
                                "A controller (a Python one, or the scene's) failed at a step: "
                                "the message names it, the robot(s) and the step. With `out`, "
                                "the run's folder was written with status failed.",
                                PyExc_RuntimeError, nullptr);
  m.attr("ControllerError") = py::handle(controller_error_type);
  // Scene errors name the file, the field and the reason: bad input, as for `covsim run`
  // (exit 2). Translators registered later are tried first.
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const SceneError& e) {
      PyErr_SetString(PyExc_ValueError, e.what());
    } catch (const OutputRefused& e) {
      PyErr_SetString(PyExc_FileExistsError, python_spelling(e.what()).c_str());
    } catch (const ControllerError& e) {
      PyErr_SetString(controller_error_type, e.what());
    }
  });
}

}  // namespace covsim::python

PYBIND11_MODULE(_covsim, m) {
  namespace py = pybind11;
  m.doc() = "covsim's C++ core: scenes, simulations, runs; use the covsim package.";
  // The CMake project's version, as `covsim --version` and summary.json give it.
  m.attr("__version__") = COVSIM_VERSION;
  covsim::python::bind_errors(m);
  covsim::python::bind_scene(m);
  covsim::python::bind_simulation(m);
  m.def(
      "add_asset_folder",
      [](const std::string& dir) { covsim::add_asset_folder(std::filesystem::path(dir)); },
      py::arg("dir"),
      "Adds a folder to the asset search path, after COVSIM_ASSET_PATH (the package adds the "
      "build tree's or the install's assets at import).");
  m.def(
      "asset_search_path",
      []() {
        std::vector<std::string> out;
        for (const auto& p : covsim::asset_search_path()) out.push_back(p.string());
        return out;
      },
      "The folders searched for covsim's assets (meshes), in order.");
}
