#include "covsim/core/lawnmower.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <stdexcept>

#include "covsim/core/strategy.hpp"
#include "covsim/core/supervisor.hpp"
#include "covsim/core/unicycle.hpp"

namespace covsim {

namespace {

// Room between the body and D's edge at a lane's ends and beside the outer lanes, m: the robot
// turns in place there, and the wheel-speed limits of a real profile overshoot a little.
constexpr double kWallMargin = 0.25;
// The angle between consecutive points of an obstacle's headland, rad (15 degrees).
constexpr double kArcStep = kPi / 12.0;
// The longest step between the points of D's headland, m: fine enough to cut it where an
// obstacle's inflated circle crosses it.
constexpr double kEdgeStep = 0.5;
// Slack of the geometric tests against rounding, m.
constexpr double kSlack = 1e-9;
// A sweep point where the path turns by more than this is a corner to reach, rad (80 degrees:
// past 90 the carrot folds back onto the robot; just under it the robot would crawl).
constexpr double kCornerTurn = 4.0 * kPi / 9.0;
// A transit goes round an obstacle when its straight line passes this far inside the inflated
// circle, m: lanes end on the circle, and the chord to the next lane's end dips a little.
constexpr double kTransitInside = 0.15;
// How far ahead round the circle a transit on it aims, rad: the chord dips 1 - cos(0.15), half a
// percent of the radius, inside.
constexpr double kRoundStep = 0.3;
// The headland along D's edges runs this many lane spacings in from them.
constexpr double kHeadlandInset = 0.45;
// Pieces of a pass shorter than this are left out, m (they sweep nothing a neighbour does not).
constexpr double kShortestPass = 0.05;

double edge_clearance(const LawnmowerParams& p) { return p.body_radius + kWallMargin; }

Domain inset(const Domain& d, double m) { return {d.xmin + m, d.ymin + m, d.xmax - m, d.ymax - m}; }

// The sweep frame (the slice sweeps along its x) from the world and back: a swap of x and y
// when the lanes run along the world's x.
Eigen::Vector2d swap_if(bool swap, const Eigen::Vector2d& p) {
  return swap ? Eigen::Vector2d(p.y(), p.x()) : p;
}
Domain swap_if(bool swap, const Domain& d) {
  return swap ? Domain{d.ymin, d.xmin, d.ymax, d.xmax} : d;
}

// Whether robot i must reach path[k], a sweep point, before it heads on: the pass's end, or a
// corner sharper than kCornerTurn.
bool must_reach(const std::vector<PathPoint>& path, std::size_t k) {
  if (k + 1 == path.size() || !path[k + 1].sweep) return true;
  const Eigen::Vector2d in = path[k].p - path[k - 1].p;
  const Eigen::Vector2d out = path[k + 1].p - path[k].p;
  return in.dot(out) < std::cos(kCornerTurn) * in.norm() * out.norm();
}

double segment_distance(const Eigen::Vector2d& a, const Eigen::Vector2d& b,
                        const Eigen::Vector2d& c) {
  const Eigen::Vector2d ab = b - a;
  const double t = std::clamp((c - a).dot(ab) / std::max(ab.squaredNorm(), kSlack), 0.0, 1.0);
  return (a + t * ab - c).norm();
}

// Where passes may run: D less its wall clearance, outside every inflated obstacle.
struct Allowed {
  Domain inner;
  const std::vector<Disc>* discs;

  bool point(const Eigen::Vector2d& q) const {
    return q.x() >= inner.xmin - kSlack && q.x() <= inner.xmax + kSlack &&
           q.y() >= inner.ymin - kSlack && q.y() <= inner.ymax + kSlack;
  }
  bool segment(const Eigen::Vector2d& a, const Eigen::Vector2d& b) const {
    if (!point(a) || !point(b)) return false;
    for (const Disc& c : *discs)
      if (segment_distance(a, b, c.centre) < c.radius - 1e-6) return false;
    return true;
  }
};

// Where a transit from `from` to `to` aims now: `to`, or round the first obstacle whose inflated
// circle its line cuts, the shorter way that stays clear of D's edges: the tangent point and a
// little past it, or a step ahead along the circle once on it. (via_point's aim beside the
// obstacle, half a radius on, cuts the circle's chord from a robot already near it.)
Eigen::Vector2d round_obstacles(const Eigen::Vector2d& from, const Eigen::Vector2d& to,
                                const std::vector<Disc>& discs, const Domain& inner) {
  const Disc* first = nullptr;
  double first_s = std::numeric_limits<double>::infinity();
  const Eigen::Vector2d seg = to - from;
  for (const Disc& c : discs) {
    if (segment_distance(from, to, c.centre) >= c.radius - kTransitInside) continue;
    const double s = (c.centre - from).dot(seg);
    if (s < first_s) {
      first_s = s;
      first = &c;
    }
  }
  if (first == nullptr) return to;
  const Disc& c = *first;
  const Eigen::Vector2d u = from - c.centre;
  const double d = u.norm();
  const double a_from = std::atan2(u.y(), u.x());
  const Eigen::Vector2d g = to - c.centre;
  const double turn = wrap_angle(std::atan2(g.y(), g.x()) - a_from);  // anticlockwise > 0
  auto clear = [&](double sign) {
    const double span = sign * turn >= 0.0 ? std::abs(turn) : 2.0 * kPi - std::abs(turn);
    for (int k = 1; k <= 12; ++k) {
      const double a = a_from + sign * span * k / 12.0;
      const Eigen::Vector2d q = c.centre + c.radius * Eigen::Vector2d(std::cos(a), std::sin(a));
      if (q.x() < inner.xmin || q.x() > inner.xmax || q.y() < inner.ymin || q.y() > inner.ymax)
        return false;
    }
    return true;
  };
  double sign = turn >= 0.0 ? 1.0 : -1.0;
  if (!clear(sign) && clear(-sign)) sign = -sign;
  const double tangent = d > c.radius ? std::acos(c.radius / d) : 0.0;
  const double a = a_from + sign * (tangent + kRoundStep);
  return c.centre +
         c.radius / std::cos(0.5 * kRoundStep) * Eigen::Vector2d(std::cos(a), std::sin(a));
}

double polyline_length(const std::vector<Eigen::Vector2d>& pts) {
  double len = 0.0;
  for (std::size_t k = 1; k < pts.size(); ++k) len += (pts[k] - pts[k - 1]).norm();
  return len;
}

// A closed loop (first point = last) cut into the runs of its segments that stay allowed,
// starting from its first point when it is whole (so that its end sees its start).
std::vector<std::vector<Eigen::Vector2d>> clip_loop(const std::vector<Eigen::Vector2d>& loop,
                                                    const Allowed& allowed) {
  const std::size_t n = loop.size() - 1;  // segments
  std::vector<bool> ok(n);
  std::size_t first_cut = n;
  for (std::size_t k = 0; k < n; ++k) {
    ok[k] = allowed.segment(loop[k], loop[k + 1]);
    if (!ok[k] && first_cut == n) first_cut = k;
  }
  if (first_cut == n) return {loop};
  std::vector<std::vector<Eigen::Vector2d>> runs;
  std::vector<Eigen::Vector2d> run;
  for (std::size_t j = 1; j <= n; ++j) {
    const std::size_t k = (first_cut + j) % n;
    if (ok[k]) {
      if (run.empty()) run.push_back(loop[k]);
      run.push_back(loop[k + 1]);
    } else if (!run.empty()) {
      runs.push_back(run);
      run.clear();
    }
  }
  if (!run.empty()) runs.push_back(run);
  return runs;
}

// The loop from its point nearest `from` on, once round (first point = last).
std::vector<Eigen::Vector2d> rotate_to(std::vector<Eigen::Vector2d> loop,
                                       const Eigen::Vector2d& from) {
  loop.pop_back();
  std::size_t best = 0;
  for (std::size_t k = 1; k < loop.size(); ++k)
    if ((loop[k] - from).squaredNorm() < (loop[best] - from).squaredNorm()) best = k;
  std::rotate(loop.begin(), loop.begin() + static_cast<std::ptrdiff_t>(best), loop.end());
  loop.push_back(loop.front());
  return loop;
}

// D's headland: the rectangle inset by `inset`, anticlockwise from its lower left corner,
// with points at most kEdgeStep apart.
std::vector<Eigen::Vector2d> edge_loop(const Domain& d, double inset) {
  const Eigen::Vector2d corners[5] = {{d.xmin + inset, d.ymin + inset},
                                      {d.xmax - inset, d.ymin + inset},
                                      {d.xmax - inset, d.ymax - inset},
                                      {d.xmin + inset, d.ymax - inset},
                                      {d.xmin + inset, d.ymin + inset}};
  std::vector<Eigen::Vector2d> loop = {corners[0]};
  for (int k = 0; k < 4; ++k) {
    const Eigen::Vector2d a = corners[k], b = corners[k + 1];
    const int steps = std::max(1, static_cast<int>(std::ceil((b - a).norm() / kEdgeStep)));
    for (int j = 1; j < steps; ++j) loop.push_back(a + (b - a) * (static_cast<double>(j) / steps));
    loop.push_back(b);
  }
  return loop;
}

// An obstacle's headland: anticlockwise on a circle just outside its inflated one, so that the
// chords between the points stay outside it.
std::vector<Eigen::Vector2d> disc_loop(const Disc& c) {
  const double r = c.radius / std::cos(0.5 * kArcStep);
  const int steps = static_cast<int>(std::lround(2.0 * kPi / kArcStep));
  std::vector<Eigen::Vector2d> loop;
  for (int k = 0; k <= steps; ++k) {
    const double a = 2.0 * kPi * (k % steps) / steps;
    loop.push_back(c.centre + r * Eigen::Vector2d(std::cos(a), std::sin(a)));
  }
  return loop;
}

// A pass of points: the first is its start (sweep = false); consecutive points that coincide
// are one.
std::vector<PathPoint> as_pass(const std::vector<Eigen::Vector2d>& pts) {
  std::vector<PathPoint> pass;
  for (const Eigen::Vector2d& q : pts)
    if (pass.empty() || (q - pass.back().p).norm() > 1e-6) pass.push_back({q, !pass.empty()});
  return pass;
}

}  // namespace

double lateral_exposure(const SensingParams& sp, double y, int samples) {
  // Every footprint lies within R of the robot; S is continuous and vanishes at its edge, so
  // the midpoint rule over [-R, R] needs no knowledge of the footprint's shape.
  if (samples < 1) return 0.0;
  const double h = 2.0 * sp.R / samples;
  const Pose robot;
  double sum = 0.0;
  for (int k = 0; k < samples; ++k)
    sum += sensing(sp, robot, Eigen::Vector2d(-sp.R + (k + 0.5) * h, y));
  return sum * h;
}

double sweep_speed(const SensingParams& sp, double half_width, double c_star, double margin,
                   double cruise_speed, int offsets) {
  double least = std::numeric_limits<double>::infinity();
  for (int j = 0; j <= offsets; ++j)
    least = std::min(least, lateral_exposure(sp, half_width * j / std::max(offsets, 1)));
  return std::min(cruise_speed, least / (margin * c_star));
}

SweepDesign sweep_design(const SensingParams& sp, double c_star, double margin, double cruise_speed,
                         int offsets) {
  SweepDesign best;
  double least = lateral_exposure(sp, 0.0);
  for (int j = 1; j <= offsets; ++j) {
    const double y = sp.R * j / offsets;
    least = std::min(least, lateral_exposure(sp, y));
    const double v = std::min(cruise_speed, least / (margin * c_star));
    if (2.0 * y * v > best.lane_spacing * best.sweep_speed) best = {2.0 * y, v};
  }
  return best;
}

LawnmowerPlan plan_lawnmower(const LawnmowerParams& p) {
  LawnmowerPlan plan;
  const Domain& d = p.domain;
  const double clear = edge_clearance(p);
  if (!(d.width() > 2.0 * clear && d.height() > 2.0 * clear))
    throw std::invalid_argument("lawnmower: the domain (" + std::to_string(d.width()) + " x " +
                                std::to_string(d.height()) +
                                " m) leaves no room for a pass beside the body's clearance (" +
                                std::to_string(clear) + " m from each edge)");
  plan.design = sweep_design(p.sensing, p.c_star, p.margin, p.cruise_speed);
  if (!(plan.design.sweep_speed > 0.0))
    throw std::invalid_argument("lawnmower: the sensing cone gives no sweep speed");
  const double w = plan.design.lane_spacing;
  // Lanes along D's longer side: fewer turns. In the sweep frame they run along y.
  plan.lanes_along_x = d.width() >= d.height();
  const bool swap = plan.lanes_along_x;
  for (const Obstacle& o : p.obstacles)
    plan.discs.push_back({o.centre, o.radius + p.obstacle_clearance});
  const Allowed allowed{inset(d, clear), &plan.discs};

  Eigen::Vector2d at(d.xmin + clear, d.ymin + clear);
  auto add = [&](const std::vector<Eigen::Vector2d>& pts) {
    if (pts.size() < 2 || polyline_length(pts) < kShortestPass) return;
    plan.passes.push_back(as_pass(pts));
    at = pts.back();
  };
  // Nearly half a spacing in, the headland sees D's edge (with room for the robot's wander off
  // its line: exactly half a spacing in left specks of the edge's row) and the cells beside the
  // lanes' starts.
  const double inset =
      std::min(std::max(clear, kHeadlandInset * w), 0.5 * std::min(d.width(), d.height()));
  for (const auto& run : clip_loop(edge_loop(d, inset), allowed)) add(run);

  std::vector<Disc> local;
  for (const Disc& c : plan.discs) local.push_back({swap_if(swap, c.centre), c.radius});
  // The headland's band along the two edges parallel to the lanes is swept already: the cells
  // start beyond it, so that no lane runs beside the headland (twice the work, and two robots
  // meeting head-on there).
  Domain ld = swap_if(swap, d);
  const double band = inset + 0.5 * w;
  if (ld.width() > 2.0 * band + w) {
    ld.xmin += band;
    ld.xmax -= band;
  }
  const Decomposition dec = decompose(ld, local);
  std::vector<bool> rounded(plan.discs.size(), false);
  for (const std::size_t c : depth_first_order(dec)) {
    const Cell& cell = dec.cells[c];
    for (const CellPiece& piece : cell.pieces) {
      for (const CellBound* b : {&piece.floor, &piece.ceiling}) {
        if (b->disc < 0 || rounded[static_cast<std::size_t>(b->disc)]) continue;
        rounded[static_cast<std::size_t>(b->disc)] = true;
        const Disc& disc = plan.discs[static_cast<std::size_t>(b->disc)];
        for (const auto& run : clip_loop(rotate_to(disc_loop(disc), at), allowed)) add(run);
      }
    }
    std::vector<Lane> lanes = cell_lanes(cell, local, ld, w, clear);
    if (lanes.empty()) continue;
    auto end = [&](const Lane& l, bool top) {
      return swap_if(swap, Eigen::Vector2d(l.x, top ? l.y1 : l.y0));
    };
    auto nearest_end = [&](const Lane& l) {
      return std::min((end(l, false) - at).norm(), (end(l, true) - at).norm());
    };
    // From the side of the cell and the end of its first lane nearer to the previous pass.
    if (nearest_end(lanes.back()) < nearest_end(lanes.front()))
      std::reverse(lanes.begin(), lanes.end());
    bool up = (end(lanes.front(), false) - at).norm() <= (end(lanes.front(), true) - at).norm();
    for (const Lane& l : lanes) {
      add({end(l, !up), end(l, up)});
      up = !up;
    }
  }
  return plan;
}

std::vector<std::vector<PathPoint>> split_passes(const std::vector<std::vector<PathPoint>>& passes,
                                                 std::size_t robots) {
  const std::size_t k = std::max<std::size_t>(robots, 1);
  double total = 0.0;
  for (const auto& pass : passes)
    for (std::size_t j = 1; j < pass.size(); ++j) total += (pass[j].p - pass[j - 1].p).norm();
  const double quota = total / static_cast<double>(k);
  std::vector<std::vector<PathPoint>> shares(k);
  std::size_t r = 0;
  double left = quota;  // of share r's quota
  auto push = [&](const PathPoint& q) {
    std::vector<PathPoint>& s = shares[r];
    if (q.sweep && !s.empty() && (q.p - s.back().p).norm() <= 1e-9) return;
    if (!q.sweep && !s.empty() && !s.back().sweep) s.pop_back();  // a start with no sweep
    s.push_back(q);
  };
  for (const auto& pass : passes) {
    if (pass.empty()) continue;
    Eigen::Vector2d from = pass.front().p;
    push({from, false});
    for (std::size_t j = 1; j < pass.size(); ++j) {
      const Eigen::Vector2d to = pass[j].p;
      double len = (to - from).norm();
      while (r + 1 < k && len > left) {
        const Eigen::Vector2d cut = from + (to - from) * (left / len);
        push({cut, true});
        ++r;
        left = quota;
        push({cut, false});
        len = (to - cut).norm();
        from = cut;
      }
      push({to, true});
      left -= len;
      from = to;
    }
  }
  for (auto& s : shares)
    if (!s.empty() && !s.back().sweep) s.pop_back();
  return shares;
}

namespace {

SupervisorParams completion_params(const LawnmowerParams& p) {
  SupervisorParams s = p.completion;
  s.enabled = false;  // the controller says when a robot is free
  return s;
}

// Where the grid cell of p lies in the map.
bool covered_at(const CoverageMap& m, const Eigen::Vector2d& p) {
  const Grid& g = m.grid();
  const int ix = std::clamp(static_cast<int>(std::floor((p.x() - g.xmin) / g.h)), 0, g.nx - 1);
  const int iy = std::clamp(static_cast<int>(std::floor((p.y() - g.ymin) / g.h)), 0, g.ny - 1);
  return m.at(ix, iy) >= m.c_star();
}

// The least (longest transit, total transit) over the assignments of shares to robots:
// share[i] is robot i's. Every permutation up to kExhaustive robots, greedily beyond.
constexpr std::size_t kExhaustive = 8;
std::vector<std::size_t> assign_shares(const std::vector<Pose>& poses,
                                       const std::vector<std::vector<PathPoint>>& shares) {
  const std::size_t n = poses.size();
  auto cost = [&](std::size_t i, std::size_t j) {
    return shares[j].empty() ? 0.0 : (shares[j].front().p - poses[i].position()).norm();
  };
  std::vector<std::size_t> share(n);
  std::iota(share.begin(), share.end(), std::size_t{0});
  if (n > kExhaustive) {
    std::vector<bool> taken(n, false);
    for (std::size_t j = 0; j < n; ++j) {
      std::size_t best = n;
      for (std::size_t i = 0; i < n; ++i)
        if (!taken[i] && (best == n || cost(i, j) < cost(best, j))) best = i;
      taken[best] = true;
      share[best] = j;
    }
    return share;
  }
  std::vector<std::size_t> best = share;
  double best_max = std::numeric_limits<double>::infinity(), best_sum = best_max;
  do {
    double mx = 0.0, sum = 0.0;
    for (std::size_t i = 0; i < n; ++i) {
      mx = std::max(mx, cost(i, share[i]));
      sum += cost(i, share[i]);
    }
    if (mx < best_max - kSlack || (mx <= best_max + kSlack && sum < best_sum - kSlack)) {
      best_max = mx;
      best_sum = sum;
      best = share;
    }
  } while (std::next_permutation(share.begin(), share.end()));
  return best;
}

}  // namespace

LawnmowerController::LawnmowerController(const LawnmowerParams& p, std::size_t robots)
    : p_(p),
      plan_(plan_lawnmower(p)),
      shares_(split_passes(plan_.passes, robots)),
      paths_(robots),
      next_(robots, 0),
      rear_turns_(robots),
      completion_(completion_params(p), robots, p.seed),
      look_from_(robots, -1.0),
      on_leg_(robots, false),
      last_send_(robots, -std::numeric_limits<double>::infinity()) {
  // Long enough for twice one pass's dose at the cell it looks at from the stand-off.
  const double range = p.completion.standoff > 0.0 ? p.completion.standoff : 0.5 * p.sensing.R;
  const double s =
      sensing(p.sensing, Pose{}, Eigen::Vector2d(std::min(range, 0.5 * p.sensing.R), 0.0));
  look_limit_ = s > 0.0 ? 2.0 * p.margin * p.c_star / s : p.completion.window;
}

void LawnmowerController::begin_step(const TeamView& team) {
  const std::vector<Pose>& poses = *team.poses;
  if (!planned_) {
    if (poses.size() != paths_.size())
      throw std::invalid_argument("lawnmower: " + std::to_string(poses.size()) +
                                  " poses for a controller of " + std::to_string(paths_.size()) +
                                  " robots");
    const std::vector<std::size_t> share = assign_shares(poses, shares_);
    for (std::size_t i = 0; i < poses.size(); ++i) paths_[i] = shares_[share[i]];
    planned_ = true;
  }
  // Without a map (core's tests drive the plan alone) there is nothing to complete.
  if (team.global == nullptr) return;
  completion_.update(team.t, *team.global, poses, *team.obstacles, *team.touches,
                     *team.progressing);
  const std::vector<std::size_t> free = free_robots(team);
  if (free.empty()) return;
  completion_.send(team.t, *team.global, poses, *team.obstacles, free);
  for (const std::size_t i : free) {
    last_send_[i] = team.t;
    on_leg_[i] = completion_.mode(i) == AgentMode::to_waypoint;
  }
}

bool LawnmowerController::idle(std::size_t i) const {
  return i < paths_.size() && next_[i] >= paths_[i].size() &&
         completion_.mode(i) != AgentMode::to_waypoint && look_from_[i] < 0.0;
}

std::vector<std::size_t> LawnmowerController::free_robots(const TeamView& team) {
  const std::vector<Pose>& poses = *team.poses;
  // A robot that found nothing to go to asks again after this long, s.
  const double retry = 0.1 * p_.completion.window;
  std::vector<std::size_t> free;
  for (std::size_t i = 0; i < poses.size(); ++i) {
    if (next_[i] < paths_[i].size()) continue;
    if (completion_.mode(i) == AgentMode::to_waypoint) {
      on_leg_[i] = true;
      look_from_[i] = -1.0;
      continue;
    }
    const std::optional<Eigen::Vector2d> target = completion_.target(i);
    if (on_leg_[i]) {
      // The leg is over: arrived, or given up. From within the cone's reach it looks.
      on_leg_[i] = false;
      if (target && (*target - poses[i].position()).norm() <= p_.sensing.R) {
        look_from_[i] = team.t;
        continue;
      }
    }
    if (look_from_[i] >= 0.0) {
      const bool seen = covered_at(*team.global, *target) && !(*team.progressing)[i];
      if (!seen && team.t - look_from_[i] < look_limit_) continue;
      look_from_[i] = -1.0;
    } else if (team.t - last_send_[i] < retry) {
      continue;
    }
    free.push_back(i);
  }
  return free;
}

Command LawnmowerController::track(std::size_t i, const Pose& q, Eigen::Vector2d& target) {
  const std::vector<PathPoint>& path = paths_[i];
  std::size_t& k = next_[i];
  const Eigen::Vector2d at = q.position();
  while (k < path.size()) {
    const PathPoint& pt = path[k];
    const double dist = (pt.p - at).norm();
    if (!pt.sweep) {
      if (dist <= p_.arrive_tolerance) {
        ++k;
        continue;
      }
      target = pt.p;
      const Eigen::Vector2d aim =
          round_obstacles(at, pt.p, plan_.discs, inset(p_.domain, p_.body_radius));
      return go_to(q, aim, p_.cruise_speed, p_.heading_gain);
    }
    // A sweep point: a lane's end or a corner must be reached; a point on a detour arc is passed
    // once the robot's projection onto the segment to it has gone past it.
    const Eigen::Vector2d a = path[k - 1].p;
    const Eigen::Vector2d seg = pt.p - a;
    const double t = (at - a).dot(seg) / std::max(seg.squaredNorm(), kSlack);
    if (dist <= p_.arrive_tolerance || (!must_reach(path, k) && t >= 1.0)) {
      ++k;
      continue;
    }
    // The carrot: from the projection, at least a second of travel ahead along the path but not
    // past a point to reach, so that go_to's slow-down on arrival binds only there.
    const double speed = plan_.design.sweep_speed;
    double ahead = std::max(p_.lookahead, speed * 1.0);
    Eigen::Vector2d from = a + std::clamp(t, 0.0, 1.0) * seg;
    Eigen::Vector2d carrot = pt.p;
    for (std::size_t j = k; j < path.size() && path[j].sweep; ++j) {
      const double len = (path[j].p - from).norm();
      carrot = path[j].p;
      if (len >= ahead) {
        carrot = from + (ahead / len) * (path[j].p - from);
        break;
      }
      if (must_reach(path, j)) break;
      ahead -= len;
      from = path[j].p;
    }
    target = pt.p;
    return go_to(q, carrot, speed, p_.heading_gain);
  }
  return {};
}

ControlOutput LawnmowerController::command(const RobotView& v) {
  const std::size_t i = v.id;
  if (!planned_)
    throw std::logic_error("lawnmower: command for robot " + std::to_string(i) +
                           " before the first begin_step");
  const Pose& q = v.pose;
  ControlOutput out;
  Eigen::Vector2d target;
  Command nominal = track(i, q, target);
  bool transit = false;
  if (next_[i] < paths_[i].size()) {
    out.waypoint = target;
    transit = !paths_[i][next_[i]].sweep;
    out.mode = transit ? AgentMode::to_waypoint : AgentMode::coverage;
  } else if (completion_.mode(i) == AgentMode::to_waypoint) {
    nominal = go_to(q,
                    round_obstacles(q.position(), *completion_.waypoint(i), plan_.discs,
                                    inset(p_.domain, p_.body_radius)),
                    p_.cruise_speed, p_.heading_gain);
    out.waypoint = completion_.waypoint(i);
    out.mode = AgentMode::to_waypoint;
    transit = true;
  } else if (look_from_[i] >= 0.0) {
    // It faces the uncovered point it was sent to see, in place, and holds still.
    const Eigen::Vector2d to = *completion_.target(i) - q.position();
    const double err = wrap_angle(std::atan2(to.y(), to.x()) - q.theta);
    nominal = {0.0, std::clamp(p_.heading_gain * err, -p_.turn_rate, p_.turn_rate)};
    out.waypoint = completion_.target(i);
    out.mode = AgentMode::turning;
    transit = true;
  } else {
    // Nothing left to go to: it stays where it is, backing away only from busy robots.
    nominal = {};
    out.label = "done";
  }

  // Obstacles are the plan's business (its passes keep obstacle_clearance); only robots met in
  // the cone call for the switching strategy, and only those of lower id (fixed priorities, as
  // in prioritised multi-robot planning): two robots whose passes cross and who both gave way
  // backed off and came back for good; the one of lower id keeps to its plan. No busy robot
  // gives way to an idle one, which gives way to every busy one: a busy robot held off by an
  // idle one on its lane, with a wall behind it, turned in place for the rest of the run.
  const bool is_idle = idle(i);
  robots_in_view_.clear();
  for (const Neighbour& n : *v.neighbours) {
    if (n.is_obstacle || n.id < 0 || idle(static_cast<std::size_t>(n.id))) continue;
    if (is_idle || n.id < static_cast<int>(i)) robots_in_view_.push_back(n);
  }
  // Under the barrier the give-way keeps the paper controller's guards against chatter: one
  // that backs away goes on until the robot it gives way to is avoidance.hysteresis beyond
  // R_d, and one whose backing was refused (something behind it) keeps to its plan under the
  // barrier for avoidance.wedge_hold. Without them, 2 of 30 safe runs of the paper scene and
  // 1 of 30 of the crowded one chattered for 15 to 24 s: backing refused, the plan, backing.
  const bool wedged = p_.safe_mode && rear_turns_.wedged(i, v.t);
  StrategyResult sr;
  if (p_.safe_mode && (transit || wedged)) {
    sr.cmd = nominal;
  } else {
    const AvoidanceParams ap = p_.safe_mode ? rear_turns_.held(i, p_.avoidance) : p_.avoidance;
    sr = switching_strategy(ap, q, nominal, robots_in_view_, *v.rear, p_.turn_rate,
                            rear_turns_.committed(i));
  }
  sr = rear_turns_.settle(i, sr, nominal, p_.safe_mode, v.t, p_.avoidance.wedge_hold,
                          out.rear_refused);
  out.strategy = sr.which;
  out.cmd = sr.cmd;
  out.law = nominal;
  out.obstacle_bound = sr.obstacle_bound;
  return out;
}

}  // namespace covsim
