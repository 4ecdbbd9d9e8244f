#include "covsim/core/sensing.hpp"

#include <algorithm>
#include <cmath>

namespace covsim {

namespace {

// Body-frame constraints of the sector; all positive strictly inside (spec eqs 2-3).
struct Constraints {
  double c1, c2, c3, phi, rho2, dx, dy;
};

Constraints constraints(const SensingParams& sp, const Pose& q, const Eigen::Vector2d& p) {
  Constraints c{};
  c.dx = p.x() - q.x;
  c.dy = p.y() - q.y;
  c.rho2 = c.dx * c.dx + c.dy * c.dy;
  c.phi = wrap_angle(std::atan2(c.dy, c.dx) - q.theta);
  c.c1 = sp.R * sp.R - c.rho2;
  c.c2 = sp.alpha - c.phi;
  c.c3 = sp.alpha + c.phi;
  return c;
}

bool inside(const Constraints& c) { return c.rho2 > 0.0 && c.c1 > 0.0 && c.c2 > 0.0 && c.c3 > 0.0; }

// The disk's bump at offset d = p - q: w = 1 - |d|^2 / rho0^2, positive strictly inside.
struct Bump {
  double w, dx, dy;
};

Bump bump(const SensingParams& sp, const Pose& q, const Eigen::Vector2d& p) {
  const double r0 = disk_radius(sp);
  const double dx = p.x() - q.x, dy = p.y() - q.y;
  return {1.0 - (dx * dx + dy * dy) / (r0 * r0), dx, dy};
}

}  // namespace

double disk_radius(const SensingParams& sp) { return sp.R * std::sqrt(sp.alpha / kPi); }

double cone_sensing_integral(const SensingParams& sp) {
  constexpr int kPoints = 1024;
  const double R2 = sp.R * sp.R;
  const double dphi = sp.alpha / kPoints;
  double tail = 0.0;
  for (int j = 0; j < kPoints; ++j) {
    const double phi = (j + 0.5) * dphi;
    const double g = (sp.alpha * sp.alpha - phi * phi) / (2.0 * sp.alpha);
    tail += g * g * std::log1p(R2 / g);
  }
  return R2 * sp.alpha * sp.alpha / 3.0 - tail * dphi;
}

double disk_peak(const SensingParams& sp) {
  // Every footprint pass asks for it; the quadrature is a thousand logs, so the last answer is
  // kept (per thread: passes run concurrently).
  thread_local double R = -1.0, alpha = -1.0, peak = 0.0;
  if (sp.R != R || sp.alpha != alpha) {
    R = sp.R;
    alpha = sp.alpha;
    const double r0 = disk_radius(sp);
    peak = 3.0 * cone_sensing_integral(sp) / (kPi * r0 * r0);
  }
  return peak;
}

bool in_sector(const SensingParams& sp, const Pose& q, const Eigen::Vector2d& p) {
  if (sp.shape == FootprintShape::disk) return bump(sp, q, p).w > 0.0;
  return inside(constraints(sp, q, p));
}

double sensing(const SensingParams& sp, const Pose& q, const Eigen::Vector2d& p) {
  if (sp.shape == FootprintShape::disk) {
    const double w = bump(sp, q, p).w;
    return w > 0.0 ? disk_peak(sp) * w * w : 0.0;
  }
  const Constraints c = constraints(sp, q, p);
  if (!inside(c)) return 0.0;
  return 1.0 / (1.0 / c.c1 + 1.0 / c.c2 + 1.0 / c.c3);
}

SensingValue sensing_with_gradient(const SensingParams& sp, const Pose& q,
                                   const Eigen::Vector2d& p) {
  SensingValue v;
  if (sp.shape == FootprintShape::disk) {
    const Bump b = bump(sp, q, p);
    if (!(b.w > 0.0)) return v;
    const double M = disk_peak(sp), r0 = disk_radius(sp);
    v.S = M * b.w * b.w;
    // Moving the agent towards p raises S there.
    const double k = 4.0 * M * b.w / (r0 * r0);
    v.dS_dq = Eigen::Vector3d(k * b.dx, k * b.dy, 0.0);
    return v;
  }
  const Constraints c = constraints(sp, q, p);
  if (!inside(c)) return v;
  v.S = 1.0 / (1.0 / c.c1 + 1.0 / c.c2 + 1.0 / c.c3);
  const double s2 = v.S * v.S;
  const double k1 = 1.0 / (c.c1 * c.c1);
  const double kphi = 1.0 / (c.c3 * c.c3) - 1.0 / (c.c2 * c.c2);
  const Eigen::Vector3d dC1(2.0 * c.dx, 2.0 * c.dy, 0.0);
  const Eigen::Vector3d dphi(c.dy / c.rho2, -c.dx / c.rho2, -1.0);
  v.dS_dq = s2 * (k1 * dC1 + kphi * dphi);
  return v;
}

double sensing_supremum(const SensingParams& sp) {
  if (sp.shape == FootprintShape::disk) return disk_peak(sp);
  return 1.0 / (1.0 / (sp.R * sp.R) + 2.0 / sp.alpha);
}

Bounds sector_bounds(const SensingParams& sp, const Pose& q) {
  if (sp.shape == FootprintShape::disk) {
    const double r0 = disk_radius(sp);
    return {q.x - r0, q.x + r0, q.y - r0, q.y + r0};
  }
  Bounds b{q.x, q.x, q.y, q.y};
  auto add = [&b](double x, double y) {
    b.xmin = std::min(b.xmin, x);
    b.xmax = std::max(b.xmax, x);
    b.ymin = std::min(b.ymin, y);
    b.ymax = std::max(b.ymax, y);
  };
  for (double side : {-1.0, 1.0}) {
    const double a = q.theta + side * sp.alpha;
    add(q.x + sp.R * std::cos(a), q.y + sp.R * std::sin(a));
  }
  // The arc reaches an axis extreme when that direction lies within the cone.
  constexpr double kHalfPi = 1.57079632679489661923;
  for (int k = 0; k < 4; ++k) {
    const double a = k * kHalfPi;
    if (std::abs(wrap_angle(a - q.theta)) <= sp.alpha)
      add(q.x + sp.R * std::cos(a), q.y + sp.R * std::sin(a));
  }
  return b;
}

SectorScan sector_scan(const SensingParams& sp, const Pose& q) {
  if (sp.shape == FootprintShape::disk)
    return {q.x, q.y, disk_radius(sp), 0.0, 0.0, 0.0, 0.0, true};
  return {q.x,
          q.y,
          sp.R,
          std::cos(q.theta - sp.alpha),
          std::sin(q.theta - sp.alpha),
          std::cos(q.theta + sp.alpha),
          std::sin(q.theta + sp.alpha),
          false};
}

bool sector_row_span(const SectorScan& s, double y, double& x0, double& x1) {
  const double dy = y - s.y;
  if (std::abs(dy) > s.R) return false;
  const double half = std::sqrt(s.R * s.R - dy * dy);
  if (s.disk) {
    x0 = s.x - half;
    x1 = s.x + half;
    return true;
  }
  double lo = -half;
  double hi = half;
  // The wedge |phi| <= alpha < pi/2 is the intersection of two half-planes through the apex:
  // left of the right edge and right of the left edge. Each is a half-line in dx for fixed dy.
  const double a[2] = {-s.er_y, s.el_y};
  const double b[2] = {s.er_x * dy, -s.el_x * dy};
  for (int k = 0; k < 2; ++k) {
    if (a[k] > 0.0) {
      lo = std::max(lo, -b[k] / a[k]);
    } else if (a[k] < 0.0) {
      hi = std::min(hi, -b[k] / a[k]);
    } else if (b[k] < 0.0) {
      return false;
    }
  }
  if (lo > hi) return false;
  x0 = s.x + lo;
  x1 = s.x + hi;
  return true;
}

bool sector_row_span(const SensingParams& sp, const Pose& q, double y, double& x0, double& x1) {
  return sector_row_span(sector_scan(sp, q), y, x0, x1);
}

}  // namespace covsim
