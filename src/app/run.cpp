#include "covsim/app/run.hpp"

#include <chrono>
#include <cmath>
#include <iostream>
#include <optional>

#include "covsim/app/camera_perception.hpp"
#include "covsim/app/interrupt.hpp"
#include "covsim/app/progress.hpp"
#include "covsim/app/recorder.hpp"
#include "covsim/app/render_options.hpp"
#include "covsim/app/replay.hpp"
#include "covsim/app/run_outputs.hpp"
#include "covsim/app/run_summary.hpp"
#include "covsim/app/scene_check.hpp"
#include "covsim/app/simulation.hpp"
#include "covsim/app/state_check.hpp"
#include "covsim/io/output_dir.hpp"
#include "covsim/io/plots.hpp"
#include "covsim/io/replay_page.hpp"
#include "covsim/io/run_log.hpp"

namespace covsim {

namespace {

using Clock = std::chrono::steady_clock;

// The state after the step, for the check that it is finite.
std::optional<std::string> state_fault(const StepRecord& rec) {
  std::vector<RobotCheck> robots(rec.robots.size());
  for (std::size_t i = 0; i < robots.size(); ++i)
    robots[i] = {rec.poses[i], rec.robots[i].cmd, rec.e[i]};
  return state_fault(rec.step, rec.t_end, robots, rec.E);
}

}  // namespace

std::filesystem::path default_run_folder(const Scene& scene) {
  return std::filesystem::path("output") / scene.name /
         (std::to_string(scene.seed) + "-" + scene_hash(scene).substr(0, 8));
}

// Everything a run holds between its steps: the staged folder, the simulation and the
// recorders that read its records.
struct Run::Impl {
  Impl(const Scene& sc, const RunOptions& o) : scene(sc), opt(o) {}

  Scene scene;
  RunOptions opt;
  RunIdentity id;
  std::filesystem::path out;
  std::string hash;
  bool skipped = false;
  bool over = false;
  bool finished = false;
  std::optional<StagedDir> staged;
  std::filesystem::path dir;
  std::vector<std::string> warnings;
  std::unique_ptr<Simulation> sim;
  std::shared_ptr<Renderer> renderer;
  /// Every output, fed each step in this order: the frames (when rendering), the logs and
  /// heatmaps, the progress line.
  std::vector<std::unique_ptr<Recorder>> outputs;
  FramesOutput* frames = nullptr;  ///< among outputs, for summary.json's render object
  std::int64_t total_steps = 0;
  Clock::time_point start;
  std::optional<double> time_to_covered;
  CoverageTimes times;
  ReachableCoverage reachable;
  std::optional<std::string> failure;  ///< what summary.json says
  std::string failure_sentence;        ///< and the error thrown at the end
  bool diverged = false;               ///< the last state is not finite: no final rows
  std::optional<ControllerError> controller_failure;
  bool told_stop = false;

  RunOutcome write_outputs();
};

Run::Run(const Scene& scene, const RunOptions& opt) : impl_(std::make_unique<Impl>(scene, opt)) {
  Impl& r = *impl_;
  const std::vector<std::string> warnings = validate(scene, {opt.render, opt.memory});
  r.id = RunIdentity{opt.command_line, opt.overrides, host_name(), utc_now(), {}, 0};
  // The default folder is named by the resolved scene and seed, so what it holds is this
  // very run (deterministic): replacing it loses nothing. An explicit folder is the user's.
  const bool explicit_out = opt.out_dir.has_value();
  r.out = explicit_out ? *opt.out_dir : default_run_folder(scene);
  r.hash = scene_hash(scene);
  const std::optional<RunMarker> earlier = read_run_marker(r.out);
  // A complete run of this scene is kept even when the user added files to it; a marker that
  // does not match its folder is not covsim's and vouches for nothing.
  const FolderCheck::State state = check_folder(r.out).state;
  if (opt.skip_complete && earlier && earlier->status == RunStatus::complete &&
      earlier->scene_hash == r.hash &&
      (state == FolderCheck::State::owned || state == FolderCheck::State::foreign)) {
    if (!opt.quiet)
      std::cerr << "covsim: " << r.out.string() << " already holds this run: skipped\n";
    r.skipped = true;
    r.over = true;
    return;
  }
  const bool replace = opt.overwrite || !explicit_out ||
                       (opt.skip_complete && earlier && earlier->status != RunStatus::complete);
  r.staged.emplace(r.out, replace);
  if (earlier && replace && !opt.quiet) {
    std::cerr << "covsim: replacing the earlier run (" << to_string(earlier->status) << ") in "
              << r.out.string() << '\n';
  }
  r.dir = r.staged->path();
  r.warnings = warnings;
  for (const std::string& w : r.warnings) std::cerr << "covsim: warning: " << w << '\n';

  write_file_atomic(r.dir / "scene.yaml", scene_to_yaml(scene));
  const bool frames = scene.render.enabled && opt.render;
  r.renderer = open_renderer(scene, frames, opt.device);
  r.sim = std::make_unique<Simulation>(
      scene, SimulationOptions{opt.threads, opt.device, opt.dense_own_maps, r.renderer});
  r.reachable.init(scene, r.sim->team().global_map());
  if (r.sim->perception() && !opt.quiet)
    std::cerr << "covsim: camera perception on " << r.sim->perception()->device_line() << '\n';
  const StepRecord& first = r.sim->record();
  if (frames) {
    auto out = std::make_unique<FramesOutput>(scene, r.dir, r.renderer, first);
    if (!opt.quiet) std::cerr << "covsim: rendering on " << out->device_line() << '\n';
    r.frames = out.get();
    r.outputs.push_back(std::move(out));
  }
  for (std::unique_ptr<Recorder>& o : make_run_outputs(scene, r.dir, first))
    r.outputs.push_back(std::move(o));
  r.outputs.push_back(std::make_unique<Progress>(opt.quiet, scene.duration));
  r.total_steps = std::llround(scene.duration / scene.dt);
  r.start = Clock::now();
  r.over = r.total_steps <= 0;
}

Run::~Run() = default;

bool Run::skipped() const { return impl_->skipped; }
bool Run::over() const { return impl_->over; }
const std::filesystem::path& Run::folder() const { return impl_->out; }
const std::vector<std::string>& Run::warnings() const { return impl_->warnings; }

std::shared_ptr<Renderer> Run::renderer() const { return impl_->renderer; }

Simulation& Run::simulation() {
  if (!impl_->sim) throw std::logic_error("a skipped run has no simulation");
  return *impl_->sim;
}

void Run::fail(const std::string& why) {
  impl_->failure = why;
  impl_->failure_sentence = why;
  impl_->over = true;
}

void Run::interrupt(const std::string& by) {
  if (impl_->id.interrupted_by.empty()) impl_->id.interrupted_by = by;
  impl_->over = true;
}

bool Run::step() {
  Impl& r = *impl_;
  if (r.over) return false;
  if (const int sig = interrupt_signal(); sig != 0) {
    r.id.stop_signal = sig;
    r.id.interrupted_by = signal_name(sig);
    r.over = true;
    return false;
  }
  try {
    r.sim->step();
  } catch (const ControllerError& e) {
    r.failure = e.what();
    r.failure_sentence = e.what();
    r.controller_failure = e;
    r.over = true;
    return false;
  }
  const StepRecord& rec = r.sim->record();
  if (const std::optional<std::string> fault = state_fault(rec)) {
    r.failure = *fault;
    r.diverged = true;
    r.failure_sentence = "the simulation diverged at " + *fault;
    r.over = true;
    return false;
  }
  for (const std::unique_ptr<Recorder>& o : r.outputs) o->on_step(rec);
  r.times.update(rec);
  r.reachable.update(rec);
  if (!r.time_to_covered && rec.E <= r.scene.covered_threshold) {
    r.time_to_covered = rec.t_end;
    if (r.scene.stop_when_covered) r.over = true;
  }
  if (interrupt_signal() != 0 && !r.told_stop && !r.opt.quiet) {
    r.told_stop = true;
    std::cerr << "\ncovsim: " << signal_name(interrupt_signal())
              << ": stopping after this step and writing the outputs (again to stop at once)\n";
  }
  if (r.sim->steps() >= r.total_steps) r.over = true;
  return true;
}

RunOutcome Run::finish() {
  Impl& r = *impl_;
  if (r.skipped) return {RunStatus::complete, 0, true, r.out};
  if (r.finished) throw std::logic_error("the run of " + r.out.string() + " is finished already");
  r.finished = true;
  r.over = true;
  return r.write_outputs();
}

RunOutcome Run::Impl::write_outputs() {
  const double wall_s = std::chrono::duration<double>(Clock::now() - start).count();
  const StepRecord& last = sim->record();
  for (const std::unique_ptr<Recorder>& o : outputs) o->on_close(last, !diverged);
  JsonObject render;
  if (frames) {
    render = frames->render_summary();
  } else {
    render.add("enabled", false);
  }
  JsonObject parts;
  for (const std::unique_ptr<Recorder>& o : outputs) o->summarise(parts, warnings);
  if (scene.outputs.plots) {
    PlotInputs pi;
    pi.dir = dir;
    pi.r = scene.avoidance.r;
    pi.R_d = scene.avoidance.R_d;
    pi.robots = static_cast<int>(scene.robots.size());
    pi.scene_name = scene.name;
    pi.obstacles = scene.obstacles;
    pi.domain = scene.domain;
    pi.formats = plot_extensions(scene.outputs.plot_formats);
    for (const std::string& w : write_plots(pi)) {
      std::cerr << "covsim: warning: " << w << '\n';
      warnings.push_back(w);
    }
  }
  if (scene.outputs.replay) {
    // A page that cannot be made costs the run nothing else: its logs are all there.
    try {
      write_replay_page(dir, dir / "replay.html");
    } catch (const ReplayInputError& e) {
      const std::string w = std::string("no replay.html: ") + e.what();
      std::cerr << "covsim: warning: " << w << '\n';
      warnings.push_back(w);
    }
  }
  const RunStatus status = failure                      ? RunStatus::failed
                           : !id.interrupted_by.empty() ? RunStatus::interrupted
                                                        : RunStatus::complete;
  id.ended_at = utc_now();
  JsonObject summary = summary_of(scene, last, wall_s, time_to_covered, times, opt.threads, render,
                                  warnings, status, failure, id);
  summary.merge(parts);
  summary.add("reachable", reachable.json(sim->team().global_map()));
  summary.add("perception", perception_summary(scene, sim->perception()));
  // Where the simulation's wall time went, per phase of a step (recorders and encoders apart).
  const PhaseTimes& p = sim->phase_times();
  JsonObject phases;
  phases.add("sense", p.sense)
      .add("coverage", p.coverage)
      .add("supervisor", p.supervisor)
      .add("control", p.control)
      .add("world", p.world)
      .add("measure", p.measure);
  summary.add("phase_wall_s", phases);
  write_file_atomic(dir / "summary.json", summary.dump() + "\n");
  if (const std::string kept = staged->commit(status, hash); !kept.empty())
    std::cerr << "covsim: warning: " << kept << '\n';
  if (failure) {
    const std::string where =
        "; the run stopped there, its outputs are in " + out.string() + " (status failed)";
    if (controller_failure) {
      throw ControllerError(scene.source_path + ": " + failure_sentence + where,
                            controller_failure->robot, controller_failure->step);
    }
    throw std::runtime_error(scene.source_path + ": " + failure_sentence + where);
  }
  if (!opt.quiet) std::cerr << "covsim: " << end_of_run_line(scene, last) << '\n';
  if (status == RunStatus::interrupted) {
    std::cerr << "covsim: interrupted by " << id.interrupted_by
              << " at t = " << format_double(last.t_end) << " s; the outputs so far are in "
              << out.string() << " (status interrupted)\n";
  }
  std::cout << "covsim: outputs in " << out.string() << '\n';
  return {status, id.stop_signal, false, out};
}

RunOutcome run_scene(const Scene& scene, const RunOptions& opt) {
  Run run(scene, opt);
  while (run.step()) {
  }
  return run.finish();
}

}  // namespace covsim
