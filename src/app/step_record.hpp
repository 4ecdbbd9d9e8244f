// What one step did and where it left the world, as one read-only record: every recorder
// (CSV logs, events, heatmaps, frames, summary, progress) reads this and nothing else.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "covsim/core/command.hpp"
#include "covsim/core/geometry.hpp"
#include "covsim/core/strategy.hpp"
#include "covsim/core/supervisor.hpp"
#include "covsim/core/team.hpp"
#include "covsim/world/world.hpp"

namespace covsim {

/// Distances and contacts at an instant.
struct StepMetrics {
  double min_pair_distance = 0.0;  ///< between robot centres, m (inf with one robot)
  double min_obstacle_clearance =
      0.0;           ///< robot centre to obstacle surface, m (inf without obstacles)
  int contacts = 0;  ///< touching body pairs now
};

/// Totals over the run so far.
struct RunCounters {
  std::int64_t u_limit_binds = 0;      ///< steps x robots where |u| was clipped to u_max
  std::int64_t omega_limit_binds = 0;  ///< same for omega_max
  std::int64_t safety_interventions = 0;
  std::int64_t rear_blocks = 0;        ///< backing away refused by the rear rule
  std::int64_t avoid_steps = 0;        ///< steps x robots on the avoidance branch of (26)
  std::int64_t violations = 0;         ///< times a pair distance or clearance fell below r
  std::int64_t contact_onsets = 0;     ///< times two bodies started touching
  std::int64_t robot_contacts = 0;     ///< of those, robot against robot
  std::int64_t obstacle_contacts = 0;  ///< robot against obstacle
  std::int64_t wall_contacts = 0;      ///< robot against the arena's walls
  std::int64_t speed_binds = 0;        ///< steps x robots where a wheel's top speed bound
  std::int64_t accel_binds = 0;        ///< steps x robots where an acceleration limit bound
  std::int64_t safety_infeasible = 0;  ///< steps x robots where no command met every barrier
  /// Steps x robots where a barrier asked for more than the drive could give on its own.
  std::int64_t safety_capped = 0;
  /// Of those, the steps where robot-pair, obstacle and arena barriers were among the unmet.
  std::int64_t infeasible_robot = 0, infeasible_obstacle = 0, infeasible_arena = 0;
  std::int64_t deadlocks = 0;  ///< times the safety layer's deadlock rule started
  std::int64_t returns = 0;    ///< steps x robots sent back into D (footprint outside)
  double time_outside = 0.0;   ///< robot-seconds with the centre outside D
  double max_excursion = 0.0;  ///< farthest any centre was outside D, m
  double max_abs_u = 0.0;      ///< fastest applied |u|, m/s
  double distance = 0.0;       ///< path length of all robots together, m
  /// The integral of u^2 + omega^2 of the applied commands over time, all robots together.
  double control_energy = 0.0;
  double min_pair_distance = 0.0;  ///< over the whole run
  double min_obstacle_clearance = 0.0;
};

/// One robot over the step [t, t + dt]: its state at t and what it did over the step.
struct RobotStep {
  Pose pose;       ///< at t
  double e = 0;    ///< coverage error e_i at t
  Command cmd;     ///< applied over [t, t + dt] (zero in the record of t = 0 before any step)
  Command wanted;  ///< what the controller asked (strategy's output), before limits and safety
  Command law;     ///< the controller's own law, before any of its rules (ControlOutput::law)
  AgentMode mode = AgentMode::coverage;
  StrategyCase strategy = StrategyCase::coverage;
  bool obstacle_bound = false;   ///< the obstacles' surface rule cut u
  bool rear_refused = false;     ///< safe mode refused the rear rule's backing away
  bool limited = false;          ///< the scene's limits (u_max, omega_max) clipped the command
  bool safety_modified = false;  ///< the safety layer changed the command
  bool drive_limited = false;    ///< the profile's wheel speed or acceleration limit bound
  bool deadlock = false;         ///< the safety layer's deadlock rule steered the robot
  double excursion = 0.0;        ///< at t: how far the centre is outside D, m (0 inside)
  const char* label = nullptr;   ///< the log's label when mode and strategy do not say it
  const std::vector<RearReading>* rear = nullptr;  ///< sensed at t
};

/// The label of a robot's row in the logs: an external controller's, the avoidance branch
/// when it rules, else the supervisor's mode.
inline const char* mode_label(const RobotStep& r) {
  if (r.label) return r.label;
  return r.strategy == StrategyCase::coverage ? to_string(r.mode) : to_string(r.strategy);
}

/// The rules that changed a robot's command after its controller's law, in the order they act,
/// '+'-joined (empty when none did): `obstacle_bound` (the obstacles' surface rule), `rear_rule`
/// (safe mode refused the rear rule's backing away), `limits` (the scene's u_max, omega_max),
/// `safety` (the barrier filter), `deadlock` (its escape), `drive_limit` (the profile's wheels).
/// The avoidance branches replace the law outright and are the row's mode.
inline std::string cut_labels(const RobotStep& r) {
  std::string s;
  auto add = [&s](bool on, const char* name) {
    if (!on) return;
    if (!s.empty()) s += '+';
    s += name;
  };
  add(r.obstacle_bound, "obstacle_bound");
  add(r.rear_refused, "rear_rule");
  add(r.limited, "limits");
  add(r.safety_modified, "safety");
  add(r.deadlock, "deadlock");
  add(r.drive_limited, "drive_limit");
  return s;
}

struct StepRecord {
  std::int64_t step = 0;  ///< steps taken, this one included (0: the state before the first)
  double t = 0.0;         ///< the step's start
  double t_end = 0.0;     ///< the step's end, t + dt (t for step 0)
  std::vector<RobotStep> robots;
  // The world at t_end:
  std::vector<Pose> poses;  ///< every robot's pose
  std::vector<double> e;    ///< every robot's e_i
  double E = 1.0;           ///< the global error
  StepMetrics metrics;
  const std::vector<Contact>* contacts = nullptr;         ///< bodies interpenetrating
  std::vector<std::optional<Eigen::Vector2d>> waypoints;  ///< per robot, the supervisor's
  const CoverageTeam* team = nullptr;                     ///< the maps Q_i and Q
  const Supervisor* supervisor = nullptr;
  const RunCounters* totals = nullptr;
};

}  // namespace covsim
