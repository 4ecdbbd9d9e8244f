#include "core/safety.hpp"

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
  for (std::size_t a = 0; a < cs.size(); ++a) {
    for (std::size_t b = a + 1; b < cs.size(); ++b) {
      const double det = cs[a].gu * cs[b].gs - cs[a].gs * cs[b].gu;
      if (std::abs(det) < 1e-14) continue;
      const double u = (cs[a].b * cs[b].gs - cs[a].gs * cs[b].b) / det;
      const double s = (cs[a].gu * cs[b].b - cs[a].b * cs[b].gu) / det;
      consider(u, s);
    }
  }
  return best;
}

void add_box(std::vector<HalfPlane>& cs, double gu, double gs, double lo, double hi) {
  cs.push_back({gu, gs, lo});
  cs.push_back({-gu, -gs, -hi});
}

}  // namespace

Command turned_right(const Command& nominal, double lookahead, double angle) {
  const double s = lookahead * nominal.omega;
  const double c = std::cos(angle), n = std::sin(angle);
  return {c * nominal.u + n * s, (-n * nominal.u + c * s) / lookahead};
}

bool update_deadlock(const SafetyParams& sp, DeadlockState& d, const SafetyResult& r,
                     const Command& wanted, double t, double dt) {
  const double l = sp.lookahead;
  const bool held = r.binding && std::hypot(r.cmd.u, l * r.cmd.omega) < sp.deadlock_speed &&
                    std::hypot(wanted.u, l * wanted.omega) > 2.0 * sp.deadlock_speed;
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

SafetyResult safety_filter(const SafetyParams& sp, const RobotProfile& profile,
                           const SafetyInput& in, const std::vector<Neighbour>& neighbours) {
  const double l = sp.lookahead;
  const Eigen::Vector2d e(std::cos(in.q.theta), std::sin(in.q.theta));
  const Eigen::Vector2d n(-e.y(), e.x());
  const Eigen::Vector2d p = in.q.position() + l * e;

  // The limits: the scene's, the wheels' (|u +- omega L / 2| <= v_wheel over the effective
  // track L), the profile's velocity limits and the change the motors can make in one step.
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

  std::vector<HalfPlane> cs = limits;
  // Robot pairs act through the look-ahead points, so that two robots steer round each
  // other. Obstacles and the arena act on the axle: they do not move, a leg's detour steers
  // round them, and a barrier on the look-ahead point would forbid turning in place beside
  // them (the point swings towards the obstacle), pinning a robot that must turn away.
  const Eigen::Vector2d x = in.q.position();
  for (const Neighbour& nb : neighbours) {
    if (nb.is_obstacle) {
      const double rs = sp.r + sp.margin + nb.radius;
      const Eigen::Vector2d delta = x - nb.position;
      const double h = delta.squaredNorm() - rs * rs;
      cs.push_back({2.0 * delta.dot(e), 0.0, -sp.gamma * h, HalfPlane::Kind::obstacle});
      continue;
    }
    const Eigen::Vector2d other =
        nb.position + l * Eigen::Vector2d(std::cos(nb.heading), std::sin(nb.heading));
    const double rs = sp.r + sp.margin + 2.0 * l;
    const Eigen::Vector2d delta = p - other;
    const double h = delta.squaredNorm() - rs * rs;
    cs.push_back(
        {2.0 * delta.dot(e), 2.0 * delta.dot(n), -sp.gamma * 0.5 * h, HalfPlane::Kind::robot});
  }
  if (in.arena) {
    const Domain& d = *in.arena;
    const double keep = in.body_radius + sp.margin;
    // h = distance of the axle inside the edge minus `keep` (the margin keeps the body off a
    // wall on D's edge); dh/dt = +-u cos(th) or +-u sin(th).
    const double hs[4] = {x.x() - d.xmin - keep, d.xmax - x.x() - keep, x.y() - d.ymin - keep,
                          d.ymax - x.y() - keep};
    const double sx[4] = {1, -1, 0, 0};
    const double sy[4] = {0, 0, 1, -1};
    for (int k = 0; k < 4; ++k) {
      cs.push_back({sx[k] * e.x() + sy[k] * e.y(), 0.0, -sp.gamma * hs[k], HalfPlane::Kind::arena});
    }
  }

  const Command wish = in.escape ? turned_right(in.nominal, l, in.escape_angle) : in.nominal;
  SafetyResult out;
  std::optional<std::pair<double, double>> y = nearest_feasible(cs, wish.u, l * wish.omega);
  if (!y) {
    // No command meets every barrier within the limits (a pair already inside its barrier,
    // squeezed from both sides, or closing faster than the motors can brake). Degrade: relax
    // every barrier by the least common slack that makes them feasible together (bisection),
    // which is the command that restores separation as fast as the limits allow; say which
    // kinds could not be met.
    out.feasible = false;
    const std::optional<std::pair<double, double>> rest = nearest_feasible(limits, 0.0, 0.0);
    const std::pair<double, double> y0 = rest ? *rest : std::make_pair(in.previous.u, 0.0);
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
      return nearest_feasible(relaxed, wish.u, l * wish.omega);
    };
    y = relax(hi);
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
    if (!y) y = y0;
  }
  out.cmd = {y->first, y->second / l};
  for (std::size_t k = limits.size(); k < cs.size(); ++k) {
    const HalfPlane& c = cs[k];
    const double scale = std::abs(c.gu) + std::abs(c.gs) + std::abs(c.b) + 1.0;
    const bool active = !out.feasible || c.gu * y->first + c.gs * y->second <= c.b + 1e-9 * scale;
    out.binding |= active;
  }
  out.modified = out.cmd.u != in.nominal.u || out.cmd.omega != in.nominal.omega;
  return out;
}

}  // namespace covsim
