#include "covsim/core/visibility.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace covsim {

bool blocks(const Disc& d, const Eigen::Vector2d& e, const Eigen::Vector2d& p) {
  const Eigen::Vector2d v = p - e;
  const Eigen::Vector2d w = d.centre - e;
  const double vv = v.squaredNorm();
  const double t = vv > 0.0 ? std::clamp(w.dot(v) / vv, 0.0, 1.0) : 0.0;
  return (w - t * v).squaredNorm() < d.radius * d.radius;
}

bool visible(const Eigen::Vector2d& e, const Eigen::Vector2d& p, const std::vector<Disc>& discs) {
  return std::none_of(discs.begin(), discs.end(), [&](const Disc& d) { return blocks(d, e, p); });
}

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// The shadow's x-interval (x relative to the camera) on the line y = e.y + a: the union of the
// open disc's chord and of the part of the open cone of tangents from e that lies beyond the
// chord through the tangent points (the near cap lies inside the disc, so the union is the
// shadow, and convex: one interval).
void shadow_interval(double a, const Eigen::Vector2d& f, double r, double& lo, double& hi) {
  lo = kInf;
  hi = -kInf;
  const double L2 = f.squaredNorm(), r2 = r * r;
  if (L2 <= r2) {  // the camera is in the disc or on its circle: blocks() decides
    lo = -kInf;
    hi = kInf;
    return;
  }
  const double dyc = a - f.y();
  if (dyc * dyc < r2) {
    const double w = std::sqrt(r2 - dyc * dyc);
    lo = f.x() - w;
    hi = f.x() + w;
  }
  // The cone's edges run along T f -+ r f_perp, T the tangents' length.
  const double T = std::sqrt(L2 - r2);
  const Eigen::Vector2d fp(-f.y(), f.x());
  const Eigen::Vector2d right = T * f - r * fp, left = T * f + r * fp;
  double c0 = -kInf, c1 = kInf;
  // coef x + off > 0: a half-line, everything or nothing.
  auto half = [&](double coef, double off) {
    if (coef > 0.0) {
      c0 = std::max(c0, -off / coef);
    } else if (coef < 0.0) {
      c1 = std::min(c1, -off / coef);
    } else if (!(off > 0.0)) {
      c0 = kInf;
      c1 = -kInf;
    }
  };
  half(-right.y(), right.x() * a);  // left of the right edge: cross(right, p) > 0
  half(left.y(), -left.x() * a);    // right of the left edge: cross(p, left) > 0
  half(f.x(), f.y() * a - T * T);   // beyond the chord: f.p > T^2
  if (c0 < c1) {
    lo = std::min(lo, c0);
    hi = std::max(hi, c1);
  }
}

}  // namespace

bool shadow_on_row(const Grid& g, int iy, int lo, int hi, const Eigen::Vector2d& e, const Disc& d,
                   int& i0, int& i1) {
  if (lo > hi) return false;
  const double y = g.centre_y(iy);
  double x0 = 0.0, x1 = 0.0;
  shadow_interval(y - e.y(), d.centre - e, d.radius, x0, x1);
  if (!(x0 < x1)) return false;
  // Cells whose centres lie in (x0, x1), one more each side, clipped as doubles (x0 and x1
  // may be infinite) before the int cast.
  const double u0 = std::ceil((e.x() + x0 - g.xmin) / g.h - 0.5) - 1.0;
  const double u1 = std::floor((e.x() + x1 - g.xmin) / g.h - 0.5) + 1.0;
  if (u0 > hi || u1 < lo) return false;
  i0 = static_cast<int>(std::max(u0, static_cast<double>(lo)));
  i1 = static_cast<int>(std::min(u1, static_cast<double>(hi)));
  auto hidden = [&](int ix) { return blocks(d, e, {g.centre_x(ix), y}); };
  while (i0 <= i1 && !hidden(i0)) ++i0;
  while (i1 >= i0 && !hidden(i1)) --i1;
  if (i0 > i1) return false;
  while (i0 > lo && hidden(i0 - 1)) --i0;
  while (i1 < hi && hidden(i1 + 1)) ++i1;
  return true;
}

void Viewpoint::visible_runs(const Grid& g, int iy, int lo, int hi,
                             std::vector<std::pair<int, int>>& runs) const {
  runs.clear();
  hidden_.clear();
  for (const Disc& d : discs) {
    int i0 = 0, i1 = 0;
    if (shadow_on_row(g, iy, lo, hi, eye, d, i0, i1)) hidden_.emplace_back(i0, i1);
  }
  std::sort(hidden_.begin(), hidden_.end());
  int next = lo;
  for (const auto& [a, b] : hidden_) {
    if (a > next) runs.emplace_back(next, a - next);
    next = std::max(next, b + 1);
  }
  if (next <= hi) runs.emplace_back(next, hi - next + 1);
}

}  // namespace covsim
