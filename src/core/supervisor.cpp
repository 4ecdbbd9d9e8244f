#include "covsim/core/supervisor.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>

#include "covsim/core/unicycle.hpp"
#include "covsim/core/visibility.hpp"

namespace covsim {

namespace {
constexpr double kTwoPi = 6.28318530717958647692;
}

const char* to_string(AgentMode m) {
  switch (m) {
    case AgentMode::coverage:
      return "coverage";
    case AgentMode::to_waypoint:
      return "to_waypoint";
    case AgentMode::turning:
      return "turning";
  }
  return "unknown";
}

Supervisor::Supervisor(const SupervisorParams& p, std::size_t agents, std::uint64_t seed)
    : p_(p), agents_(agents), rng_(seed) {}

std::optional<Eigen::Vector2d> Supervisor::waypoint(std::size_t i) const {
  if (agents_[i].mode == AgentMode::coverage) return std::nullopt;
  return agents_[i].waypoint;
}

Eigen::Vector2d via_point(const Eigen::Vector2d& from, const Eigen::Vector2d& to,
                          const std::vector<Obstacle>& obstacles, double clearance) {
  const Eigen::Vector2d seg = to - from;
  const double len2 = seg.squaredNorm();
  if (!(len2 > 0.0)) return to;
  double first = std::numeric_limits<double>::infinity();
  std::optional<Eigen::Vector2d> via;
  for (const Obstacle& o : obstacles) {
    const double reach = o.radius + clearance;
    // Only obstacles whose centre projects onto the segment ahead of the agent: one beside
    // or behind it is not in the way (aiming round it would turn the agent back and forth).
    const double s = (o.centre - from).dot(seg) / len2;
    if (!(s > 0.0) || s >= 1.0 || s > first) continue;
    const Eigen::Vector2d closest = from + s * seg;
    const Eigen::Vector2d off = closest - o.centre;
    if (off.norm() >= reach) continue;
    if ((to - o.centre).norm() < reach) continue;  // the goal itself is near it: go
    Eigen::Vector2d side = off;
    if (!(side.squaredNorm() > 1e-12)) side = Eigen::Vector2d(-seg.y(), seg.x());  // left
    first = s;
    const Eigen::Vector2d point = o.centre + reach * side.normalized();
    // Aim a little past the tangent point along the detour, so the agent keeps moving round.
    const Eigen::Vector2d tangent(-side.y(), side.x());
    const double sign = tangent.dot(seg) >= 0.0 ? 1.0 : -1.0;
    via = point + 0.5 * reach * sign * tangent.normalized();
  }
  return via ? *via : to;
}

Eigen::Vector2d slide_round(const Eigen::Vector2d& at, Eigen::Vector2d dir,
                            const std::vector<Obstacle>& obstacles, double clearance) {
  // Breitenmoser et al.'s Voronoi robots follow boundaries with TangentBug. Without this a
  // leg whose aim points partly at an obstacle it is parked beside (a robot
  // that stopped r off its surface, inside the detour's circle) stops at the barrier there,
  // where the obstacles' rule cuts u to nothing, turns back and forth, and gives up.
  const double length = dir.norm();
  for (const Obstacle& o : obstacles) {
    const Eigen::Vector2d n = (o.centre - at).normalized();
    if ((o.centre - at).norm() - o.radius >= clearance) continue;
    const double in = dir.dot(n);
    if (in <= 0.0) continue;
    dir -= in * n;
    if (!(dir.squaredNorm() > 1e-12 * length * length)) dir = Eigen::Vector2d(-n.y(), n.x());
  }
  const double left = dir.norm();
  return left > 0.0 ? dir * (length / left) : dir;
}

Command Supervisor::leg_command(std::size_t i, const Pose& q,
                                const std::vector<Obstacle>& obstacles) const {
  const Agent& a = agents_[i];
  if (a.mode == AgentMode::turning) {
    // Towards the uncovered point first, the short way; once it is ahead, a full turn.
    const Eigen::Vector2d to = a.target - q.position();
    const double err = wrap_angle(std::atan2(to.y(), to.x()) - q.theta);
    if (p_.standoff > 0.0 && a.turned < std::abs(a.turn_needed) && std::abs(err) > 0.05)
      return {0.0, std::copysign(p_.turn_rate, err)};
    return {0.0, p_.turn_rate};
  }
  if (a.mode != AgentMode::to_waypoint) return {};
  const Eigen::Vector2d at = q.position();
  const Eigen::Vector2d aim = via_point(at, a.waypoint, obstacles, p_.obstacle_clearance);
  return go_to(q, at + slide_round(at, aim - at, obstacles, p_.obstacle_clearance), p_.cruise_speed,
               p_.heading_gain);
}

bool Supervisor::stalled(double t, double E) const {
  if (E <= 0.0 || history_.empty() || t - idle_since_ < p_.window) return false;
  const auto& [t0, e0] = history_.front();
  if (t - t0 < p_.window) return false;
  return std::abs(e0 - E) / (t - t0) < p_.stall_rate;
}

void Supervisor::update(double t, const CoverageMap& global, const std::vector<Pose>& poses,
                        const std::vector<Obstacle>& obstacles,
                        const std::vector<bool>& touches_uncovered,
                        const std::vector<bool>& progressing) {
  const double E = global.uncovered_fraction();
  const double elapsed = t - last_t_;
  last_t_ = t;

  bool any_leg = false;
  bool someone_resumed = false;
  for (std::size_t i = 0; i < agents_.size(); ++i) {
    Agent& a = agents_[i];
    if (a.mode == AgentMode::to_waypoint) {
      const double dist = (a.waypoint - poses[i].position()).norm();
      // With a stand-off the waypoint only guides: anywhere at the stand-off from the target
      // sees it as well, and another robot may hold the waypoint itself.
      const bool near_target =
          p_.standoff > 0.0 && (a.target - poses[i].position()).norm() <=
                                   (a.waypoint - a.target).norm() + p_.arrive_tolerance;
      if (dist < p_.arrive_tolerance || near_target) {
        a.mode = AgentMode::turning;
        a.turned = 0.0;
        const Eigen::Vector2d to = a.target - poses[i].position();
        a.turn_needed = wrap_angle(std::atan2(to.y(), to.x()) - poses[i].theta);
        events_.push_back(
            {t, SupervisorEvent::Kind::arrived, static_cast<int>(i), a.waypoint, false});
      } else if (dist <= a.best_distance - p_.give_up_progress) {
        a.best_distance = dist;
        a.best_time = t;
      } else if (t - a.best_time > p_.give_up_time) {
        abandoned_.push_back(a.waypoint);
        a.mode = AgentMode::coverage;
        someone_resumed = true;
        events_.push_back(
            {t, SupervisorEvent::Kind::gave_up, static_cast<int>(i), a.waypoint, false});
      }
    } else if (a.mode == AgentMode::turning) {
      a.turned += p_.turn_rate * elapsed;
      if (touches_uncovered[i] || a.turned >= kTwoPi + std::abs(a.turn_needed)) {
        a.mode = AgentMode::coverage;
        someone_resumed = true;
        events_.push_back(
            {t, SupervisorEvent::Kind::resumed, static_cast<int>(i), a.waypoint, false});
      }
    }
    any_leg = any_leg || a.mode != AgentMode::coverage;
    const bool busy = progressing.empty() ? touches_uncovered[i] : progressing[i];
    if (a.mode != AgentMode::coverage || busy) a.idle_from = t;
  }
  // A robot whose footprint has met no uncovered cell for a window is stalled on its own,
  // while the rest of the team may still be covering (E then keeps falling and the team's
  // test never fires): it is sent alone.
  if (p_.enabled && p_.send_idle_robots) {
    std::vector<std::size_t> idle;
    for (std::size_t i = 0; i < agents_.size(); ++i) {
      if (agents_[i].mode == AgentMode::coverage && t - agents_[i].idle_from >= p_.window &&
          E > 0.0)
        idle.push_back(i);
    }
    if (!idle.empty()) {
      activate(t, global, poses, obstacles, idle);
      for (std::size_t i : idle) agents_[i].idle_from = t;
      for (const Agent& a : agents_) any_leg = any_leg || a.mode != AgentMode::coverage;
    }
  }
  if (someone_resumed && !any_leg) {
    // The stall test starts afresh once the whole team is back on the coverage law.
    idle_since_ = t;
    history_.clear();
  }
  if (any_leg) return;

  const double sample = p_.window / 100.0;
  if (history_.empty() || t - history_.back().first >= sample) history_.emplace_back(t, E);
  while (history_.size() > 1 && history_[1].first <= t - p_.window) history_.pop_front();

  if (!stalled(t, E)) return;
  if (!first_stall_time_) {
    first_stall_time_ = t;
    uncovered_at_first_stall_ = E;
  }
  if (p_.enabled) {
    std::vector<std::size_t> all(agents_.size());
    for (std::size_t i = 0; i < all.size(); ++i) all[i] = i;
    activate(t, global, poses, obstacles, all);
  } else {
    history_.clear();  // watching only: report the first stall, do not fire every step
    idle_since_ = std::numeric_limits<double>::infinity();
  }
}

bool Supervisor::feasible(const Eigen::Vector2d& p, const std::vector<Obstacle>& obstacles,
                          const std::vector<Eigen::Vector2d>& taken) const {
  for (const Obstacle& o : obstacles) {
    if ((p - o.centre).norm() - o.radius < p_.obstacle_clearance) return false;
  }
  for (const Eigen::Vector2d& w : taken) {
    if ((p - w).norm() < p_.waypoint_separation) return false;
  }
  for (const Eigen::Vector2d& w : abandoned_) {
    if ((p - w).norm() < p_.give_up_progress) return false;
  }
  return true;
}

std::optional<Eigen::Vector2d> Supervisor::waypoint_for(
    const Grid& g, const Eigen::Vector2d& p, const Eigen::Vector2d& from,
    const std::vector<Obstacle>& obstacles, const std::vector<Eigen::Vector2d>& taken) const {
  const double m = p_.edge_clearance;
  auto inside = [&](const Eigen::Vector2d& w) {
    return w.x() >= g.xmin + m && w.x() <= g.xmin + g.nx * g.h - m && w.y() >= g.ymin + m &&
           w.y() <= g.ymin + g.ny * g.h - m;
  };
  auto sees = [&](const Eigen::Vector2d& w, const Eigen::Vector2d& target) {
    for (const Obstacle& o : obstacles)
      if (blocks(Disc{o.centre, o.radius}, w, target)) return false;
    return true;
  };
  if (!(p_.standoff > 0.0)) {
    if (inside(p) && feasible(p, obstacles, taken)) return p;
    return std::nullopt;
  }
  // Around p at the standoff, starting on the side `from` is on, alternating left and right.
  const Eigen::Vector2d back = from - p;
  const double a0 = back.squaredNorm() > 0.0 ? std::atan2(back.y(), back.x()) : 0.0;
  // At the stand-off first, then half as far again (still inside an R of twice the
  // stand-off): a point hugging an obstacle has no waypoint at the stand-off that keeps
  // obstacle_clearance from the obstacle, but one farther out does.
  constexpr int kDirections = 24;
  for (const double reach : {p_.standoff, 1.5 * p_.standoff}) {
    for (int k = 0; k < kDirections; ++k) {
      const int step = (k + 1) / 2 * (k % 2 == 0 ? 1 : -1);
      const double a = a0 + kTwoPi * step / kDirections;
      const Eigen::Vector2d w = p + reach * Eigen::Vector2d(std::cos(a), std::sin(a));
      if (inside(w) && feasible(w, obstacles, taken) && (!p_.line_of_sight || sees(w, p))) return w;
    }
  }
  return std::nullopt;
}

std::optional<Supervisor::Pick> Supervisor::pick_closest(
    UncoveredSearch& search, const CoverageMap& global, const Eigen::Vector2d& from,
    const std::vector<Obstacle>& obstacles, const std::vector<Eigen::Vector2d>& taken) {
  const Grid& g = global.grid();
  // Candidate cells nearest first (ties by index: deterministic); the first with a waypoint.
  std::optional<Pick> pick;
  search.nearest(from, [&](std::size_t k) {
    const int ix = static_cast<int>(k % static_cast<std::size_t>(g.nx));
    const int iy = static_cast<int>(k / static_cast<std::size_t>(g.nx));
    const Eigen::Vector2d p(g.centre_x(ix), g.centre_y(iy));
    if (auto w = waypoint_for(g, p, from, obstacles, taken)) pick = Pick{*w, p};
    return pick.has_value();
  });
  return pick;
}

std::optional<Supervisor::Pick> Supervisor::pick_random_interior(
    const CoverageMap& global, const Eigen::Vector2d& from, const std::vector<Obstacle>& obstacles,
    const std::vector<Eigen::Vector2d>& taken) {
  const Grid& g = global.grid();
  auto uncovered = [&](int ix, int iy) {
    if (ix < 0 || iy < 0 || ix >= g.nx || iy >= g.ny)
      return true;  // D's edge does not bound the region
    return search_->uncovered(g.index(ix, iy));
  };
  // Interior: the cells half a metre away in the 8 principal directions are uncovered too.
  const int m = std::max(1, static_cast<int>(std::lround(0.5 / g.h)));
  std::vector<std::size_t> candidates;
  search_->all(candidates);
  std::vector<Eigen::Vector2d> interior, any;
  for (std::size_t k : candidates) {
    const int ix = static_cast<int>(k % static_cast<std::size_t>(g.nx));
    const int iy = static_cast<int>(k / static_cast<std::size_t>(g.nx));
    const Eigen::Vector2d p(g.centre_x(ix), g.centre_y(iy));
    any.push_back(p);
    bool inner = true;
    for (int dy = -1; dy <= 1 && inner; ++dy)
      for (int dx = -1; dx <= 1 && inner; ++dx) inner = uncovered(ix + dx * m, iy + dy * m);
    if (inner) interior.push_back(p);
  }
  const std::vector<Eigen::Vector2d>& pool = interior.empty() ? any : interior;
  if (pool.empty()) return std::nullopt;
  // Modulo, not a std distribution: the pick must be the same with every standard library.
  // From the drawn cell on, the first that has a waypoint.
  const std::size_t start = static_cast<std::size_t>(rng_() % pool.size());
  for (std::size_t k = 0; k < pool.size(); ++k) {
    const Eigen::Vector2d& p = pool[(start + k) % pool.size()];
    if (auto w = waypoint_for(g, p, from, obstacles, taken)) return Pick{*w, p};
  }
  return std::nullopt;
}

void Supervisor::activate(double t, const CoverageMap& global, const std::vector<Pose>& poses,
                          const std::vector<Obstacle>& obstacles,
                          const std::vector<std::size_t>& who) {
  if (!search_) {
    search_.emplace(
        static_cast<std::size_t>(std::ceil(p_.min_region_area / global.grid().cell_area())));
    specks_.emplace(1);
  }
  search_->begin(global);
  bool specks_begun = false;
  // Waypoints of agents already on a leg are taken; with stand-offs, so are the places of
  // the agents that stay (a waypoint inside another robot's barrier cannot be reached).
  const bool team = who.size() == agents_.size();
  std::vector<Eigen::Vector2d> taken;
  for (std::size_t j = 0; j < agents_.size(); ++j) {
    if (agents_[j].mode != AgentMode::coverage) {
      taken.push_back(agents_[j].waypoint);
    } else if (p_.standoff > 0.0 && std::find(who.begin(), who.end(), j) == who.end()) {
      taken.push_back(poses[j].position());
    }
  }
  const std::size_t abandoned_before = abandoned_.size();
  std::vector<SupervisorEvent> sent;
  for (std::size_t i : who) {
    Agent& a = agents_[i];
    const Eigen::Vector2d from = poses[i].position();
    std::optional<Pick> pick = pick_closest(*search_, global, from, obstacles, taken);
    // The closest point is no news when it is where this agent was already sent.
    bool random_pick = false;
    if (!pick ||
        (a.last_waypoint && (pick->waypoint - *a.last_waypoint).norm() < p_.give_up_progress)) {
      if (auto r = pick_random_interior(global, from, obstacles, taken)) {
        pick = r;
        random_pick = true;
      }
    }
    if (!pick) {
      // Nothing worth a trip is left but specks below min_region_area: they are visited last,
      // so that the team reaches E = 0 instead of leaving them for good.
      if (!specks_begun) {
        specks_->begin(global);
        specks_begun = true;
      }
      pick = pick_closest(*specks_, global, from, obstacles, taken);
    }
    if (!pick) continue;
    a.mode = AgentMode::to_waypoint;
    a.waypoint = pick->waypoint;
    a.target = pick->target;
    a.last_waypoint = pick->waypoint;
    a.best_distance = (pick->waypoint - from).norm();
    a.best_time = t;
    taken.push_back(pick->waypoint);
    sent.push_back({t, team ? SupervisorEvent::Kind::sent : SupervisorEvent::Kind::sent_alone,
                    static_cast<int>(i), pick->waypoint, random_pick});
  }
  if (team) history_.clear();
  const double E = global.uncovered_fraction();
  if (sent.empty() && abandoned_before > 0 && p_.standoff > 0.0 && E < E_when_forgiven_) {
    // Every point left was given up once: the trips failed for reasons that pass (other
    // robots in the way), so forget them and try again rather than stall for good. Only
    // once for each fall of E, so that trips that keep failing do not loop.
    E_when_forgiven_ = E;
    abandoned_.clear();
    activate(t, global, poses, obstacles, who);
    return;
  }
  if (sent.empty()) {
    // Nothing left that has a waypoint: not an activation; the stall test starts afresh.
    if (team) idle_since_ = t;
    return;
  }
  if (team) {
    ++activations_;
    events_.push_back({t, SupervisorEvent::Kind::activated, -1, Eigen::Vector2d::Zero(), false});
  } else {
    sends_alone_ += static_cast<int>(sent.size());
  }
  events_.insert(events_.end(), sent.begin(), sent.end());
}

}  // namespace covsim
