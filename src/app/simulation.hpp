// One run of a scene, step by step, in the fixed order of DESIGN.md:
// sense -> control (with the fused coverage pass) -> act -> record.
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <vector>

#include "app/step_record.hpp"
#include "core/disc_grid.hpp"
#include "core/neighbour_grid.hpp"
#include "core/safety.hpp"
#include "core/strategy.hpp"
#include "core/supervisor.hpp"
#include "core/team.hpp"
#include "io/scene.hpp"
#include "world/world.hpp"

namespace covsim {

class CameraPerception;

/// What one robot did in the last step.
struct RobotState {
  Pose pose;       ///< at the start of the step
  Command cmd;     ///< applied over the step
  Command wanted;  ///< the controller's command, before the safety layer and the drive
  AgentMode mode = AgentMode::coverage;
  StrategyCase strategy = StrategyCase::coverage;
  bool safety_modified = false;
  bool drive_limited = false;
  bool deadlock = false;   ///< the deadlock rule steers it
  bool returning = false;  ///< its footprint left D: it drives back
};

/// Wall seconds spent in each phase of the steps so far (the bench reports them per step).
struct PhaseTimes {
  double sense = 0.0;       ///< rear rays, neighbours
  double coverage = 0.0;    ///< the footprint passes: law sums, Q_i, Q
  double supervisor = 0.0;  ///< footprints' uncovered counts, stall test, waypoints
  double control = 0.0;     ///< strategy, safety filter, drive limits
  double world = 0.0;       ///< physics or kinematic integration
  double measure = 0.0;     ///< distances, violations, contacts, the step's record
};

class Simulation {
 public:
  /// `threads` for the footprint passes; results do not depend on it. `device`: the EGL
  /// device of the camera perception (avoidance.perception: camera).
  Simulation(const Scene& scene, int threads, std::optional<int> device = std::nullopt);
  Simulation(const Simulation&) = delete;
  Simulation& operator=(const Simulation&) = delete;
  ~Simulation();

  void step();
  /// Without sensing.occlusion: from the next step on, also keeps the map of what the cameras
  /// saw (CoverageTeam's audit), for team().unseen_covered_fraction(). A no-op with occlusion.
  void audit_occlusion();
  /// The last step, or the initial state before any (step 0): what recorders read.
  const StepRecord& record() const { return record_; }

  double time() const { return t_; }
  std::int64_t steps() const { return steps_; }
  const Scene& scene() const { return scene_; }
  const World& world() const { return *world_; }
  const CoverageTeam& team() const { return team_; }
  const Supervisor& supervisor() const { return supervisor_; }
  const std::vector<RobotState>& robots() const { return robots_; }
  const RunCounters& counters() const { return counters_; }
  const PhaseTimes& phase_times() const { return phases_; }
  /// Global error E: fraction of D with Q < C*.
  double global_error() const { return team_.global_map().uncovered_fraction(); }
  /// Robot i's rear proximity readings of the last step.
  const std::vector<RearReading>& rear(std::size_t robot) const { return rear_[robot]; }
  /// Bodies interpenetrating after the last step.
  const std::vector<Contact>& contacts() const { return contacts_; }
  /// The camera perception that feeds the switching strategy; null with perception from poses.
  const CameraPerception* perception() const { return perception_.get(); }

 private:
  void sense(std::vector<Pose>& poses);
  /// Robot i's command for the step from pose q: law or leg, strategy, safety, drive.
  void control(std::size_t i, const Pose& q);
  /// Where a ray leaves D (0 from outside), if within its range.
  std::optional<double> distance_to_edge(const Ray& ray) const;
  /// How far q's centre is outside D, m (0 inside).
  double excursion(const Pose& q) const;
  /// The obstacles that robot i's leg to its waypoint may have to go round.
  const std::vector<Obstacle>& obstacles_on_leg(std::size_t i, const Pose& q);
  void measure();
  void finish_record();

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
  DiscGrid obstacle_grid_;
  std::vector<std::size_t> near_obstacles_;
  std::vector<Obstacle> leg_obstacles_;
  /// Pairs (robot, body) below r and in contact at the last step, as sorted keys: memory and
  /// time follow the pairs that are near, not all pairs.
  std::vector<std::uint64_t> below_r_, below_r_now_;
  std::vector<std::uint64_t> touching_, touching_now_;
  std::vector<std::int64_t> patch_uncovered_;  ///< uncovered cells in each footprint, last step
  std::vector<int> turn_commit_;               ///< the rear rule's turn, kept while blocked
  std::vector<double> turn_kept_until_;        ///< the turn is remembered until then
  std::vector<DeadlockState> deadlock_;
  /// avoidance.perception camera: the strategy's neighbours, the camera's in the cone and the
  /// poses' outside it (the safety layer keeps the poses').
  std::unique_ptr<CameraPerception> perception_;
  std::vector<std::vector<Neighbour>> strategy_neighbours_;
  std::vector<Eigen::Vector2d> velocities_;
  PhaseTimes phases_;
  double t_ = 0.0;
  std::int64_t steps_ = 0;
  StepRecord record_;
};

}  // namespace covsim
