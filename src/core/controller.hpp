// The controller interface: what a robot may know at the start of a step and the command it
// asks for. The safety layer, the robot profile's limits, the world and every output stay
// outside it, so any controller (the paper's, a baseline, one written in Python) runs
// through the same ones.
#pragma once

#include <Eigen/Core>
#include <cstddef>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "covsim/core/command.hpp"
#include "covsim/core/coverage_law.hpp"
#include "covsim/core/coverage_map.hpp"
#include "covsim/core/geometry.hpp"
#include "covsim/core/strategy.hpp"
#include "covsim/core/supervisor.hpp"

namespace covsim {

/// What the team's controller may know once a step, before any robot's command: what a
/// central supervisor knows (the global map Q and every pose) and each footprint's progress.
struct TeamView {
  double t = 0.0;
  double dt = 0.0;
  const std::vector<Pose>* poses = nullptr;
  const CoverageMap* global = nullptr;
  const std::vector<Obstacle>* obstacles = nullptr;
  const std::vector<bool>* touches = nullptr;  ///< footprint i meets cells of Q below C*
  /// Footprint i brought a cell of Q to C* or left one this step.
  const std::vector<bool>* progressing = nullptr;
};

/// What robot `id` may know at the start of a step [t, t + dt].
struct RobotView {
  std::size_t id = 0;
  double t = 0.0;
  double dt = 0.0;
  Pose pose;
  const CoverageMap* own_map = nullptr;  ///< Q_i, as of t
  /// The integrals of its footprint at `pose` against the map its law uses (Q(t)).
  const FootprintSums* sums = nullptr;
  const FootprintPatch* footprint = nullptr;  ///< its footprint's cells; no rows: outside D
  /// Robots and obstacles within its detection radius R_d (plus a metre), as it perceives
  /// them: from the poses, or from its camera inside its cone (avoidance.perception).
  const std::vector<Neighbour>* neighbours = nullptr;
  const std::vector<RearReading>* rear = nullptr;  ///< its rear proximity fan, sensed at t
};

/// What a controller asks of one robot over the step, with the labels its logs carry.
struct ControlOutput {
  Command cmd;
  /// The controller's own law before any of its rules (avoidance, obstacle bound, rear rule):
  /// law (11) in coverage, the leg's command on a leg. Logged beside the applied command so
  /// that every difference between the two is explained by a logged rule; unset: `cmd`.
  std::optional<Command> law;
  bool obstacle_bound = false;  ///< the obstacles' surface rule cut u
  AgentMode mode = AgentMode::coverage;
  StrategyCase strategy = StrategyCase::coverage;
  bool returning = false;     ///< it drives back into D (counted in summary's return_steps)
  bool rear_refused = false;  ///< the rear rule refused backing away (counted in rear_blocks)
  /// Where it is heading, if anywhere (drawn on heatmaps and the overview).
  std::optional<Eigen::Vector2d> waypoint;
  /// The log's label when neither mode nor strategy say it (a controller from outside).
  const char* label = nullptr;
};

/// A controller failed for one robot (what command_all throws, so that the run names it).
class RobotCommandError : public std::runtime_error {
 public:
  RobotCommandError(std::size_t which_robot, const std::string& what)
      : std::runtime_error(what), robot(which_robot) {}
  std::size_t robot;
};

class Controller {
 public:
  virtual ~Controller() = default;
  /// The name the scene's `controller:` key gives it.
  virtual std::string name() const = 0;
  /// Once a step, before the robots' commands.
  virtual void begin_step(const TeamView& /*team*/) {}
  /// Robot view.id's command for the step; called once per robot per step, in id order
  /// (a controller may keep state per robot).
  virtual ControlOutput command(const RobotView& view) = 0;
  /// Every robot's command for the step, out[k] for views[k] (views in id order): what a run
  /// asks. By default command() of each in turn; a controller that plans its robots together
  /// (one driven from outside, in Python) overrides it. Throws RobotCommandError for a robot
  /// whose command failed.
  virtual void command_all(const TeamView& /*team*/, const std::vector<RobotView>& views,
                           std::vector<ControlOutput>& out) {
    out.resize(views.size());
    for (std::size_t k = 0; k < views.size(); ++k) {
      try {
        out[k] = command(views[k]);
      } catch (const std::exception& e) {
        throw RobotCommandError(views[k].id, e.what());
      }
    }
  }
  /// The supervisor of a controller that has one (its events and stall go to the outputs).
  virtual const Supervisor* supervisor() const { return nullptr; }
};

}  // namespace covsim
