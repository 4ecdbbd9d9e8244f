#include "covsim/core/safety.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace covsim {

namespace {

// g . y >= b in y = (u, l omega), the point velocity's components along and across the
// heading: the QP's metric is then the plain Euclidean one.
struct HalfPlane {
  double gu, gs, b;
  enum class Kind { limit, robot, obstacle, arena } kind = Kind::limit;
};

bool meets(const HalfPlane& c, double u, double s) {
  const double scale = std::abs(c.gu) + std::abs(c.gs) + std::abs(c.b) + 1.0;
  return c.gu * u + c.gs * s >= c.b - 1e-12 * scale;
}

bool meets_all(const std::vector<HalfPlane>& cs, double u, double s) {
  for (const HalfPlane& c : cs) {
    if (!meets(c, u, s)) return false;
  }
  return true;
}

// The corners of the polygon {G y >= b}: where any two of its lines meet within all.
std::vector<std::pair<double, double>> corners(const std::vector<HalfPlane>& cs) {
  std::vector<std::pair<double, double>> out;
  for (std::size_t a = 0; a < cs.size(); ++a) {
    for (std::size_t b = a + 1; b < cs.size(); ++b) {
      const double det = cs[a].gu * cs[b].gs - cs[a].gs * cs[b].gu;
      if (std::abs(det) < 1e-14) continue;
      const double u = (cs[a].b * cs[b].gs - cs[a].gs * cs[b].b) / det;
      const double s = (cs[a].gu * cs[b].b - cs[a].b * cs[b].gu) / det;
      if (std::isfinite(u) && std::isfinite(s) && meets_all(cs, u, s)) out.emplace_back(u, s);
    }
  }
  return out;
}

// The point of {G y >= b} nearest to t: the optimum of a convex QP lies at t, on one edge
// (the projection of t) or at a vertex, so the feasible candidate nearest to t is it.
std::optional<std::pair<double, double>> nearest_feasible(const std::vector<HalfPlane>& cs,
                                                          double tu, double ts) {
  std::optional<std::pair<double, double>> best;
  double best_d = std::numeric_limits<double>::infinity();
  auto consider = [&](double u, double s) {
    if (!std::isfinite(u) || !std::isfinite(s) || !meets_all(cs, u, s)) return;
    const double d = (u - tu) * (u - tu) + (s - ts) * (s - ts);
    if (d < best_d) {
      best_d = d;
      best = std::make_pair(u, s);
    }
  };
  consider(tu, ts);
  if (best) return best;
  for (const HalfPlane& c : cs) {
    const double nn = c.gu * c.gu + c.gs * c.gs;
    if (!(nn > 0.0)) continue;
    const double k = (c.b - c.gu * tu - c.gs * ts) / nn;
    consider(tu + k * c.gu, ts + k * c.gs);
  }
  for (const auto& [u, s] : corners(cs)) consider(u, s);
  return best;
}

// The axle closes on something in the direction `towards` at c u, c = cos of the heading
// against it: c u <= bound now and, while outside (bound > 0), for every heading of the arc
// (both ends of its closing_range hold it for every heading between). Inside, the robot
// opens the gap along its heading now: the arc's headings would ask for a u of either sign.
void add_axle_barrier(std::vector<HalfPlane>& cs, const Eigen::Vector2d& towards,
                      const HeadingArc& arc, double bound, HalfPlane::Kind kind) {
  const Eigen::Vector2d e(std::cos(arc.theta), std::sin(arc.theta));
  cs.push_back({-e.dot(towards), 0.0, -bound, kind});
  if (!(bound > 0.0) || (arc.lo == 0.0 && arc.hi == 0.0)) return;
  const auto [lo, hi] = closing_range(arc, towards);
  cs.push_back({-hi, 0.0, -bound, kind});
  cs.push_back({-lo, 0.0, -bound, kind});
}

// The look-ahead point closes on something in the direction `towards` at towards . (u e(phi)
// + l omega n(phi)): the bound now and, while outside, at the arc's ends and middle (the
// arc is short: between its samples the half-planes' normals differ by under a quarter of
// it, which the reserve of braking_budget covers).
void add_point_barrier(std::vector<HalfPlane>& cs, const Eigen::Vector2d& towards,
                       const HeadingArc& arc, double bound) {
  auto at = [&](double phi) {
    const Eigen::Vector2d e(std::cos(phi), std::sin(phi)), n(-e.y(), e.x());
    cs.push_back({-towards.dot(e), -towards.dot(n), -bound, HalfPlane::Kind::robot});
  };
  at(arc.theta);
  if (!(bound > 0.0) || (arc.lo == 0.0 && arc.hi == 0.0)) return;
  for (const double f : {arc.lo, 0.5 * (arc.lo + arc.hi), arc.hi}) at(arc.theta + f);
}

void add_box(std::vector<HalfPlane>& cs, double gu, double gs, double lo, double hi) {
  cs.push_back({gu, gs, lo});
  cs.push_back({-gu, -gs, -hi});
}

}  // namespace

double closing_speed_bound(double g, double gamma, double deceleration, double dt) {
  if (g < 0.0) return gamma * g;
  g -= kBarrierHold;
  if (g <= 0.0) return 0.0;
  const double linear = gamma * g;
  if (!std::isfinite(deceleration)) return linear;
  const double ad = deceleration * dt;
  return std::min(linear, -ad + std::sqrt(ad * ad + 2.0 * deceleration * g));
}

BrakingBudget braking_budget(const RobotProfile& p, double lookahead) {
  if (p.ideal)
    return {std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity()};
  const double axle = 0.5 * p.max_linear_deceleration;
  return {axle, std::min(axle, 0.5 * lookahead * p.max_angular_acceleration)};
}

HeadingArc heading_arc(const RobotProfile& p, double theta, double omega, double dt) {
  if (p.ideal) return {theta, 0.0, 0.0};
  const double a = p.max_angular_acceleration;
  HeadingArc arc{theta, 0.0, 0.0};
  for (const double w : {omega - a * dt, omega + a * dt}) {
    const double end = w * dt + w * std::abs(w) / (2.0 * a);
    arc.lo = std::min(arc.lo, end);
    arc.hi = std::max(arc.hi, end);
  }
  arc.lo = std::max(arc.lo, -kPi);
  arc.hi = std::min(arc.hi, kPi);
  return arc;
}

std::pair<double, double> closing_range(const HeadingArc& arc, const Eigen::Vector2d& towards) {
  const double aim = std::atan2(towards.y(), towards.x());
  const double a = wrap_angle(arc.theta + arc.lo - aim);
  const double b = a + (arc.hi - arc.lo);
  double lo = std::min(std::cos(a), std::cos(b)), hi = std::max(std::cos(a), std::cos(b));
  // The arc passes straight at it (0 mod 2 pi) or straight away (pi mod 2 pi).
  if (std::floor(b / (2.0 * kPi)) > std::floor(a / (2.0 * kPi))) hi = 1.0;
  if (std::floor((b - kPi) / (2.0 * kPi)) > std::floor((a - kPi) / (2.0 * kPi))) lo = -1.0;
  return {lo, hi};
}

Command turned_right(const Command& nominal, double lookahead, double angle) {
  const double s = lookahead * nominal.omega;
  const double c = std::cos(angle), n = std::sin(angle);
  return {c * nominal.u + n * s, (-n * nominal.u + c * s) / lookahead};
}

bool update_deadlock(const SafetyParams& sp, DeadlockState& d, const SafetyResult& r,
                     const Command& wanted, double t, double dt) {
  // Held: the axle hardly moves while the wish is to drive. A robot that only turns in place
  // is held too (the barriers never stop a turn, so a jam shows as turning on the spot).
  const bool held = r.binding && std::abs(r.cmd.u) < sp.deadlock_speed &&
                    std::abs(wanted.u) > 2.0 * sp.deadlock_speed;
  d.held_for = held && !escaping(d, t) ? d.held_for + dt : 0.0;
  if (d.held_for < sp.deadlock_time) return false;
  // Held again within a moment of the last escape's end: that escape did not free it.
  d.streak =
      d.escape_until >= 0.0 && t - d.escape_until < sp.deadlock_time + 0.5 ? d.streak + 1 : 0;
  d.escape_until = t + dt + sp.escape_time;
  d.held_for = 0.0;
  return true;
}

double escape_angle(const SafetyParams& sp, const DeadlockState& d) {
  return sp.escape_angle * static_cast<double>(1 + d.streak % 3);
}

namespace {

// The limits: the scene's, the wheels' (|u +- omega L / 2| <= v_wheel over the effective
// track L), the profile's velocity limits and the change the motors can make in one step;
// l is the look-ahead that scales omega into y.
std::vector<HalfPlane> limit_planes(const RobotProfile& profile, const SafetyInput& in, double l) {
  std::vector<HalfPlane> limits;
  if (in.u_max) add_box(limits, 1, 0, -*in.u_max, *in.u_max);
  if (in.omega_max) add_box(limits, 0, 1, -l * *in.omega_max, l * *in.omega_max);
  if (!profile.ideal) {
    const double v = profile.wheel_radius * profile.max_wheel_speed;
    const double k = 0.5 * effective_track(profile) / l;
    add_box(limits, 1, k, -v, v);
    add_box(limits, 1, -k, -v, v);
    add_box(limits, 1, 0, -profile.max_linear_velocity, profile.max_linear_velocity);
    add_box(limits, 0, 1, -l * profile.max_angular_velocity, l * profile.max_angular_velocity);
    // u falls by at most the braking limit while it is positive, rises by at most it while
    // negative (drive_command's rule); the acceleration limit bounds every other change.
    const double up =
        (in.previous.u < 0.0 ? profile.max_linear_deceleration : profile.max_linear_acceleration) *
        in.dt;
    const double down =
        (in.previous.u > 0.0 ? profile.max_linear_deceleration : profile.max_linear_acceleration) *
        in.dt;
    const double dw = profile.max_angular_acceleration * in.dt;
    add_box(limits, 1, 0, in.previous.u - down, in.previous.u + up);
    add_box(limits, 0, 1, l * (in.previous.omega - dw), l * (in.previous.omega + dw));
  }
  return limits;
}

// Every barrier that keeps the distances acts on the axle, whose speed along any line is u
// times the cosine of the heading against it: a turn moves nothing, so turning in place is
// always allowed, and the heading arc accounts for what the turn will do. Robot pairs
// share the closing speed: each takes half (both brake, so twice the deceleration).
// Pairs also get a steering barrier on their look-ahead points, l ahead of the axles and
// 2 l wider, which lets the filter steer two robots round each other (on the axles alone a
// pair that meets head-on or side-on can only brake, and holds itself still). It is not
// what keeps them apart: a robot that spins moves its point faster than the angular
// acceleration limit lets the filter undo, so where the steering barriers cannot be met
// with the others they are dropped for the step and the axles' barriers hold alone. The
// axles' barriers go to `cs`, the steering ones to `steer`.
void add_neighbour_barriers(std::vector<HalfPlane>& cs, std::vector<HalfPlane>& steer,
                            const SafetyParams& sp, const SafetyInput& in,
                            const std::vector<Neighbour>& neighbours, const HeadingArc& turn,
                            const BrakingBudget& budget) {
  const double l = sp.lookahead;
  const Eigen::Vector2d x = in.q.position();
  const Eigen::Vector2d p = x + l * Eigen::Vector2d(std::cos(in.q.theta), std::sin(in.q.theta));
  for (const Neighbour& nb : neighbours) {
    const Eigen::Vector2d delta = nb.position - x;
    const double dist = delta.norm();
    if (!(dist > 0.0)) continue;
    if (nb.is_obstacle) {
      const double g = dist - (sp.r + sp.margin + nb.radius);
      add_axle_barrier(cs, delta / dist, turn, closing_speed_bound(g, sp.gamma, budget.axle, in.dt),
                       HalfPlane::Kind::obstacle);
      continue;
    }
    add_axle_barrier(
        cs, delta / dist, turn,
        0.5 * closing_speed_bound(dist - (sp.r + sp.margin), sp.gamma, 2.0 * budget.axle, in.dt),
        HalfPlane::Kind::robot);
    const Eigen::Vector2d other =
        nb.position + l * Eigen::Vector2d(std::cos(nb.heading), std::sin(nb.heading));
    const Eigen::Vector2d ahead = other - p;
    const double apart = ahead.norm();
    if (!(apart > 0.0)) continue;
    add_point_barrier(steer, ahead / apart, turn,
                      0.5 * closing_speed_bound(apart - (sp.r + sp.margin + 2.0 * l), sp.gamma,
                                                2.0 * budget.point, in.dt));
  }
}

// The arena's four edges, on the axle.
void add_arena_barriers(std::vector<HalfPlane>& cs, const SafetyParams& sp, const SafetyInput& in,
                        const Domain& d, const HeadingArc& turn, const BrakingBudget& budget) {
  const Eigen::Vector2d x = in.q.position();
  const double keep = in.body_radius + sp.margin;
  // g = distance of the axle inside the edge minus `keep` (the margin keeps the body off a
  // wall on D's edge); the axle closes it at -+u cos(th) or -+u sin(th).
  const double gs[4] = {x.x() - d.xmin - keep, d.xmax - x.x() - keep, x.y() - d.ymin - keep,
                        d.ymax - x.y() - keep};
  const Eigen::Vector2d towards[4] = {{-1, 0}, {1, 0}, {0, -1}, {0, 1}};
  for (int k = 0; k < 4; ++k) {
    add_axle_barrier(cs, towards[k], turn, closing_speed_bound(gs[k], sp.gamma, budget.axle, in.dt),
                     HalfPlane::Kind::arena);
  }
}

// A barrier that asks for more than the limits can give (inside it, the gap to open; or
// a turn or a slip the arc did not foresee, on its edge) asks for what they can give: the
// drive closes the gap as slowly, or opens it as fast, as it can, and one barrier alone
// never makes the step infeasible (two that squeeze the robot still can). `cs` holds the
// limits first, then the barriers; true when one was cut.
bool cap_barriers(std::vector<HalfPlane>& cs, const std::vector<HalfPlane>& limits) {
  const std::vector<std::pair<double, double>> box = corners(limits);
  auto cap = [&](HalfPlane& c) {
    double most = -std::numeric_limits<double>::infinity();
    for (const auto& [u, s] : box) most = std::max(most, c.gu * u + c.gs * s);
    if (c.b <= most) return false;
    c.b = most;
    return true;
  };
  bool capped = false;
  for (std::size_t k = limits.size(); k < cs.size() && !box.empty(); ++k) capped |= cap(cs[k]);
  return capped;
}

// No command meets every barrier within the limits (a pair already inside its barrier,
// squeezed from both sides, or closing faster than the motors can brake). Degrade: relax
// every barrier by the least common slack that makes them feasible together (bisection),
// which is the command that restores separation as fast as the limits allow; say in `out`
// which kinds could not be met. (tu, ts) is the wished y.
std::pair<double, double> relaxed_command(const std::vector<HalfPlane>& limits,
                                          const std::vector<HalfPlane>& cs, double tu, double ts,
                                          double previous_u, SafetyResult& out) {
  out.feasible = false;
  const std::optional<std::pair<double, double>> rest = nearest_feasible(limits, 0.0, 0.0);
  const std::pair<double, double> y0 = rest ? *rest : std::make_pair(previous_u, 0.0);
  double hi = 0.0;
  for (std::size_t k = limits.size(); k < cs.size(); ++k) {
    hi = std::max(hi, cs[k].b - (cs[k].gu * y0.first + cs[k].gs * y0.second));
    const bool broken = !meets(cs[k], y0.first, y0.second);
    out.infeasible_robot |= broken && cs[k].kind == HalfPlane::Kind::robot;
    out.infeasible_obstacle |= broken && cs[k].kind == HalfPlane::Kind::obstacle;
    out.infeasible_arena |= broken && cs[k].kind == HalfPlane::Kind::arena;
  }
  std::vector<HalfPlane> relaxed = cs;
  auto relax = [&](double slack) {
    for (std::size_t k = limits.size(); k < cs.size(); ++k) relaxed[k].b = cs[k].b - slack;
    return nearest_feasible(relaxed, tu, ts);
  };
  std::optional<std::pair<double, double>> y = relax(hi);
  double lo = 0.0;
  for (int it = 0; it < 40 && rest; ++it) {
    const double mid = 0.5 * (lo + hi);
    if (auto ym = relax(mid)) {
      hi = mid;
      y = ym;
    } else {
      lo = mid;
    }
  }
  return y ? *y : y0;
}

// Whether a barrier (the entries of `cs` after its first `limits` ones) is active at y;
// every one counts as active when the step was infeasible.
bool any_binding(const std::vector<HalfPlane>& cs, std::size_t limits,
                 const std::pair<double, double>& y, bool feasible) {
  bool binding = false;
  for (std::size_t k = limits; k < cs.size(); ++k) {
    const HalfPlane& c = cs[k];
    const double scale = std::abs(c.gu) + std::abs(c.gs) + std::abs(c.b) + 1.0;
    const bool active = !feasible || c.gu * y.first + c.gs * y.second <= c.b + 1e-9 * scale;
    binding |= active;
  }
  return binding;
}

}  // namespace

SafetyResult safety_filter(const SafetyParams& sp, const RobotProfile& profile,
                           const SafetyInput& in, const std::vector<Neighbour>& neighbours) {
  const double l = sp.lookahead;
  const std::vector<HalfPlane> limits = limit_planes(profile, in, l);

  // Each barrier bounds the speed at which the robot closes a gap g (metres beyond r +
  // margin): closing(y) <= share x kappa(g), linear in y, with kappa the braking-distance
  // bound of closing_speed_bound. Riding it never takes more deceleration than the drive
  // has, so a command that met this step's bounds leaves one that meets the next step's
  // within the acceleration box: the filter stays feasible by construction where the
  // heading does not turn the robot onto the gap faster than braking_budget's reserve.
  const BrakingBudget budget = braking_budget(profile, l);
  const HeadingArc turn = heading_arc(profile, in.q.theta, in.previous.omega, in.dt);
  std::vector<HalfPlane> cs = limits;
  std::vector<HalfPlane> steer;
  add_neighbour_barriers(cs, steer, sp, in, neighbours, turn, budget);
  if (in.arena) add_arena_barriers(cs, sp, in, *in.arena, turn, budget);

  // The steering barriers are not capped: where the limits cannot meet them, they are
  // dropped.
  SafetyResult out;
  if (!profile.ideal) out.capped = cap_barriers(cs, limits);

  const Command wish = in.escape ? turned_right(in.nominal, l, in.escape_angle) : in.nominal;
  std::vector<HalfPlane> steered = cs;
  steered.insert(steered.end(), steer.begin(), steer.end());
  std::optional<std::pair<double, double>> y = nearest_feasible(steered, wish.u, l * wish.omega);
  if (y) {
    cs = std::move(steered);
  } else {
    y = nearest_feasible(cs, wish.u, l * wish.omega);
  }
  if (!y) y = relaxed_command(limits, cs, wish.u, l * wish.omega, in.previous.u, out);
  out.cmd = {y->first, y->second / l};
  out.binding = any_binding(cs, limits.size(), *y, out.feasible);
  out.modified = out.cmd.u != in.nominal.u || out.cmd.omega != in.nominal.omega;
  return out;
}

}  // namespace covsim
