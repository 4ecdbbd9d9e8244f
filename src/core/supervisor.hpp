// The supervisor of spec section 5: detects a stall of the global error E, sends every agent
// to a waypoint in the uncovered area, turns it in place until its footprint touches
// uncovered area, then hands it back to the coverage law.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <deque>
#include <optional>
#include <random>
#include <vector>

#include "covsim/core/coverage_law.hpp"
#include "covsim/core/coverage_map.hpp"
#include "covsim/core/geometry.hpp"
#include "covsim/core/uncovered_search.hpp"

namespace covsim {

struct SupervisorParams {
  bool enabled = true;              ///< false: only watch for the first stall, never send waypoints
  double stall_rate = 2e-4;         ///< |dE/dt| below this (1/s) over `window` is a stall
  double window = 10.0;             ///< s
  double obstacle_clearance = 3.5;  ///< min distance of a waypoint from an obstacle surface, m
  double waypoint_separation = 3.0;  ///< min distance between two agents' waypoints, m
  double arrive_tolerance = 0.25;    ///< m
  double cruise_speed = 1.0;         ///< go-to-goal speed, m/s
  double heading_gain = 2.0;         ///< go-to-goal heading gain, 1/s
  double turn_rate = 1.0;            ///< in-place turn, rad/s
  double give_up_progress = 1.0;     ///< m of progress expected within give_up_time
  double give_up_time = 15.0;        ///< s
  /// m^2: smaller uncovered patches are sent to only once no larger one is left.
  double min_region_area = 0.05;
  /// 0: an agent is sent to the uncovered point itself (the paper). > 0: to a point this far
  /// short of it, from where it turns to face it: the point is then inside its cone (at
  /// R / 2 for the default), and a point next to an obstacle, too close to it for a
  /// waypoint, can still be seen from one. It arrives anywhere within the stand-off of the
  /// point; waypoints keep waypoint_separation from the robots that stay; when every point
  /// left was given up once, the given-up list is forgotten rather than the team stalling
  /// (once for each fall of E: trips that keep failing without progress do not loop).
  double standoff = 3.0;        ///< m
  double edge_clearance = 1.0;  ///< m: waypoints at least this far inside D
  /// Also send a robot alone once its footprint has met no uncovered cell for `window`
  /// seconds (the paper's supervisor acts on E alone, which keeps falling while any robot
  /// still covers, so idle robots wait for the last one).
  bool send_idle_robots = true;
  /// With a stand-off, a waypoint must see its point past every obstacle: on under
  /// sensing.occlusion, where a point seen only through an obstacle is never covered from
  /// there (make_controller sets it from the scene; it is not a key of its own).
  bool line_of_sight = false;
};

enum class AgentMode : std::uint8_t {
  coverage,     ///< law (11)
  to_waypoint,  ///< go-to-goal leg (avoidance stays active)
  turning,      ///< in-place turn until the footprint touches uncovered area
};
const char* to_string(AgentMode m);

/// A supervisor decision, for logs and plots. An activation of the team is one `activated`
/// event (agent -1) followed by a `sent` event for each robot it sends; a robot sent alone
/// (its footprint idle for a window) is one `sent_alone` event. So the events count what
/// summary.json counts: activations and robots sent alone.
struct SupervisorEvent {
  double t = 0.0;
  enum class Kind : std::uint8_t {
    activated,
    sent,
    sent_alone,
    arrived,
    resumed,
    gave_up
  } kind = Kind::activated;
  int agent = -1;  ///< -1 for an activation (all agents)
  Eigen::Vector2d waypoint = Eigen::Vector2d::Zero();
  bool random_pick = false;  ///< the closest-point search found nothing new
};

/// The way `dir` from `at`, less its parts towards the obstacles whose surface is within
/// `clearance` of `at`, at the same length: within a detour's circle a leg goes round the
/// obstacle, as a bug algorithm follows a boundary. Straight at one it goes round to the left.
Eigen::Vector2d slide_round(const Eigen::Vector2d& at, Eigen::Vector2d dir,
                            const std::vector<Obstacle>& obstacles, double clearance);

/// Where a leg from `from` to `to` aims now: `to`, or, when the segment passes within
/// radius + clearance of an obstacle's centre, the point at that distance from the first such
/// obstacle on the side the segment passes (a tangent detour re-planned every step, so the
/// agent rounds the obstacle and then heads straight on).
Eigen::Vector2d via_point(const Eigen::Vector2d& from, const Eigen::Vector2d& to,
                          const std::vector<Obstacle>& obstacles, double clearance);

class Supervisor {
 public:
  Supervisor(const SupervisorParams& p, std::size_t agents, std::uint64_t seed);

  /// Once per step after coverage integration. `touches_uncovered[i]`: agent i's footprint
  /// overlaps cells with global Q < C* (for every agent: the idle test needs it).
  /// `progressing[i]`: agent i's footprint brought a cell to C* or left one this step (its
  /// count of uncovered cells fell); empty: the same as touches_uncovered. An agent in
  /// coverage mode that has not progressed for a window is idle (send_idle_robots): one
  /// that waits at a barrier while cells at the rim of its footprint, where S is nearly
  /// zero, creep towards C* is idle too.
  void update(double t, const CoverageMap& global, const std::vector<Pose>& poses,
              const std::vector<Obstacle>& obstacles, const std::vector<bool>& touches_uncovered,
              const std::vector<bool>& progressing = {});

  /// Sends the agents `who` to waypoints now, as the idle test does: for a controller that
  /// knows itself when a robot is free (with `enabled` false, update then only follows legs).
  void send(double t, const CoverageMap& global, const std::vector<Pose>& poses,
            const std::vector<Obstacle>& obstacles, const std::vector<std::size_t>& who) {
    activate(t, global, poses, obstacles, who);
  }

  AgentMode mode(std::size_t i) const { return agents_[i].mode; }
  std::optional<Eigen::Vector2d> waypoint(std::size_t i) const;
  /// The uncovered point agent i was last sent to see (none before its first waypoint).
  std::optional<Eigen::Vector2d> target(std::size_t i) const {
    if (!agents_[i].last_waypoint) return std::nullopt;
    return agents_[i].target;
  }
  /// Nominal command of an agent that is not in coverage mode. A leg aims at via_point's
  /// detour around the obstacles in its way, slid round those it is close to (slide_round).
  Command leg_command(std::size_t i, const Pose& q,
                      const std::vector<Obstacle>& obstacles = {}) const;

  const std::vector<SupervisorEvent>& events() const { return events_; }
  int activations() const { return activations_; }
  /// Robots sent alone because their footprint had been idle for a window.
  int sends_alone() const { return sends_alone_; }
  /// The first time the stall test fired (also when the supervisor is disabled, which then
  /// only watches), and E at that time.
  std::optional<double> first_stall_time() const { return first_stall_time_; }
  double uncovered_at_first_stall() const { return uncovered_at_first_stall_; }

 private:
  struct Agent {
    AgentMode mode = AgentMode::coverage;
    Eigen::Vector2d waypoint = Eigen::Vector2d::Zero();
    Eigen::Vector2d target = Eigen::Vector2d::Zero();  ///< the uncovered point it is sent to see
    std::optional<Eigen::Vector2d> last_waypoint;
    double best_distance = 0.0;
    double best_time = 0.0;
    double turned = 0.0;
    double turn_needed = 0.0;  ///< on arrival: the bearing of the target, rad
    double idle_from = 0.0;    ///< since when its footprint has met no uncovered cell
  };

  bool stalled(double t, double E) const;
  /// Sends the agents `who` (all of them: a team activation) to waypoints.
  void activate(double t, const CoverageMap& global, const std::vector<Pose>& poses,
                const std::vector<Obstacle>& obstacles, const std::vector<std::size_t>& who);
  /// A waypoint and the uncovered point it serves.
  struct Pick {
    Eigen::Vector2d waypoint, target;
  };
  std::optional<Pick> pick_closest(UncoveredSearch& search, const CoverageMap& global,
                                   const Eigen::Vector2d& from,
                                   const std::vector<Obstacle>& obstacles,
                                   const std::vector<Eigen::Vector2d>& taken);
  std::optional<Pick> pick_random_interior(const CoverageMap& global, const Eigen::Vector2d& from,
                                           const std::vector<Obstacle>& obstacles,
                                           const std::vector<Eigen::Vector2d>& taken);
  /// The waypoint from which to see uncovered point p, approached from `from`: p itself
  /// (standoff 0) or the feasible point at the standoff from p nearest the line to `from`.
  std::optional<Eigen::Vector2d> waypoint_for(const Grid& g, const Eigen::Vector2d& p,
                                              const Eigen::Vector2d& from,
                                              const std::vector<Obstacle>& obstacles,
                                              const std::vector<Eigen::Vector2d>& taken) const;
  bool feasible(const Eigen::Vector2d& p, const std::vector<Obstacle>& obstacles,
                const std::vector<Eigen::Vector2d>& taken) const;

  SupervisorParams p_;
  std::vector<Agent> agents_;
  std::mt19937_64 rng_;
  std::deque<std::pair<double, double>> history_;  ///< (t, E) samples
  double idle_since_ = 0.0;                        ///< when all agents were last in coverage
  double last_t_ = 0.0;
  std::vector<Eigen::Vector2d> abandoned_;
  double E_when_forgiven_ = 2.0;  ///< E when the given-up points were last forgotten
  /// Where uncovered points are: cells of uncovered regions of at least min_region_area.
  std::optional<UncoveredSearch> search_;
  /// Every uncovered cell, specks too: where robots go once no region is left.
  std::optional<UncoveredSearch> specks_;
  std::vector<SupervisorEvent> events_;
  int activations_ = 0;
  int sends_alone_ = 0;
  std::optional<double> first_stall_time_;
  double uncovered_at_first_stall_ = 0.0;
};

}  // namespace covsim
