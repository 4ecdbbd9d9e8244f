// A Python object's command(obs) driving robots of a Simulation, through the same safety
// layer, limits and world as the scene's controller. It runs with the GIL held, on the
// Python thread that called step(); whatever it returns is checked before the world moves.
#pragma once

#include <pybind11/pybind11.h>

#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "covsim/app/simulation.hpp"

namespace covsim::python {

namespace py = pybind11;

class PythonController : public ExternalController {
 public:
  /// `dense_own_maps`: the simulation keeps its Q_i dense (own_map() views them). `owner`: the
  /// Simulation's Python object (borrowed), the base of the map views it hands out; the
  /// Simulation holds this controller, so it outlives every call.
  PythonController(py::object obj, const Simulation& sim, bool dense_own_maps, py::handle owner);

  /// Throws ControllerError naming the controller, the robots and the step when command()
  /// raises or returns anything but finite numbers of shape (k, 2); ControllerStop, holding
  /// the Python exception, when it raises one that is not an Exception (KeyboardInterrupt,
  /// SystemExit).
  void command(const TeamView& team, const std::vector<RobotView>& views,
               const std::function<ControlOutput(std::size_t)>& scene_command,
               std::vector<ControlOutput>& out) override;

  const std::string& name() const { return name_; }
  /// The Python exception command() raised at the last failure, if it raised one.
  const std::optional<py::error_already_set>& cause() const { return cause_; }

 private:
  py::object obj_;
  py::object method_;
  std::string name_;
  const Simulation& sim_;
  bool dense_own_maps_;
  py::handle owner_;
  std::optional<py::error_already_set> cause_;
};

/// Registers covsim.Observation, what command(obs) receives.
void bind_observation(py::module_& m);

}  // namespace covsim::python
