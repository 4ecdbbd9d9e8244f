#include "python_controller.hpp"

#include <pybind11/numpy.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <stdexcept>

#include "arrays.hpp"
#include "covsim/io/run_log.hpp"

namespace covsim::python {

using namespace pybind11::literals;

namespace {

// What command(obs) sees of its k robots at the start of a step. The views point into the
// simulation and are valid only during the call: a kept Observation's arrays stay (they are
// copies), its maps, neighbours and scene commands are refused afterwards.
class Observation {
 public:
  // `last`: the step before this one (the record of t = 0 before the first), whose commands
  // the cut flags describe.
  Observation(const TeamView& team, const std::vector<RobotView>& views,
              const std::function<ControlOutput(std::size_t)>& scene_command,
              std::int64_t step_number, const StepRecord& last, double body_radius,
              bool dense_own_maps, py::handle owner)
      : t(team.t),
        dt(team.dt),
        step(step_number),
        team_(&team),
        views_(&views),
        scene_command_(&scene_command),
        body_radius_(body_radius),
        dense_own_maps_(dense_own_maps),
        owner_(owner) {
    const std::size_t k = views.size();
    std::vector<std::size_t> robots;
    for (const RobotView& v : views) robots.push_back(v.id);
    CutFlags flags = cut_flags(last, robots);
    safety_modified = flags.safety_modified;
    deadlock = flags.deadlock;
    cuts = flags.cuts;
    py::array_t<std::int64_t> id_array(static_cast<py::ssize_t>(k));
    py::array_t<double> e_array(static_cast<py::ssize_t>(k));
    py::array_t<double> pose_array = new_matrix(k, 3);
    py::array_t<double> sum_array = new_matrix(k, 3);
    std::size_t rays = 0;
    for (const RobotView& v : views) rays = std::max(rays, v.rear->size());
    py::array_t<double> range_array = new_matrix(k, rays);
    py::array_t<double> bearing_array = new_matrix(k, rays);
    std::fill_n(range_array.mutable_data(), k * rays, std::numeric_limits<double>::quiet_NaN());
    std::fill_n(bearing_array.mutable_data(), k * rays, std::numeric_limits<double>::quiet_NaN());
    auto id = id_array.mutable_unchecked<1>();
    auto e_i = e_array.mutable_unchecked<1>();
    auto p = pose_array.mutable_unchecked<2>();
    auto s = sum_array.mutable_unchecked<2>();
    for (std::size_t j = 0; j < k; ++j) {
      const RobotView& v = views[j];
      const auto r = static_cast<py::ssize_t>(j);
      id(r) = static_cast<std::int64_t>(v.id);
      e_i(r) = v.own_map->error();
      p(r, 0) = v.pose.x;
      p(r, 1) = v.pose.y;
      p(r, 2) = v.pose.theta;
      s(r, 0) = v.sums->a1;
      s(r, 1) = v.sums->a2;
      s(r, 2) = v.sums->hS;
      fill_rear_ranges(*v.rear, range_array.mutable_data() + j * rays);
      for (std::size_t q = 0; q < v.rear->size(); ++q) {
        bearing_array.mutable_data()[j * rays + q] = (*v.rear)[q].bearing;
      }
    }
    ids = id_array;
    e = e_array;
    poses = pose_array;
    sums = sum_array;
    rear = range_array;
    rear_bearings = bearing_array;
  }

  void expire() { team_ = nullptr; }

  py::array global_map() const {
    check_live("global_map");
    const CoverageMap& g = *team_->global;
    return map_view(g.grid(), g.values().data(), owner_);
  }

  py::array own_map(std::size_t k) const {
    check_live("own_map()");
    return own_map_array(*view(k).own_map, dense_own_maps_, owner_);
  }

  // Robots and obstacles apart: a robot is a body of the profile's radius that moves, an
  // obstacle a cylinder that does not.
  py::list neighbours() const {
    check_live("neighbours");
    py::list all;
    for (const RobotView& v : *views_) {
      py::list robots, obstacles;
      for (const Neighbour& n : *v.neighbours) {
        py::dict d;
        d["id"] = n.id;
        d["position"] = py::make_tuple(n.position.x(), n.position.y());
        if (n.is_obstacle) {
          d["radius"] = n.radius;
          obstacles.append(d);
        } else {
          d["radius"] = body_radius_;
          d["velocity"] = py::make_tuple(n.velocity.x(), n.velocity.y());
          d["heading"] = n.heading;
          robots.append(d);
        }
      }
      py::dict one;
      one["robots"] = robots;
      one["obstacles"] = obstacles;
      all.append(one);
    }
    return all;
  }

  // The scene controller's answer for each robot, asked once a step (it keeps state).
  py::array_t<double> scene_commands() {
    check_live("scene_commands()");
    if (!scene_) {
      const std::size_t k = views_->size();
      py::array_t<double> a = new_matrix(k, 2);
      auto m = a.mutable_unchecked<2>();
      for (std::size_t j = 0; j < k; ++j) {
        const Command c = (*scene_command_)(j).cmd;
        m(static_cast<py::ssize_t>(j), 0) = c.u;
        m(static_cast<py::ssize_t>(j), 1) = c.omega;
      }
      scene_ = a;
    }
    return py::array_t<double>(scene_->attr("copy")());
  }

  double t, dt;
  std::int64_t step;
  py::object ids, e, poses, sums, rear, rear_bearings, safety_modified, deadlock, cuts;

 private:
  void check_live(const char* what) const {
    if (team_ == nullptr) {
      throw std::runtime_error(std::string("Observation.") + what +
                               " is only there during the command() call it was given to");
    }
  }
  const RobotView& view(std::size_t k) const {
    if (k >= views_->size()) {
      throw py::index_error("own_map(" + std::to_string(k) + "): the controller drives " +
                            std::to_string(views_->size()) + " robots");
    }
    return (*views_)[k];
  }

  const TeamView* team_;
  const std::vector<RobotView>* views_;
  const std::function<ControlOutput(std::size_t)>* scene_command_;
  double body_radius_;
  bool dense_own_maps_;
  py::handle owner_;
  std::optional<py::array_t<double>> scene_;
};

std::string robots_text(const std::vector<std::size_t>& ids) {
  if (ids.size() == 1) return "robot " + std::to_string(ids[0]);
  std::string s = "robots [";
  for (std::size_t j = 0; j < ids.size(); ++j) s += (j ? ", " : "") + std::to_string(ids[j]);
  return s + "]";
}

std::string shape_text(const py::array& a) {
  std::string s = "(";
  for (py::ssize_t d = 0; d < a.ndim(); ++d) {
    s += (d ? ", " : "") + std::to_string(a.shape(d));
  }
  return s + (a.ndim() == 1 ? ",)" : ")");
}

}  // namespace

PythonController::PythonController(py::object obj, const Simulation& sim, bool dense_own_maps,
                                   py::handle owner)
    : obj_(std::move(obj)), sim_(sim), dense_own_maps_(dense_own_maps), owner_(owner) {
  name_ = py::str(py::type::handle_of(obj_).attr("__name__"));
  if (!py::hasattr(obj_, "command") || !PyCallable_Check(obj_.attr("command").ptr())) {
    throw py::type_error("set_controller: " + name_ +
                         " has no method command(self, obs) returning (k, 2) [u, omega]");
  }
  method_ = obj_.attr("command");
}

void PythonController::command(const TeamView& team, const std::vector<RobotView>& views,
                               const std::function<ControlOutput(std::size_t)>& scene_command,
                               std::vector<ControlOutput>& out) {
  cause_.reset();
  const std::int64_t step = sim_.steps() + 1;
  std::vector<std::size_t> ids;
  for (const RobotView& v : views) ids.push_back(v.id);
  const std::size_t k = ids.size();
  const std::string who = "python controller " + name_ + ": command()";
  const std::string when =
      " at step " + std::to_string(step) + " (t = " + format_double(team.t) + " s)";
  auto fail = [&](const std::string& what, std::size_t robot) -> ControllerError {
    return ControllerError(who + " " + what, robot, step);
  };

  auto obs =
      std::make_shared<Observation>(team, views, scene_command, step, sim_.record(),
                                    sim_.scene().profile.body_radius, dense_own_maps_, owner_);
  auto error_text = [](const py::error_already_set& e) {
    const std::string type = py::str(e.type().attr("__name__"));
    const std::string message = py::str(e.value());
    return type + (message.empty() ? "" : ": " + message);
  };
  // KeyboardInterrupt and SystemExit (what `except Exception` lets through) ask to stop: no
  // controller failed, and the caller of step() gets them as themselves.
  auto stop_if_asked = [](const py::error_already_set& e) {
    if (!e.matches(PyExc_Exception)) {
      throw ControllerStop(py::str(e.type().attr("__name__")), std::make_exception_ptr(e));
    }
  };
  const std::size_t first = ids.empty() ? 0 : ids[0];
  py::object result;
  try {
    result = method_(py::cast(obs));
  } catch (py::error_already_set& e) {
    obs->expire();
    stop_if_asked(e);
    cause_ = e;
    throw fail("raised " + error_text(e) + " for " + robots_text(ids) + when, first);
  }
  obs->expire();
  py::array values;
  try {
    values = py::module_::import("numpy").attr("asarray")(result, "dtype"_a = "float64");
  } catch (py::error_already_set& e) {
    stop_if_asked(e);
    cause_ = e;
    throw fail("returned something that is not numbers (" + error_text(e) + ") for " +
                   robots_text(ids) + when + "; expected (" + std::to_string(k) +
                   ", 2) of [u, omega]",
               first);
  }
  if (values.ndim() != 2 || values.shape(0) != static_cast<py::ssize_t>(k) ||
      values.shape(1) != 2) {
    throw fail("returned shape " + shape_text(values) + " for " + robots_text(ids) + when +
                   "; expected (" + std::to_string(k) + ", 2) of [u, omega]",
               first);
  }
  const auto m = py::array_t<double>(values).unchecked<2>();
  std::vector<std::size_t> bad;
  std::string bad_values;
  for (std::size_t j = 0; j < k; ++j) {
    const double u = m(static_cast<py::ssize_t>(j), 0);
    const double omega = m(static_cast<py::ssize_t>(j), 1);
    if (!std::isfinite(u) || !std::isfinite(omega)) {
      bad.push_back(ids[j]);
      bad_values += (bad_values.empty() ? "" : "; ") + std::string("robot ") +
                    std::to_string(ids[j]) + ": u = " + format_double(u) +
                    ", omega = " + format_double(omega);
    }
    out[j].cmd = {u, omega};
  }
  if (!bad.empty()) {
    throw fail(
        "returned a non-finite command for " + robots_text(bad) + when + " (" + bad_values + ")",
        bad[0]);
  }
}

void bind_observation(py::module_& m) {
  py::class_<Observation, std::shared_ptr<Observation>>(m, "Observation", R"doc(
What a Python controller's command(obs) knows of its k robots at the start of a step
[t, t + dt]; row j of every array (and entry j of cuts, neighbours) is robot ids[j]. The
arrays are copies; global_map,
own_map(), neighbours and scene_commands() only work during the call.)doc")
      .def_readonly("t", &Observation::t, "The step's start, s.")
      .def_readonly("dt", &Observation::dt, "The step, s.")
      .def_readonly("step", &Observation::step, "The step's number (1 for the first).")
      .def_readonly("ids", &Observation::ids, "(k,) int64: the robots, in id order.")
      .def_readonly("poses", &Observation::poses, "(k, 3) float64: [x, y, theta], m and rad.")
      .def_readonly("e", &Observation::e, "(k,) float64: each robot's coverage error e_i, m^2.")
      .def_readonly("sums", &Observation::sums,
                    "(k, 3) float64: the footprint integrals [a1, a2, hS] of the coverage law "
                    "at the pose, against the map its law uses.")
      .def_readonly("rear", &Observation::rear,
                    "(k, m) float64: the rear proximity fan's ranges, m; NaN: no return.")
      .def_readonly("rear_bearings", &Observation::rear_bearings,
                    "(k, m) float64: each rear ray's bearing in the body frame, rad.")
      .def_property_readonly("global_map", &Observation::global_map,
                             "(ny, nx) float32 read-only view of the global map Q.")
      .def("own_map", &Observation::own_map, py::arg("k"),
           "(ny, nx) float32 map Q_i of robot ids[k]: a read-only view with dense own maps, "
           "else a copy.")
      .def_readonly("safety_modified", &Observation::safety_modified,
                    "(k,) bool: the safety layer changed the robot's command of the last step "
                    "(safe mode; `safety` in timeseries.csv's cuts).")
      .def_readonly("deadlock", &Observation::deadlock,
                    "(k,) bool: the safety layer's deadlock rule steered the robot over the "
                    "last step (`deadlock` in the cuts).")
      .def_readonly("cuts", &Observation::cuts,
                    "k str: the rules that changed each robot's command of the last step, as "
                    "timeseries.csv's `cuts` ('' when none did).")
      .def_property_readonly(
          "neighbours", &Observation::neighbours,
          "Per robot, a dict of what is within its detection radius, as it perceives it: "
          "'robots', a list of dicts (id, position, velocity, heading, radius: the body's), "
          "and 'obstacles', a list of dicts (id, position: the centre, radius).")
      .def("scene_commands", &Observation::scene_commands,
           "(k, 2) float64 [u, omega]: what the scene's own controller asks of these robots "
           "this step. A robot given back exactly this command keeps the scene controller's "
           "mode labels in the logs; others are logged as 'external'.");
}

}  // namespace covsim::python
