#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include <algorithm>
#include <cmath>
#include <exception>
#include <iostream>
#include <limits>
#include <memory>
#include <numeric>
#include <optional>
#include <streambuf>
#include <string>
#include <utility>
#include <vector>

#include "arrays.hpp"
#include "bindings.hpp"
#include "covsim/app/render_options.hpp"
#include "covsim/app/resources.hpp"
#include "covsim/app/run.hpp"
#include "covsim/app/scene_check.hpp"
#include "covsim/app/simulation.hpp"
#include "covsim/io/heatmap.hpp"
#include "covsim/io/run_log.hpp"
#include "covsim/render/renderer.hpp"
#include "python_controller.hpp"

namespace covsim::python {

namespace {

// (H, W, 3) RGB copy of a BGR image.
py::array_t<std::uint8_t> rgb_array(const BgrImage& img) {
  py::array_t<std::uint8_t> a({static_cast<py::ssize_t>(img.height),
                               static_cast<py::ssize_t>(img.width), static_cast<py::ssize_t>(3)});
  std::uint8_t* out = a.mutable_data();
  const std::size_t n = static_cast<std::size_t>(img.width) * static_cast<std::size_t>(img.height);
  for (std::size_t p = 0; p < n; ++p) {
    out[3 * p + 0] = img.pixels[3 * p + 2];
    out[3 * p + 1] = img.pixels[3 * p + 1];
    out[3 * p + 2] = img.pixels[3 * p + 0];
  }
  return a;
}

// What a run says on std::cout and std::cerr (its warnings, the replaced run, the folder it
// wrote, an interruption) is for the command line: with quiet, Python gets its errors as
// exceptions and the warnings in summary.json, and nothing is printed. The run's own quiet
// turns off its progress, which it writes with stdio. The streams are the process's: a
// controller's command() may let another thread step another quiet simulation meanwhile, so
// the first to silence them saves them and the last to finish puts them back (the GIL is held
// throughout, which orders the counts).
class Silence {
 public:
  explicit Silence(bool on) : on_(on) {
    if (!on_ || depth_++ > 0) return;
    out_ = std::cout.rdbuf(&null());
    err_ = std::cerr.rdbuf(&null());
  }
  ~Silence() {
    if (!on_ || --depth_ > 0) return;
    std::cout.rdbuf(out_);
    std::cerr.rdbuf(err_);
  }
  Silence(const Silence&) = delete;
  Silence& operator=(const Silence&) = delete;

 private:
  struct Null : std::streambuf {
    int overflow(int c) override { return traits_type::not_eof(c); }
  };
  // Never destroyed: the streams may still point at it while the process exits.
  static Null& null() {
    static Null* const n = new Null;
    return *n;
  }
  bool on_;
  static inline int depth_ = 0;
  static inline std::streambuf* out_ = nullptr;
  static inline std::streambuf* err_ = nullptr;
};

// The commands of set_commands(): robots driven as a Python controller's would be, by
// commands given ahead of the step instead of asked for during it.
class GivenCommands : public ExternalController {
 public:
  void command(const TeamView&, const std::vector<RobotView>& views,
               const std::function<ControlOutput(std::size_t)>&,
               std::vector<ControlOutput>& out) override {
    for (std::size_t k = 0; k < views.size(); ++k) out[k].cmd = commands[views[k].id];
  }
  std::vector<Command> commands;  ///< by robot index; read for the robots driven
};

std::string type_name(py::handle h) { return py::str(py::type::handle_of(h).attr("__name__")); }

// set_commands' ids: robot indices, each a real integer (not a bool, not a float that happens
// to be whole), each a robot of the scene, none twice.
std::vector<std::size_t> robot_ids(py::handle ids, std::size_t n) {
  auto robots = [n] {
    return "the scene has " + std::to_string(n) + " robots (0 to " + std::to_string(n - 1) + ")";
  };
  // A NumPy array of any shape has __index__; only a 0-d one is one number.
  auto zero_d = [](py::handle h) {
    return py::isinstance<py::array>(h) && py::reinterpret_borrow<py::array>(h).ndim() == 0;
  };
  if (py::isinstance<py::str>(ids) || py::isinstance<py::bytes>(ids) || zero_d(ids) ||
      !py::isinstance<py::iterable>(ids)) {
    throw py::type_error("set_commands(ids, commands): ids = " + py::repr(ids).cast<std::string>() +
                         " (" + type_name(ids) +
                         ") is not a sequence of robot indices such as [0, 2]");
  }
  const py::object numpy_bool = py::module_::import("numpy").attr("bool_");
  std::vector<std::size_t> out;
  std::vector<std::size_t> first(n, n);  // where each robot is first named
  for (py::handle item : ids) {
    // Made only for a message: a repr for every id would cost more than the rest of a call.
    auto at = [&] {
      return "ids[" + std::to_string(out.size()) + "] = " + py::repr(item).cast<std::string>();
    };
    if (PyBool_Check(item.ptr()) || py::isinstance(item, numpy_bool) ||
        !PyIndex_Check(item.ptr()) || (py::isinstance<py::array>(item) && !zero_d(item))) {
      throw py::type_error("set_commands(ids, commands): " + at() + " (" + type_name(item) +
                           ") is not a robot index (an int)");
    }
    const auto index = py::reinterpret_steal<py::object>(PyNumber_Index(item.ptr()));
    if (!index) throw py::error_already_set();
    int overflow = 0;
    const long long v = PyLong_AsLongLongAndOverflow(index.ptr(), &overflow);
    if (overflow < 0 || (overflow == 0 && v < 0)) {
      throw py::value_error("set_commands(ids, commands): " + at() +
                            " is negative; robot indices count from 0: " + robots());
    }
    if (overflow > 0 || static_cast<unsigned long long>(v) >= n) {
      throw py::value_error("set_commands(ids, commands): " + at() + " is no robot: " + robots());
    }
    const auto i = static_cast<std::size_t>(v);
    if (first[i] < n) {
      throw py::value_error("set_commands(ids, commands): " + at() + " is named twice (also ids[" +
                            std::to_string(first[i]) + "]): each robot gets one command");
    }
    first[i] = out.size();
    out.push_back(i);
  }
  return out;
}

// set_commands' commands: (k, 2) finite numbers, row j for ids[j].
std::vector<Command> given_commands(py::handle commands, const std::vector<std::size_t>& ids) {
  const std::string expected =
      "expected (" + std::to_string(ids.size()) + ", 2) [u, omega], a row for each of ids";
  py::module_ np = py::module_::import("numpy");
  py::array a;
  try {
    a = np.attr("asarray")(commands);
  } catch (py::error_already_set& e) {
    throw py::type_error("set_commands(ids, commands): commands could not be read as an array (" +
                         std::string(py::str(e.value())) + "); " + expected);
  }
  const char kind = a.dtype().kind();
  // Text, objects and booleans are no speeds (NumPy would read "0.5" as 0.5 and True as 1).
  if (kind != 'f' && kind != 'i' && kind != 'u') {
    throw py::type_error("set_commands(ids, commands): commands holds " +
                         std::string(py::str(a.dtype())) + " values, not numbers; " + expected);
  }
  const bool empty = ids.empty() && a.size() == 0;
  if (!empty &&
      (a.ndim() != 2 || a.shape(0) != static_cast<py::ssize_t>(ids.size()) || a.shape(1) != 2)) {
    std::string shape = "(";
    for (py::ssize_t d = 0; d < a.ndim(); ++d)
      shape += (d ? ", " : "") + std::to_string(a.shape(d));
    shape += a.ndim() == 1 ? ",)" : ")";
    throw py::value_error("set_commands(ids, commands): commands has shape " + shape +
                          " for len(ids) = " + std::to_string(ids.size()) + "; " + expected);
  }
  std::vector<Command> out;
  if (empty) return out;
  const auto m = py::array_t<double, py::array::forcecast>(a).unchecked<2>();
  for (std::size_t j = 0; j < ids.size(); ++j) {
    const double u = m(static_cast<py::ssize_t>(j), 0);
    const double omega = m(static_cast<py::ssize_t>(j), 1);
    if (!std::isfinite(u) || !std::isfinite(omega)) {
      throw py::value_error("set_commands(ids, commands): commands[" + std::to_string(j) + "] = [" +
                            format_double(u) + ", " + format_double(omega) + "] for robot " +
                            std::to_string(ids[j]) + " is not finite: u in m/s and omega in rad/s");
    }
    out.push_back({u, omega});
  }
  return out;
}

struct SimulationArgs {
  int threads = 1;
  std::optional<std::string> out;
  bool overwrite = false;
  bool render = false;
  std::optional<int> device;
  bool dense_own_maps = true;
  bool quiet = true;
  std::vector<std::string> command_line;
};

// A bare Simulation, or (with `out`) a Run that writes a run folder as `covsim run` does.
class PySimulation {
 public:
  PySimulation(std::shared_ptr<LoadedScene> scene, const SimulationArgs& a)
      : scene_(std::move(scene)),
        device_(a.device),
        dense_own_maps_(a.dense_own_maps),
        quiet_(a.quiet),
        total_steps_(std::llround(scene_->scene.duration / scene_->scene.dt)) {
    if (a.out) {
      RunOptions opt;
      opt.out_dir = *a.out;
      opt.threads = a.threads;
      opt.quiet = a.quiet;
      opt.render = a.render;
      opt.device = a.device;
      opt.overwrite = a.overwrite;
      opt.dense_own_maps = a.dense_own_maps;
      opt.command_line = a.command_line;
      opt.overrides = scene_->overrides;
      opt.memory = MemoryLimit{default_memory_limit(), "half of physical memory"};
      {
        Silence quiet(quiet_);
        run_ = std::make_unique<Run>(scene_->scene, opt);
      }
      folder_ = run_->folder().string();
      warnings_ = run_->warnings();
    } else {
      warnings_ =
          validate(scene_->scene,
                   {a.render, MemoryLimit{default_memory_limit(), "half of physical memory"}});
      SimulationOptions opt;
      opt.threads = a.threads;
      opt.device = a.device;
      opt.dense_own_maps = a.dense_own_maps;
      // The camera perception renders on the renderer that render_camera and render_overview
      // use: one EGL context.
      if (scene_->scene.perception == PerceptionSource::camera)
        renderer_ = open_renderer(scene_->scene, true, device_);
      opt.renderer = renderer_;
      bare_ = std::make_unique<Simulation>(scene_->scene, opt);
      bare_over_ = total_steps_ <= 0;
    }
  }

  const Simulation& sim() const { return bare_ ? *bare_ : run_->simulation(); }
  Simulation& sim() { return const_cast<Simulation&>(std::as_const(*this).sim()); }

  /// n steps, or fewer if the run ends; false once it is over, as a run's step is: the
  /// duration reached, or D covered with stop_when_covered. A run that ends writes its folder.
  bool step(std::int64_t n) {
    refuse_nested("step()");
    check_open();
    if (n < 0)
      throw py::value_error("step(n): n = " + std::to_string(n) +
                            " is negative; n counts steps to take");
    const CommandsLapse lapse(*this);
    for (std::int64_t k = 0; k < n; ++k) {
      if (!step_once()) return false;
      if (k % 256 == 255) check_signals();
    }
    return true;
  }

  /// Steps until t >= until (default: the scene's duration) or, with until_covered, E <=
  /// covered_threshold, and no further than the run's end, whose folder it then writes.
  void run(std::optional<double> until, bool until_covered) {
    refuse_nested("run()");
    check_open();
    const Scene& s = scene_->scene;
    const double end = until.value_or(s.duration);
    if (!std::isfinite(end))
      throw py::value_error("run(until): until = " + format_double(end) +
                            " is not a finite time in seconds");
    if (end < sim().time() - 1e-9)
      throw py::value_error(
          "run(until): until = " + format_double(end) +
          " s is before the simulation's time, t = " + format_double(sim().time()) + " s");
    const CommandsLapse lapse(*this);
    std::int64_t k = 0;
    while (sim().time() < end - 1e-9 &&
           !(until_covered && sim().global_error() <= s.covered_threshold)) {
      if (!step_once()) return;
      if (++k % 256 == 0) check_signals();
    }
  }

  /// Writes the run's folder (nothing for a bare simulation); again: nothing. A failed run
  /// raises after writing it.
  void close() {
    refuse_nested("close()");
    if (!run_ || finished_) return;
    finished_ = true;
    Silence quiet(quiet_);
    try {
      run_->finish();
    } catch (const ControllerError& e) {
      raise_controller_error(e);
    }
  }

  /// Stops the run as failed and writes its folder (the run's own error is not raised).
  void abort(const std::string& why) {
    refuse_nested("_abort()");
    if (!run_ || finished_) return;
    finished_ = true;
    Silence quiet(quiet_);
    run_->fail(why);
    try {
      run_->finish();
    } catch (const std::runtime_error&) {
      // A failed run's finish() says it failed; the caller raises its own error.
    }
  }

  /// Stops the run as interrupted (as SIGINT stops `covsim run`) and writes its folder.
  void interrupt(const std::string& by) {
    refuse_nested("_interrupt()");
    if (!run_ || finished_) return;
    run_->interrupt(by);
    close();
  }

  void set_controller(py::handle self, py::object obj,
                      std::optional<std::vector<std::size_t>> robots) {
    refuse_nested("set_controller()");
    if (commands_set_)
      throw std::runtime_error(
          "set_controller(): commands given by set_commands() wait for the next step() or "
          "run(); take that step, or clear them with set_commands([], []), first");
    if (obj.is_none()) {
      sim().drive(nullptr);
      controller_.reset();
      return;
    }
    auto c = std::make_shared<PythonController>(std::move(obj), sim(), dense_own_maps_, self);
    sim().drive(c, robots.value_or(std::vector<std::size_t>{}));
    controller_ = c;
  }

  /// The robots `ids` take `commands` over every step of the next step() or run() call, the
  /// others the scene controller's; none (empty ids) clears commands given before.
  void set_commands(py::handle ids, py::handle commands) {
    refuse_nested("set_commands()");
    check_open();
    if (controller_) {
      throw std::runtime_error("set_commands(): the Python controller " + controller_->name() +
                               " drives robots (set_controller()); set_controller(None) gives "
                               "them back first");
    }
    const std::vector<std::size_t> robots = robot_ids(ids, scene_->scene.robots.size());
    const std::vector<Command> c = given_commands(commands, robots);
    if (robots.empty()) {
      clear_commands();
      return;
    }
    given_->commands.assign(scene_->scene.robots.size(), Command{});
    for (std::size_t j = 0; j < robots.size(); ++j) given_->commands[robots[j]] = c[j];
    sim().drive(given_, robots);
    commands_set_ = true;
  }

  std::optional<std::string> out() const {
    return folder_.empty() ? std::nullopt : std::optional(folder_);
  }
  bool closed() const { return finished_; }
  const std::vector<std::string>& warnings() const { return warnings_; }
  bool dense_own_maps() const { return dense_own_maps_; }
  const Scene& scene() const { return scene_->scene; }
  std::shared_ptr<LoadedScene> loaded_scene() const { return scene_; }

  Renderer& renderer() {
    // A run that renders frames (a camera perception needs them) has its renderer: draw on it.
    if (!renderer_ && run_) renderer_ = run_->renderer();
    if (!renderer_) renderer_ = open_renderer(scene_->scene, true, device_);
    return *renderer_;
  }

  RenderScene render_scene() const {
    return covsim::render_scene(scene_->scene, sim().record().poses, sim().record().waypoints);
  }

 private:
  void check_open() const {
    if (finished_) {
      throw std::runtime_error("the run into " + folder_ + " is closed: it takes no more steps");
    }
  }

  // command() runs inside the step, on this thread: a step taken from there would begin while
  // the world, the maps and the run's records are halfway through this one.
  void refuse_nested(const char* what) const {
    if (!in_step_) return;
    throw std::runtime_error(std::string("Simulation.") + what +
                             " called from inside a controller's command(): the step that "
                             "called command() is not finished; command() returns the robots' "
                             "commands, and the next step waits until step() or run() returns");
  }

  // A KeyboardInterrupt (Ctrl-C) or SystemExit from a signal handler ends a run as SIGINT
  // ends `covsim run`; other errors leave it open.
  void check_signals() {
    if (PyErr_CheckSignals() == 0) return;
    py::error_already_set e;
    if (!e.matches(PyExc_Exception)) interrupt(py::str(e.type().attr("__name__")));
    throw e;
  }

  // One step; false once the run is over, which then writes its folder.
  bool step_once() {
    if (run_) {
      Silence quiet(quiet_);
      bool stepped = false;
      try {
        const InStep guard(in_step_);
        stepped = run_->step();
      } catch (const ControllerStop& e) {
        interrupt(e.what());
        std::rethrow_exception(e.original);
      }
      if (stepped && !run_->over()) return true;
      close();
      return false;
    }
    if (bare_over_) return false;
    try {
      const InStep guard(in_step_);
      bare_->step();
    } catch (const ControllerError& e) {
      raise_controller_error(e);
    } catch (const ControllerStop& e) {
      std::rethrow_exception(e.original);
    }
    // Where Run::step ends a run, so that both end at the same step.
    const Scene& s = scene_->scene;
    bare_over_ = bare_->steps() >= total_steps_ ||
                 (s.stop_when_covered && bare_->global_error() <= s.covered_threshold);
    return !bare_over_;
  }

  void clear_commands() {
    if (!commands_set_) return;
    sim().drive(nullptr);
    commands_set_ = false;
  }

  // The commands of set_commands() hold for one stepping call, however it ends.
  struct CommandsLapse {
    explicit CommandsLapse(PySimulation& s) : s_(s) {}
    ~CommandsLapse() { s_.clear_commands(); }
    CommandsLapse(const CommandsLapse&) = delete;
    CommandsLapse& operator=(const CommandsLapse&) = delete;
    PySimulation& s_;
  };

  struct InStep {
    explicit InStep(bool& flag) : flag_(flag) { flag_ = true; }
    ~InStep() { flag_ = false; }
    InStep(const InStep&) = delete;
    InStep& operator=(const InStep&) = delete;
    bool& flag_;
  };

  // covsim.ControllerError with the robot and the step, chained to the Python exception
  // that caused it.
  [[noreturn]] void raise_controller_error(const ControllerError& e) {
    py::object error = py::reinterpret_borrow<py::object>(controller_error_type)(e.what());
    error.attr("robot") = e.robot;
    error.attr("step") = e.step;
    if (controller_ && controller_->cause())
      error.attr("__cause__") = controller_->cause()->value();
    PyErr_SetObject(controller_error_type, error.ptr());
    throw py::error_already_set();
  }

  std::shared_ptr<LoadedScene> scene_;
  std::optional<int> device_;
  bool dense_own_maps_;
  bool quiet_;
  std::int64_t total_steps_;
  bool bare_over_ = false;
  bool in_step_ = false;
  std::unique_ptr<Simulation> bare_;
  std::unique_ptr<Run> run_;
  bool finished_ = false;
  std::string folder_;
  std::vector<std::string> warnings_;
  std::shared_ptr<PythonController> controller_;
  std::shared_ptr<GivenCommands> given_ = std::make_shared<GivenCommands>();
  bool commands_set_ = false;
  std::shared_ptr<Renderer> renderer_;
};

py::array_t<double> command_array(const StepRecord& rec, bool wanted) {
  py::array_t<double> a = new_matrix(rec.robots.size(), 2);
  auto m = a.mutable_unchecked<2>();
  for (std::size_t i = 0; i < rec.robots.size(); ++i) {
    const Command& c = wanted ? rec.robots[i].wanted : rec.robots[i].cmd;
    m(static_cast<py::ssize_t>(i), 0) = c.u;
    m(static_cast<py::ssize_t>(i), 1) = c.omega;
  }
  return a;
}

// covsim.env's observations, (n, 11 + m + 2k) (docs/python.md, "Environments"): per robot
// x, y, cos theta, sin theta, the last step's u and omega, e_i, E, t / duration, the safety
// and deadlock flags, the rear fan's m ranges (R where a ray has no return), and the offsets
// (dx, dy) to its k nearest other robots, nearest first (ties by index). Made here, not in
// NumPy: a dozen small array operations a step would cost the environment more than the
// 10 % of a step it may add.
py::array_t<double> env_observations(const PySimulation& s, std::size_t k) {
  const Scene& scene = s.scene();
  const StepRecord& rec = s.sim().record();
  const std::size_t n = scene.robots.size();
  if (k >= n)
    throw py::value_error("_env_observations(k): k = " + std::to_string(k) + " nearest of " +
                          std::to_string(n - 1) + " other robots");
  const auto m = static_cast<std::size_t>(scene.rear_rays);
  const std::size_t d = 11 + m + 2 * k;
  py::array_t<double> a = new_matrix(n, d);
  double* out = a.mutable_data();
  const double fraction =
      scene.duration > 0.0 ? std::min(s.sim().time() / scene.duration, 1.0) : 1.0;
  std::vector<std::pair<double, std::size_t>> others;
  for (std::size_t i = 0; i < n; ++i) {
    double* row = out + i * d;
    const Pose& q = rec.poses[i];
    const RobotStep& r = rec.robots[i];
    for (double v : {q.x, q.y, std::cos(q.theta), std::sin(q.theta), r.cmd.u, r.cmd.omega, rec.e[i],
                     rec.E, fraction, r.safety_modified ? 1.0 : 0.0, r.deadlock ? 1.0 : 0.0})
      *row++ = v;
    const std::vector<RearReading>& rear = s.sim().rear(i);
    for (std::size_t j = 0; j < m; ++j)
      row[j] = j < rear.size() && rear[j].range ? *rear[j].range : scene.sensing.R;
    row += m;
    others.clear();
    for (std::size_t j = 0; j < n; ++j) {
      if (j == i) continue;
      const double dx = rec.poses[j].x - q.x, dy = rec.poses[j].y - q.y;
      others.emplace_back(dx * dx + dy * dy, j);
    }
    std::partial_sort(others.begin(), others.begin() + static_cast<std::ptrdiff_t>(k),
                      others.end());
    for (std::size_t j = 0; j < k; ++j) {
      const Pose& p = rec.poses[others[j].second];
      *row++ = p.x - q.x;
      *row++ = p.y - q.y;
    }
  }
  return a;
}

std::vector<std::size_t> all_robots(const PySimulation& s) {
  std::vector<std::size_t> ids(s.scene().robots.size());
  std::iota(ids.begin(), ids.end(), std::size_t{0});
  return ids;
}

// Construction, stepping, the controllers and closing: the run as a whole.
void bind_lifecycle(py::class_<PySimulation>& cls) {
  cls.def(py::init([](std::shared_ptr<LoadedScene> scene, int threads,
                      std::optional<std::string> out, bool overwrite, bool render,
                      std::optional<int> device, bool dense_own_maps, bool quiet,
                      std::vector<std::string> command_line) {
            // As covsim run --threads takes them.
            if (threads < 1 || threads > 256)
              throw py::value_error("threads = " + std::to_string(threads) +
                                    " is outside 1 to 256 (threads of the footprint passes)");
            SimulationArgs a{threads,   out,
                             overwrite, render,
                             device,    dense_own_maps,
                             quiet,     std::move(command_line)};
            return std::make_unique<PySimulation>(std::move(scene), a);
          }),
          py::arg("scene"), py::kw_only(), py::arg("threads") = 1, py::arg("out") = py::none(),
          py::arg("overwrite") = false, py::arg("render") = false, py::arg("device") = py::none(),
          py::arg("dense_own_maps") = true, py::arg("quiet") = true,
          py::arg("command_line") = std::vector<std::string>{})
      .def("step", &PySimulation::step, py::arg("n") = 1,
           "Takes n steps (fewer if the run ends). Returns False once the run is over: t "
           "reached the scene's duration, or E <= covered_threshold with stop_when_covered. "
           "Then a bare simulation takes no more steps (step() returns False) and a run with "
           "`out` writes its folder (later steps raise). A controller's failure raises "
           "covsim.ControllerError; a KeyboardInterrupt or SystemExit (from command() or "
           "Ctrl-C) comes through as itself, and a run with `out` writes its folder with "
           "status interrupted. Refused from inside a controller's command().")
      .def("run", &PySimulation::run, py::arg("until") = py::none(),
           py::arg("until_covered") = false,
           "Steps (in C++) until t >= until (default: the scene's duration) or, with "
           "until_covered, E <= covered_threshold, and at most to the run's end (as step()); "
           "a run that reaches its end writes its folder.")
      .def("close", &PySimulation::close,
           "Writes the run's folder and puts it in place (status complete); nothing for a bare "
           "simulation. The state stays readable.")
      .def("_abort", &PySimulation::abort, py::arg("why"),
           "Stops the run as failed and writes its folder.")
      .def("_interrupt", &PySimulation::interrupt, py::arg("by"),
           "Stops the run as interrupted by `by` (summary.json's interrupted_by) and writes "
           "its folder.")
      .def(
          "set_controller",
          [](py::object self, py::object obj, std::optional<std::vector<std::size_t>> robots) {
            self.cast<PySimulation&>().set_controller(self, std::move(obj), std::move(robots));
          },
          py::arg("controller"), py::arg("robots") = py::none(),
          "From the next step on, controller.command(obs) drives `robots` (default all): it "
          "gets a covsim.Observation of its k robots and returns (k, 2) [u, omega]. None gives "
          "every robot back to the scene's controller.")
      .def(
          "set_commands",
          [](PySimulation& s, py::handle ids, py::handle commands) {
            s.set_commands(ids, commands);
          },
          py::arg("ids"), py::arg("commands"),
          "Robots ids (a sequence of robot indices) take commands ((k, 2) [u, omega], row j "
          "for ids[j]) as their nominal commands over every step of the next step() or "
          "run() call, through the same safety layer, limits and world as any controller's; "
          "the other robots follow the scene's controller. The commands then lapse: each "
          "call needs its own set_commands(). A second call before stepping replaces the "
          "first; empty ids clear them. Refused while a set_controller() object drives "
          "robots.")
      .def_property_readonly("closed", &PySimulation::closed,
                             "True once the run's folder is written (always False when bare).")
      .def_property_readonly("scene", &PySimulation::loaded_scene)
      .def_property_readonly("warnings", &PySimulation::warnings,
                             "What covsim run would warn of for this scene and run (a list of "
                             "str; with `out` also in summary.json).")
      .def_property_readonly("out", &PySimulation::out,
                             "The run's folder (None for a bare simulation).");
}

// The robots now: time, poses, commands, modes, e_i, rear fans and contacts.
void bind_state(py::class_<PySimulation>& cls) {
  cls.def_property_readonly(
         "t", [](const PySimulation& s) { return s.sim().time(); }, "Simulated time, s.")
      .def_property_readonly(
          "steps", [](const PySimulation& s) { return s.sim().steps(); }, "Steps taken.")
      .def_property_readonly(
          "E", [](const PySimulation& s) { return s.sim().global_error(); },
          "Global error E: the fraction of D with Q < C*.")
      .def_property_readonly(
          "poses", [](const PySimulation& s) { return poses_array(s.sim().record().poses); },
          "(n, 3) float64 [x, y, theta] of every robot now (a copy).")
      .def_property_readonly(
          "commands", [](const PySimulation& s) { return command_array(s.sim().record(), false); },
          "(n, 2) float64 [u, omega] applied over the last step.")
      .def_property_readonly(
          "wanted", [](const PySimulation& s) { return command_array(s.sim().record(), true); },
          "(n, 2) float64 [u, omega] the controllers asked over the last step, before the "
          "safety layer and the drive's limits.")
      .def_property_readonly(
          "modes",
          [](const PySimulation& s) {
            std::vector<std::string> out;
            for (const RobotStep& r : s.sim().record().robots) out.emplace_back(mode_label(r));
            return out;
          },
          "Each robot's label over the last step, as timeseries.csv's `mode` column.")
      .def_property_readonly(
          "safety_modified",
          [](const PySimulation& s) {
            return cut_flags(s.sim().record(), all_robots(s)).safety_modified;
          },
          "(n,) bool: the safety layer changed the robot's command over the last step.")
      .def_property_readonly(
          "deadlock",
          [](const PySimulation& s) { return cut_flags(s.sim().record(), all_robots(s)).deadlock; },
          "(n,) bool: the safety layer's deadlock rule steered the robot over the last step.")
      .def_property_readonly(
          "cuts",
          [](const PySimulation& s) { return cut_flags(s.sim().record(), all_robots(s)).cuts; },
          "Each robot's rules that changed its command over the last step, as timeseries.csv's "
          "`cuts` column ('' when none did).")
      .def_property_readonly(
          "e",
          [](const PySimulation& s) {
            const std::vector<double>& e = s.sim().record().e;
            py::array_t<double> a(static_cast<py::ssize_t>(e.size()));
            std::copy(e.begin(), e.end(), a.mutable_data());
            return a;
          },
          "(n,) float64: each robot's coverage error e_i now, m^2.")
      .def(
          "rear",
          [](const PySimulation& s, std::size_t i) {
            if (i >= s.scene().robots.size())
              throw py::index_error("no robot " + std::to_string(i));
            const std::vector<RearReading>& r = s.sim().rear(i);
            py::array_t<double> ranges(static_cast<py::ssize_t>(r.size()));
            py::array_t<double> bearings(static_cast<py::ssize_t>(r.size()));
            fill_rear_ranges(r, ranges.mutable_data());
            for (std::size_t j = 0; j < r.size(); ++j) bearings.mutable_data()[j] = r[j].bearing;
            return py::make_tuple(ranges, bearings);
          },
          py::arg("i"),
          "Robot i's rear proximity fan of the last step as (ranges, bearings): ranges in m, "
          "NaN where a ray has no return; bearings in the body frame, rad.")
      .def_property_readonly(
          "rear_ranges",
          [](const PySimulation& s) {
            const std::size_t n = s.scene().robots.size();
            const auto m = static_cast<std::size_t>(s.scene().rear_rays);
            py::array_t<double> a = new_matrix(n, m);
            std::fill_n(a.mutable_data(), n * m, std::numeric_limits<double>::quiet_NaN());
            for (std::size_t i = 0; i < n; ++i)
              fill_rear_ranges(s.sim().rear(i), a.mutable_data() + i * m);
            return a;
          },
          "(n, m) float64: every robot's rear fan ranges of the last step, m (NaN: no return; "
          "all NaN before the first step), rows as rear(i)'s.")
      .def("_env_observations", &env_observations, py::arg("k"),
           "covsim.env's observations with the k nearest other robots, (n, 11 + m + 2k) "
           "float64 (docs/python.md, Environments).")
      .def_property_readonly(
          "contacts",
          [](const PySimulation& s) {
            py::list out;
            for (const Contact& c : s.sim().contacts()) {
              out.append(
                  py::make_tuple(body_name(c.kind_a, c.a), body_name(c.kind_b, c.b), c.depth));
            }
            return out;
          },
          "Bodies interpenetrating after the last step: (body_a, body_b, depth in m), named "
          "as in contacts.csv.");
}

// The coverage maps: the global map, each Q_i, the mask of D and the grid.
void bind_maps(py::class_<PySimulation>& cls) {
  cls.def_property_readonly(
         "global_map",
         [](py::object self) {
           const CoverageMap& g = self.cast<const PySimulation&>().sim().team().global_map();
           return map_view(g.grid(), g.values().data(), self);
         },
         "(ny, nx) float32 read-only view of the global map Q (element [iy, ix] is the cell "
         "centred at (xmin + (ix + 0.5) h, ymin + (iy + 0.5) h)); it follows the simulation "
         "and keeps it alive.")
      .def(
          "own_map",
          [](py::object self, std::size_t i) {
            const PySimulation& s = self.cast<const PySimulation&>();
            if (i >= s.scene().robots.size())
              throw py::index_error("no robot " + std::to_string(i));
            return own_map_array(s.sim().team().own_map(i), s.dense_own_maps(), self);
          },
          py::arg("i"),
          "(ny, nx) float32 map Q_i of robot i: a read-only view like global_map with "
          "dense_own_maps (the default), else a copy.")
      .def_property_readonly(
          "mask",
          [](py::object self) {
            const CoverageMap& g = self.cast<const PySimulation&>().sim().team().global_map();
            return mask_view(g.grid(), g.mask().data(), self);
          },
          "(ny, nx) uint8 read-only: 1 for cells of D, 0 for obstacle cells.")
      .def_property_readonly(
          "grid",
          [](const PySimulation& s) {
            const CoverageMap& g = s.sim().team().global_map();
            return grid_dict(g.grid(), g.c_star());
          },
          "The maps' grid: xmin, ymin, xmax, ymax, cell_size (m), nx, ny, c_star.");
}

// Camera and overview frames on demand.
void bind_rendering(py::class_<PySimulation>& cls) {
  cls.def(
         "render_camera",
         [](PySimulation& s, std::size_t i) {
           if (i >= s.scene().robots.size()) throw py::index_error("no robot " + std::to_string(i));
           Renderer& r = s.renderer();
           BgrImage img;
           r.robot_camera(s.render_scene(), i, img, nullptr);
           return rgb_array(img);
         },
         py::arg("i"),
         "(H, W, 3) uint8 RGB: what robot i's forward camera sees now (render.camera's size). "
         "The renderer starts on the first call; an EGL failure raises RuntimeError.")
      .def(
          "render_overview",
          [](PySimulation& s) {
            Renderer& r = s.renderer();
            RenderScene f = s.render_scene();
            const CoverageMap& g = s.sim().team().global_map();
            const BgrImage ground = heatmap_bgr(g.grid(), g.values(), g.mask(), g.c_star());
            f.overview_ground = &ground;
            BgrImage img;
            r.overview(f, img);
            return rgb_array(img);
          },
          "(H, W, 3) uint8 RGB: the top-down view of D with the global map on the ground "
          "(render.overview_width x height).");
}

}  // namespace

void bind_simulation(py::module_& m) {
  bind_observation(m);
  py::class_<PySimulation> cls(m, "Simulation", R"doc(
A run of a scene, step by step. Without `out` a bare simulation; with `out` (a folder) the
run writes every output as `covsim run --out OUT` does, put in place by close(), by leaving a
`with` block, or by run() reaching the end of the scene.

Arguments: scene (covsim.Scene), threads (footprint passes; results do not depend on it),
out, overwrite (out may hold an earlier run), render (frames and videos in out; off like
--no-render by default), device (EGL device), dense_own_maps (keep every Q_i as one array,
so own_map() is a view), quiet (True: nothing printed, errors raise and warnings are in
summary.json; False: what `covsim run` prints), command_line (for summary.json).)doc");
  bind_lifecycle(cls);
  bind_state(cls);
  bind_maps(cls);
  bind_rendering(cls);
}

}  // namespace covsim::python
