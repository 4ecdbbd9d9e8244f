// One run of a scene, step by step, in the fixed order of DESIGN.md:
// sense -> control (with the fused coverage pass) -> act -> record.
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <vector>

#include "core/neighbour_grid.hpp"
#include "core/strategy.hpp"
#include "core/supervisor.hpp"
#include "core/team.hpp"
#include "io/scene.hpp"
#include "world/world.hpp"

namespace covsim {

/// What one robot did in the last step.
struct RobotState {
  Pose pose;                 ///< at the start of the step
  Command cmd;               ///< applied over the step
  AgentMode mode = AgentMode::coverage;
  StrategyCase strategy = StrategyCase::coverage;
  bool safety_modified = false;
};

/// Distances and contacts after the last step.
struct StepMetrics {
  double min_pair_distance = 0.0;       ///< between robot centres, m (inf with one robot)
  double min_obstacle_clearance = 0.0;  ///< robot centre to obstacle surface, m (inf without obstacles)
  int contacts = 0;                     ///< touching body pairs now
};

struct RunCounters {
  std::int64_t u_limit_binds = 0;      ///< steps x robots where |u| was clipped to u_max
  std::int64_t omega_limit_binds = 0;  ///< same for omega_max
  std::int64_t safety_interventions = 0;
  std::int64_t rear_blocks = 0;        ///< backing away refused by the rear rule
  std::int64_t avoid_steps = 0;        ///< steps x robots on the avoidance branch of (26)
  std::int64_t violations = 0;         ///< times a pair distance or clearance fell below r
  std::int64_t contact_onsets = 0;     ///< times two bodies started touching
  double min_pair_distance = 0.0;      ///< over the whole run
  double min_obstacle_clearance = 0.0;
};

class Simulation {
 public:
  /// `threads` for the footprint passes; results do not depend on it.
  Simulation(const Scene& scene, int threads);
  Simulation(const Simulation&) = delete;
  Simulation& operator=(const Simulation&) = delete;
  ~Simulation();

  void step();

  double time() const { return t_; }
  std::int64_t steps() const { return steps_; }
  const Scene& scene() const { return scene_; }
  const World& world() const { return *world_; }
  const CoverageTeam& team() const { return team_; }
  const Supervisor& supervisor() const { return supervisor_; }
  const std::vector<RobotState>& robots() const { return robots_; }
  const StepMetrics& metrics() const { return metrics_; }
  const RunCounters& counters() const { return counters_; }
  /// Global error E: fraction of D with Q < C*.
  double global_error() const { return team_.global_map().uncovered_fraction(); }
  std::vector<Pose> poses() const;
  /// Robot i's rear proximity readings of the last step.
  const std::vector<RearReading>& rear(std::size_t robot) const { return rear_[robot]; }
  /// Bodies interpenetrating after the last step.
  const std::vector<Contact>& contacts() const { return contacts_; }

 private:
  void sense(std::vector<Pose>& poses);
  void measure();

  Scene scene_;
  int threads_;
  std::unique_ptr<World> world_;
  CoverageTeam team_;
  Supervisor supervisor_;
  std::vector<RobotState> robots_;
  StepMetrics metrics_;
  RunCounters counters_;
  NeighbourGrid grid_;
  std::vector<Eigen::Vector2d> positions_;
  std::vector<std::size_t> near_;
  std::vector<Contact> contacts_;
  std::vector<std::vector<Neighbour>> neighbours_;
  std::vector<std::vector<RearReading>> rear_;
  std::vector<Ray> rays_;
  std::vector<RayHit> hits_;
  std::vector<std::uint8_t> below_r_;       ///< per robot pair and robot-obstacle pair
  std::vector<std::uint8_t> touching_;      ///< per body pair, for contact onsets
  double t_ = 0.0;
  std::int64_t steps_ = 0;
};

}  // namespace covsim
