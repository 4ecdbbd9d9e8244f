// A whole run of a scene with its outputs: CSV logs, heatmaps, plots and summary.json,
// written into a staged folder that appears under its final name only when complete.
#pragma once

#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "covsim/app/scene_check.hpp"
#include "covsim/io/output_dir.hpp"
#include "covsim/io/scene.hpp"

namespace covsim {

struct RunOptions {
  /// The run's folder; default output/<scene name>/<seed>-<scene hash>. An explicit folder
  /// that holds an earlier run is replaced only with `overwrite`.
  std::optional<std::filesystem::path> out_dir;
  int threads = 1;
  bool quiet = false;
  bool render = true;         ///< false: --no-render, no frames whatever the scene says
  std::optional<int> device;  ///< EGL device index (--device)
  bool overwrite = false;     ///< --overwrite: an explicit out_dir may hold an earlier run
  /// --skip-complete: an out_dir that holds a complete run of this very scene (same hash) is
  /// left as it is and the run is skipped; one that holds an interrupted or failed run is
  /// replaced. What makes a re-run sweep pick up where it stopped, on any engine.
  bool skip_complete = false;
  /// Provenance for summary.json: the command line as given, and the scene overrides.
  std::vector<std::string> command_line{};
  std::vector<Override> overrides{};
  /// The memory limit the scene is checked against before anything is allocated; none: not
  /// checked.
  std::optional<MemoryLimit> memory{};
  /// Every Q_i as one dense array (what zero-copy views of it need); results do not change.
  bool dense_own_maps = false;
};

/// How run_scene ended (a failed run throws after writing its folder).
struct RunOutcome {
  RunStatus status = RunStatus::complete;
  int signal = 0;        ///< the stop signal of an interrupted run
  bool skipped = false;  ///< --skip-complete found this run complete already
  std::filesystem::path folder;
};

/// Where a run of the scene goes when no folder is named.
std::filesystem::path default_run_folder(const Scene& scene);

class Renderer;
class Simulation;

/// A run taken step by step (what the Python API drives): the checks and the staged folder
/// at construction, every record as its step is taken, every output at finish(). A Run
/// destroyed before finish() leaves nothing under its folder's name.
class Run {
 public:
  /// Throws what run_scene throws before its first step (OutputRefused, a bad render
  /// setting, an EGL that cannot start).
  Run(const Scene& scene, const RunOptions& opt);
  ~Run();
  Run(const Run&) = delete;
  Run& operator=(const Run&) = delete;

  /// --skip-complete found this run complete: nothing to do, no simulation.
  bool skipped() const;
  /// No step is left: the duration is reached, D is covered (stop_when_covered), a stop
  /// signal came or interrupt() was called, the state diverged or a controller failed.
  bool over() const;
  /// Takes one step and writes its records; false (and no step) once over(). A controller's
  /// failure or a diverged state makes it over, with status failed.
  bool step();
  /// Ends the run as failed for `why` (summary.json's failure).
  void fail(const std::string& why);
  /// Ends the run as interrupted, as a stop signal does, by what `by` names (summary.json's
  /// interrupted_by): what stops a run that no signal reaches, as a Python KeyboardInterrupt.
  void interrupt(const std::string& by);
  /// Writes every output and puts the folder in place. A failed run throws after that
  /// (ControllerError when a controller failed), naming the folder.
  RunOutcome finish();
  Simulation& simulation();
  /// The renderer the frames and the camera perception draw on (the perception needs frames
  /// on); null without frames. Whatever else renders for this run draws on it: one EGL context.
  std::shared_ptr<Renderer> renderer() const;
  const std::filesystem::path& folder() const;
  /// What the run warns of: the scene's checks (validate) and, once finished, the outputs'.
  const std::vector<std::string>& warnings() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// Runs the scene to its duration (or until covered, if the scene asks) and writes every
/// output. Throws OutputRefused before anything is written when the folder holds something
/// that is not a replaceable run; on an I/O failure throws leaving no folder under its name.
/// When the state stops being finite the run stops, its folder is written with status
/// `failed`, and it throws naming the robot, the step and the quantity. Under an
/// InterruptGuard, a stop signal ends the run after the current step: every output is written
/// and the folder is put in place with status `interrupted`.
RunOutcome run_scene(const Scene& scene, const RunOptions& opt);

}  // namespace covsim
