// One run of a scene, step by step, in the fixed order of DESIGN.md:
// sense -> control (with the fused coverage pass) -> act -> record.
#pragma once

#include <cstdint>
#include <exception>
#include <functional>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "covsim/app/external_controller.hpp"
#include "covsim/app/step_record.hpp"
#include "covsim/core/controller.hpp"
#include "covsim/core/disc_grid.hpp"
#include "covsim/core/neighbour_grid.hpp"
#include "covsim/core/safety.hpp"
#include "covsim/core/strategy.hpp"
#include "covsim/core/team.hpp"
#include "covsim/io/scene.hpp"
#include "covsim/world/world.hpp"

namespace covsim {

class Renderer;

class CameraPerception;

/// The controller the scene's `controller:` key names.
std::unique_ptr<Controller> make_controller(const Scene& scene);

struct SimulationOptions {
  int threads = 1;            ///< for the footprint passes; results do not depend on it
  std::optional<int> device;  ///< the EGL device of the camera perception
  /// Keep every Q_i as one dense array (O(D) memory per robot) instead of growing row spans:
  /// what zero-copy views of Q_i need. Results do not depend on it.
  bool dense_own_maps = false;
  /// The camera perception's renderer when the run shares one with its frames (open_renderer);
  /// null: the simulation opens its own on `device` if the perception needs one.
  std::shared_ptr<Renderer> renderer;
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
  Simulation(const Scene& scene, const SimulationOptions& opt);
  Simulation(const Simulation&) = delete;
  Simulation& operator=(const Simulation&) = delete;
  ~Simulation();

  /// Throws ControllerError, naming the controller, the robot and the step, when a
  /// controller fails.
  void step();
  /// From the next step on, `c` drives `robots` (all of them when empty) instead of the
  /// scene's controller, through the same safety layer, limits and world; null: the scene's
  /// controller drives them all again.
  void drive(std::shared_ptr<ExternalController> c, std::vector<std::size_t> robots = {});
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
  /// What drives the robots: the scene's controller, or it with an external one (drive()).
  const Controller& controller() const {
    return driven_ ? static_cast<const Controller&>(*driven_) : *controller_;
  }
  /// The scene controller's supervisor; null for a controller without one.
  const Supervisor* supervisor() const { return controller_->supervisor(); }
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
  /// Every robot's controller output for the step, into outputs_.
  void decide(const std::vector<Pose>& poses, const TeamView& team);
  /// Robot i's controller output through the safety layer and the drive, into the world.
  void actuate(std::size_t i, const Pose& q, const ControlOutput& out);
  /// Where a ray leaves D (0 from outside), if within its range.
  std::optional<double> distance_to_edge(const Ray& ray) const;
  void measure();
  void finish_record();
  Controller& active() { return driven_ ? static_cast<Controller&>(*driven_) : *controller_; }

  Scene scene_;
  int threads_;
  std::unique_ptr<World> world_;
  CoverageTeam team_;
  std::unique_ptr<Controller> controller_;
  /// The scene's controller with the robots an external controller drives (drive()); null
  /// while the scene's controller drives them all.
  std::unique_ptr<ExternallyDriven> driven_;
  std::vector<RobotView> views_;
  std::vector<ControlOutput> outputs_;
  std::vector<std::optional<Eigen::Vector2d>> waypoints_;
  StepMetrics metrics_;
  RunCounters counters_;
  NeighbourGrid grid_;
  std::vector<Eigen::Vector2d> positions_, previous_;  ///< this step's and the last one's
  std::vector<std::size_t> near_;
  std::vector<Contact> contacts_;
  std::vector<std::vector<Neighbour>> neighbours_;
  std::vector<std::vector<RearReading>> rear_;
  std::vector<Ray> rays_;
  std::vector<RayHit> hits_;
  DiscGrid obstacle_grid_;
  std::vector<std::size_t> near_obstacles_;
  /// Pairs (robot, body) below r and in contact at the last step, as sorted keys: memory and
  /// time follow the pairs that are near, not all pairs.
  std::vector<std::uint64_t> below_r_, below_r_now_;
  std::vector<std::uint64_t> touching_, touching_now_;
  std::vector<std::int64_t> patch_uncovered_;  ///< uncovered cells in each footprint, last step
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
