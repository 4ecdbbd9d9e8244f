#include "covsim/core/isotropic_controller.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "covsim/core/reachable.hpp"

namespace covsim {

namespace {
// m/s. H&S's law slows to nothing as the disk's last uncovered cells reach its rim, where grad S
// vanishes too: at 1 cm/s a robot needs four minutes to cross its own disk, so it is as good as
// stopped. A fresh uncovered half-disk drives the law at about 0.6 m/s (paper's gains).
constexpr double kVanishingSpeed = 0.01;
}  // namespace

double wrap_to_half_pi(double a) {
  const double w = wrap_angle(a);
  if (w > kPi / 2) return w - kPi;
  if (w <= -kPi / 2) return w + kPi;
  return w;
}

Command isotropic_command(const CoverageParams& cp, const FootprintSums& s, double rho0) {
  if (!(std::hypot(s.a1, s.a2) > 1e-9 * std::abs(s.hS) / rho0)) return {};
  return {cp.k_u * s.a1, cp.k_omega * wrap_to_half_pi(std::atan2(s.a2, s.a1))};
}

Command escape_command(const Pose& q, const Eigen::Vector2d& target, double speed, double gain) {
  const Eigen::Vector2d to = target - q.position();
  const double error = wrap_angle(std::atan2(to.y(), to.x()) - q.theta);
  return {std::min(speed, to.norm()) * std::cos(error), gain * wrap_to_half_pi(error)};
}

IsotropicController::IsotropicController(const PaperControllerParams& p, std::size_t robots)
    : PaperController(p, robots),
      p_(p),
      rho0_(disk_radius(p.sensing)),
      search_(static_cast<std::size_t>(1)),
      escape_(robots),
      given_up_(robots) {
  if (p.sensing.shape != FootprintShape::disk)
    throw std::invalid_argument("isotropic controller: sensing.shape must be disk, got cone");
}

void IsotropicController::begin_step(const TeamView& team) {
  PaperController::begin_step(team);
  global_ = team.global;
  if (aims_.empty() && global_ != nullptr) {
    aims_ = reachable_cells(global_->grid(), global_->mask(), p_.obstacles, p_.avoidance.r,
                            0.5 * rho0_);
    search_ = UncoveredSearch(static_cast<std::size_t>(
        std::ceil(p_.supervisor.min_region_area / global_->grid().cell_area())));
  }
}

Command IsotropicController::coverage_command_of(const RobotView& v) {
  const Command law = isotropic_command(p_.coverage, *v.sums, rho0_);
  Escape& e = escape_[v.id];
  const Eigen::Vector2d at = v.pose.position();
  if (e.target && global_ != nullptr) {
    const Grid& g = global_->grid();
    const int ix = static_cast<int>(std::floor((e.target->x() - g.xmin) / g.h));
    const int iy = static_cast<int>(std::floor((e.target->y() - g.ymin) / g.h));
    const double dist = (*e.target - at).norm();
    if (dist <= e.best_distance - p_.supervisor.give_up_progress) {
      e.best_distance = dist;
      e.best_time = v.t;
    }
    const bool covered = global_->at(ix, iy) >= static_cast<float>(global_->c_star());
    const bool stuck = v.t - e.best_time > p_.supervisor.give_up_time;
    if (stuck) given_up_[v.id].push_back(*e.target);
    if (covered || stuck || dist < 0.5 * rho0_) e.target.reset();
  }
  // A robot whose law pulls it at an obstacle's barrier, towards cells at its disk's rim that
  // the stand-off keeps there, has a gradient but no motion: it counts as stopped once it has
  // kept within half a metre for the supervisor's window.
  if (!e.anchor || (at - *e.anchor).norm() > 0.5 || e.target) {
    e.anchor = at;
    e.anchor_time = v.t;
  }
  const bool wedged = v.t - e.anchor_time >= p_.supervisor.window;
  const bool vanished = p_.coverage.k_u * std::hypot(v.sums->a1, v.sums->a2) < kVanishingSpeed;
  if (!e.target && (vanished || wedged) && global_ != nullptr) {
    e.anchor_time = v.t;
    const Grid& g = global_->grid();
    const bool worth =
        !e.searched_out || std::any_of(e.near_only.begin(), e.near_only.end(), [&](std::size_t c) {
          return (g.centre(c) - at).norm() >= rho0_;
        });
    const std::vector<Eigen::Vector2d>& skip = given_up_[v.id];
    std::optional<std::size_t> k;
    if (worth) {
      e.near_only.clear();
      search_.begin(*global_);
      k = search_.nearest(at, [&](std::size_t c) {
        if (!aims_[c]) return false;
        const Eigen::Vector2d p = g.centre(c);
        for (const Eigen::Vector2d& s : skip)
          if ((p - s).norm() < p_.supervisor.give_up_progress) return false;
        if ((p - at).norm() < rho0_) {
          e.near_only.push_back(c);
          return false;
        }
        return true;
      });
      e.searched_out = !k;
    }
    if (k) {
      e.target = g.centre(*k);
      e.best_distance = (*e.target - at).norm();
      e.best_time = v.t;
    }
  }
  if (!e.target) return law;
  return escape_command(v.pose, *e.target, p_.supervisor.cruise_speed, p_.supervisor.heading_gain);
}

ControlOutput IsotropicController::command(const RobotView& v) {
  // A supervisor leg replaces the escape: the robot comes back to the law somewhere else.
  if (supervisor()->mode(v.id) != AgentMode::coverage) escape_[v.id].target.reset();
  ControlOutput out = PaperController::command(v);
  if (out.mode == AgentMode::coverage && escape_[v.id].target) out.waypoint = escape_[v.id].target;
  return out;
}

}  // namespace covsim
