// The isotropic baseline (Hussein and Stipanovic 2007): the paper's controller with a disk
// footprint of the cone's area (SensingParams::shape = disk) and H&S's gradient law in place of
// law (11), with H&S's way off a vanishing gradient; the switching strategy and the supervisor
// stay the paper's, so a comparison of the two measures the footprint and the law alone.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <optional>
#include <vector>

#include "covsim/core/coverage_law.hpp"
#include "covsim/core/paper_controller.hpp"
#include "covsim/core/uncovered_search.hpp"

namespace covsim {

/// wrap_angle(a) folded onto (-pi/2, pi/2]: the angle from the heading to the nearer direction
/// of the line at angle a (the robot may drive either way along it).
double wrap_to_half_pi(double a);

/// H&S's point-robot law v = k (a1 e_theta + a2 n_theta) tracked by a unicycle: u = k_u a1 (the
/// law's velocity along the heading, signed, so it may back along the gradient) and
/// omega = k_omega wrap_to_half_pi(atan2(a2, a1)), which turns the heading axis onto the
/// gradient's line. k_omega (s^-1) serves as that heading gain: it is the law's turn gain, 1.0
/// in every scene, which aligns the axis in about a second. No gradient, no command: a gradient
/// below 1e-9 of its scale hS / rho0 (rho0 the disk's radius, m) counts as none, since a robot at
/// rest on its own symmetric coverage has a gradient of rounding noise whose atan2 would turn it
/// at random.
Command isotropic_command(const CoverageParams& cp, const FootprintSums& s, double rho0);

/// The escape leg's command towards `target`: the go-to-goal of the supervisor's legs, except
/// that, the disk knowing no front, it backs towards a target behind it rather than turning
/// round: u = min(speed, distance) cos(error), omega = gain wrap_to_half_pi(error).
Command escape_command(const Pose& q, const Eigen::Vector2d& target, double speed, double gain);

class IsotropicController : public PaperController {
 public:
  /// p.sensing.shape must be disk (the footprint sums the command reads are the disk's).
  IsotropicController(const PaperControllerParams& p, std::size_t robots);

  std::string name() const override { return "isotropic"; }
  void begin_step(const TeamView& team) override;
  ControlOutput command(const RobotView& view) override;

  /// Where robot i is escaping to, if it is (a cell centre of the global map).
  std::optional<Eigen::Vector2d> escape_target(std::size_t i) const { return escape_[i].target; }

 private:
  /// The way off a vanishing gradient. H&S, as their follow-ups describe it, switch an agent
  /// whose coverage law has come to rest before D is covered to a linear feedback towards a
  /// point with Q < C*; which point is left open (the paper's text was not at hand here), and
  /// the standard choice is taken, the nearest. Here: a robot whose law would move it slower than
  /// kVanishingSpeed, or that has not moved for the supervisor's window, is driven to the
  /// nearest uncovered cell of the global map that lies outside its disk and that a disk held
  /// r from the obstacles can bring within half its radius, until that cell is within half
  /// the disk's radius (where S is over half its peak) or covered, or it gives up as the
  /// supervisor's legs do; then the law.
  Command coverage_command_of(const RobotView& v) override;

  struct Escape {
    std::optional<Eigen::Vector2d> target;
    double best_distance = 0.0;             ///< m, the nearest it came
    double best_time = 0.0;                 ///< s, when it came nearer by give_up_progress last
    std::optional<Eigen::Vector2d> anchor;  ///< where it was when it last moved 0.5 m
    double anchor_time = 0.0;               ///< s, when it was there
    /// The last search found nothing; it turned down `near_only` only for lying within the
    /// disk. Q only grows and given-up points only add up, so no other cell can be taken
    /// until a search succeeds: while all of them stay within the disk, another search would
    /// find nothing (and on a map whose rest is out of reach it scans D every step).
    bool searched_out = false;
    std::vector<std::size_t> near_only;
  };

  PaperControllerParams p_;
  double rho0_;  ///< the disk's radius, m
  const CoverageMap* global_ = nullptr;
  /// The cells an escape may aim at: those within half the disk's radius of a position r
  /// off every obstacle (core/reachable.hpp), built on the first map.
  std::vector<std::uint8_t> aims_;
  UncoveredSearch search_;
  std::vector<Escape> escape_;
  /// Per robot, the targets it gave up (an obstacle's barrier kept it from them).
  std::vector<std::vector<Eigen::Vector2d>> given_up_;
};

}  // namespace covsim
