// Robots driven from outside the scene (a controller written in Python) as a Controller like
// the scene's: ExternallyDriven asks the scene's controller for its robots and the external
// controller, once a step and all together, for the others, so that the run takes one path
// whoever drives.
#pragma once

#include <cstdint>
#include <exception>
#include <functional>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "covsim/core/controller.hpp"

namespace covsim {

/// Drives some robots from outside the scene (a Python controller): called once a step,
/// after the scene controller's begin_step, with the views of its robots in id order.
class ExternalController {
 public:
  virtual ~ExternalController() = default;
  /// Fills out[k] for views[k]. scene_command(k) gives what the scene's own controller asks
  /// of robot views[k].id this step (at most once per k a step: it keeps state); a robot
  /// whose output is that one keeps its labels in the logs.
  virtual void command(const TeamView& team, const std::vector<RobotView>& views,
                       const std::function<ControlOutput(std::size_t)>& scene_command,
                       std::vector<ControlOutput>& out) = 0;
};

/// A controller threw or asked for a non-finite command: the step was not taken (the
/// maps hold its footprints; the world and the record stay as the last step left them).
class ControllerError : public std::runtime_error {
 public:
  ControllerError(const std::string& what, std::size_t which_robot, std::int64_t at_step)
      : std::runtime_error(what), robot(which_robot), step(at_step) {}
  std::size_t robot;
  std::int64_t step;
};

/// An external controller asks the run to stop rather than failing (Python's
/// KeyboardInterrupt or SystemExit): it passes through the step, which was not taken, as
/// for ControllerError. `original` is what the controller threw, for its caller to rethrow
/// as itself.
class ControllerStop : public std::runtime_error {
 public:
  ControllerStop(const std::string& what, std::exception_ptr original_exception)
      : std::runtime_error(what), original(std::move(original_exception)) {}
  std::exception_ptr original;
};

/// The scene's controller with `external` driving the robots `drives` marks. Its name is the
/// scene controller's; the scene controller is asked in id order, as it may keep state per
/// robot, and for the external controller's robots only when that one asks. A robot whose
/// external command is the scene's own keeps its labels; any other is labelled `external`.
class ExternallyDriven final : public Controller {
 public:
  ExternallyDriven(Controller& scene_controller, std::shared_ptr<ExternalController> external,
                   std::vector<bool> drives);
  std::string name() const override { return scene_.name(); }
  void begin_step(const TeamView& team) override { scene_.begin_step(team); }
  /// One robot alone: the scene's controller, or the external one asked for it alone.
  ControlOutput command(const RobotView& view) override;
  /// Throws RobotCommandError when the scene's controller fails, ControllerError (naming the
  /// robots and the step) when the external one does, and ControllerStop as it comes.
  void command_all(const TeamView& team, const std::vector<RobotView>& views,
                   std::vector<ControlOutput>& out) override;
  const Supervisor* supervisor() const override { return scene_.supervisor(); }
  bool drives(std::size_t robot) const { return drives_[robot]; }

 private:
  Controller& scene_;
  std::shared_ptr<ExternalController> external_;
  std::vector<bool> drives_;
  std::vector<RobotView> views_;
  std::vector<ControlOutput> outputs_, answered_;
  std::vector<bool> asked_;
};

}  // namespace covsim
