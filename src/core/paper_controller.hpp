// The paper's controller (spec sections 2-5): law (11) on each robot's own map, the
// switching strategy (26)-(27) with the rear rule, and the supervisor that sends stalled
// robots to uncovered areas; a robot whose footprint left D drives back into it.
#pragma once

#include <cstdint>
#include <vector>

#include "covsim/core/avoidance.hpp"
#include "covsim/core/controller.hpp"
#include "covsim/core/disc_grid.hpp"
#include "covsim/core/rear_turn.hpp"
#include "covsim/core/sensing.hpp"
#include "covsim/core/supervisor.hpp"

namespace covsim {

struct PaperControllerParams {
  CoverageParams coverage;
  AvoidanceParams avoidance;
  SupervisorParams supervisor;
  SensingParams sensing;
  Domain domain;
  std::vector<Obstacle> obstacles;
  /// The scene's safe mode: a supervisor leg is guarded by the barrier alone, and the rear
  /// rule's refusal keeps the coverage command under the barrier.
  bool safe_mode = false;
  std::uint64_t seed = 0;  ///< the supervisor's random picks
};

class PaperController : public Controller {
 public:
  PaperController(const PaperControllerParams& p, std::size_t robots);

  std::string name() const override { return "paper"; }
  void begin_step(const TeamView& team) override;
  ControlOutput command(const RobotView& view) override;
  const Supervisor* supervisor() const override { return &supervisor_; }

 private:
  /// The coverage command of a robot in coverage mode (law (11) on its footprint's integrals).
  virtual Command coverage_command_of(const RobotView& v);
  /// The obstacles that robot i's leg to its waypoint may have to go round.
  const std::vector<Obstacle>& obstacles_on_leg(std::size_t i, const Pose& q);

  PaperControllerParams p_;
  Supervisor supervisor_;
  DiscGrid obstacle_grid_;
  std::vector<std::size_t> near_obstacles_;
  std::vector<Obstacle> leg_obstacles_;
  RearTurnMemory rear_turns_;
};

/// How far q's centre is outside D, m (0 inside).
double excursion(const Domain& d, const Pose& q);

}  // namespace covsim
