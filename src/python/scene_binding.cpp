#include <pybind11/stl.h>

#include <algorithm>
#include <optional>

#include "bindings.hpp"

namespace covsim::python {

namespace {

std::vector<Override> parse_overrides(const std::vector<std::string>& texts) {
  std::vector<Override> out;
  out.reserve(texts.size());
  for (const std::string& t : texts) out.push_back(parse_override(t));
  return out;
}

std::shared_ptr<LoadedScene> loaded(Scene s, std::vector<Override> overrides) {
  return std::make_shared<LoadedScene>(LoadedScene{std::move(s), std::move(overrides)});
}

// The largest |u| and |omega| a robot can be given: the scene's limits, and a real drive's
// top speeds (its wheels' and its maker's); None where nothing bounds them (the ideal
// profile without limits).
py::tuple command_bounds(const Scene& s) {
  std::optional<double> u = s.limits.u_max, omega = s.limits.omega_max;
  const RobotProfile& p = s.profile;
  if (!p.ideal) {
    const double wheel = p.max_wheel_speed * p.wheel_radius;
    const double track = p.track_width * p.wheel_separation_multiplier;
    const double u_drive = std::min(p.max_linear_velocity, wheel);
    const double omega_drive = std::min(p.max_angular_velocity, 2.0 * wheel / track);
    u = u ? std::min(*u, u_drive) : u_drive;
    omega = omega ? std::min(*omega, omega_drive) : omega_drive;
  }
  auto value = [](const std::optional<double>& v) { return v ? py::cast(*v) : py::none(); };
  return py::make_tuple(value(u), value(omega));
}

}  // namespace

void bind_scene(py::module_& m) {
  py::class_<LoadedScene, std::shared_ptr<LoadedScene>>(m, "Scene", R"doc(
A resolved scene: the file's settings with the overrides applied, placement turned into
poses, validated. Read-only; covsim.load_scene makes one.)doc")
      .def_property_readonly(
          "name", [](const LoadedScene& s) { return s.scene.name; },
          "The scene's name (its output folder's).")
      .def_property_readonly(
          "source", [](const LoadedScene& s) { return s.scene.source_path; },
          "The file it came from ('<dict>' for a dict).")
      .def_property_readonly(
          "seed", [](const LoadedScene& s) { return s.scene.seed; }, "The random seed.")
      .def_property_readonly(
          "dt", [](const LoadedScene& s) { return s.scene.dt; }, "The time step, s.")
      .def_property_readonly(
          "duration", [](const LoadedScene& s) { return s.scene.duration; }, "The run's length, s.")
      .def_property_readonly(
          "robot_count", [](const LoadedScene& s) { return s.scene.robots.size(); },
          "How many robots.")
      .def_property_readonly(
          "stop_when_covered", [](const LoadedScene& s) { return s.scene.stop_when_covered; },
          "Whether a run ends once E <= covered_threshold.")
      .def_property_readonly(
          "covered_threshold", [](const LoadedScene& s) { return s.scene.covered_threshold; },
          "The E at which D counts as covered.")
      .def_property_readonly(
          "body_radius", [](const LoadedScene& s) { return s.scene.profile.body_radius; },
          "The robots' body radius, m (robots.body_radius, else the profile's).")
      .def_property_readonly(
          "sensing_range", [](const LoadedScene& s) { return s.scene.sensing.R; },
          "R, m: the footprint's and the rear fan's range.")
      .def_property_readonly(
          "rear_rays", [](const LoadedScene& s) { return s.scene.rear_rays; },
          "Rays of each robot's rear proximity fan.")
      .def_property_readonly(
          "command_bounds", [](const LoadedScene& s) { return command_bounds(s.scene); },
          "(u_max, omega_max): the largest |u| (m/s) and |omega| (rad/s) a robot moves "
          "with, from the scene's limits and the profile's wheels and top speeds; None where "
          "nothing bounds it (the ideal profile without limits).")
      .def_property_readonly(
          "domain",
          [](const LoadedScene& s) {
            const Domain& d = s.scene.domain;
            return py::make_tuple(d.xmin, d.ymin, d.xmax, d.ymax);
          },
          "D as (xmin, ymin, xmax, ymax), m.")
      .def_property_readonly(
          "controller", [](const LoadedScene& s) { return to_string(s.scene.controller); },
          "The scene's controller (its `controller:` key).")
      .def_property_readonly(
          "overrides",
          [](const LoadedScene& s) {
            std::vector<std::string> out;
            for (const Override& o : s.overrides) out.push_back(o.path + "=" + o.value);
            return out;
          },
          "The overrides it was loaded with, as 'key.path=value'.")
      .def(
          "to_yaml", [](const LoadedScene& s) { return scene_to_yaml(s.scene); },
          "The resolved scene as YAML (what a run writes as scene.yaml; it loads back to the "
          "same scene).")
      .def(
          "hash", [](const LoadedScene& s) { return scene_hash(s.scene); },
          "The scene's hash (summary.json's scene_hash).")
      .def("__repr__", [](const LoadedScene& s) {
        return "<covsim.Scene '" + s.scene.name + "' from " + s.scene.source_path + ": " +
               std::to_string(s.scene.robots.size()) + " robots, seed " +
               std::to_string(s.scene.seed) + ">";
      });

  m.def(
      "load_scene_file",
      [](const std::string& path, const std::vector<std::string>& overrides) {
        std::vector<Override> o = parse_overrides(overrides);
        return loaded(load_scene(path, o), o);
      },
      py::arg("path"), py::arg("overrides") = std::vector<std::string>{},
      "Loads a scene file with 'key.path=value' overrides; covsim.load_scene is the friendly "
      "form.");
  m.def(
      "load_scene_text",
      [](const std::string& text, const std::string& origin,
         const std::vector<std::string>& overrides) {
        std::vector<Override> o = parse_overrides(overrides);
        return loaded(load_scene_text(text, origin, o), o);
      },
      py::arg("text"), py::arg("origin"), py::arg("overrides") = std::vector<std::string>{},
      "Loads a scene from YAML text; `origin` names it in messages.");
}

}  // namespace covsim::python
