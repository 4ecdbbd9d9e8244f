#include "covsim/core/paper_controller.hpp"

#include <algorithm>

#include "covsim/core/unicycle.hpp"

namespace covsim {

double excursion(const Domain& d, const Pose& q) {
  return std::max({0.0, d.xmin - q.x, q.x - d.xmax, d.ymin - q.y, q.y - d.ymax});
}

PaperController::PaperController(const PaperControllerParams& p, std::size_t robots)
    : p_(p),
      supervisor_(p.supervisor, robots, p.seed),
      obstacle_grid_(p.avoidance.R_d + 1.0),
      rear_turns_(robots) {
  obstacle_grid_.build(p.obstacles);
}

void PaperController::begin_step(const TeamView& team) {
  supervisor_.update(team.t, *team.global, *team.poses, *team.obstacles, *team.touches,
                     *team.progressing);
}

Command PaperController::coverage_command_of(const RobotView& v) {
  return coverage_command(p_.coverage, *v.sums);
}

const std::vector<Obstacle>& PaperController::obstacles_on_leg(std::size_t i, const Pose& q) {
  // A leg's detour looks only at obstacles within clearance of the segment to its waypoint:
  // those, in the scene's order, rather than every obstacle for every robot on a leg.
  leg_obstacles_.clear();
  if (const std::optional<Eigen::Vector2d> w = supervisor_.waypoint(i)) {
    obstacle_grid_.along(q.position(), *w, p_.supervisor.obstacle_clearance, near_obstacles_);
    for (std::size_t o : near_obstacles_) leg_obstacles_.push_back(p_.obstacles[o]);
  }
  return leg_obstacles_;
}

ControlOutput PaperController::command(const RobotView& v) {
  const std::size_t i = v.id;
  const Pose& q = v.pose;
  ControlOutput out;
  out.mode = supervisor_.mode(i);
  Command nominal = out.mode == AgentMode::coverage
                        ? coverage_command_of(v)
                        : supervisor_.leg_command(i, q, obstacles_on_leg(i, q));
  // A robot whose centre has left D (an arena without walls) covers less and less of D as it
  // goes, and once its footprint has left D entirely the law has nothing to act on (u = omega
  // = 0 for good): it drives back to the nearest point well inside D.
  out.returning = excursion(p_.domain, q) > 0.0;
  if (out.returning) {
    const Domain& d = p_.domain;
    const double in = std::min({0.5 * p_.sensing.R, 0.25 * d.width(), 0.25 * d.height()});
    const Eigen::Vector2d home(std::clamp(q.x, d.xmin + in, d.xmax - in),
                               std::clamp(q.y, d.ymin + in, d.ymax - in));
    nominal = go_to(q, home, p_.supervisor.cruise_speed, p_.supervisor.heading_gain);
  }
  // In safe mode a supervisor leg is guarded by the barrier alone: the paper's backing away
  // from every neighbour within R_d turns a leg towards one into a stand-off at the cone's
  // edge. Coverage is too, unless avoidance.safe_guard asks for the paper's strategy under it:
  // its cases switch a robot held at a barrier's edge back and forth.
  const bool leg = out.mode != AgentMode::coverage || out.returning;
  const bool wedged = p_.safe_mode && rear_turns_.wedged(i, v.t);
  StrategyResult sr;
  if (p_.safe_mode && (leg || wedged || !p_.avoidance.strategy_in_safe_mode)) {
    sr.cmd = nominal;
  } else {
    const AvoidanceParams ap = p_.safe_mode ? rear_turns_.held(i, p_.avoidance) : p_.avoidance;
    sr = switching_strategy(ap, q, nominal, *v.neighbours, *v.rear, p_.supervisor.turn_rate,
                            rear_turns_.committed(i));
  }
  sr = rear_turns_.settle(i, sr, nominal, p_.safe_mode, v.t, p_.avoidance.wedge_hold,
                          out.rear_refused);
  out.strategy = sr.which;
  out.cmd = sr.cmd;
  out.law = nominal;
  out.obstacle_bound = sr.obstacle_bound;
  out.waypoint = supervisor_.waypoint(i);  // after the leg, which may have reached it
  return out;
}

}  // namespace covsim
