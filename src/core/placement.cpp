#include "covsim/core/placement.hpp"

#include <algorithm>
#include <random>

namespace covsim {
namespace {

/// Uniform double in [0, 1) from the top 53 bits: portable, unlike uniform_real_distribution.
double unit(std::mt19937_64& rng) { return static_cast<double>(rng() >> 11) * 0x1.0p-53; }

/// Robots at least `between` apart, or the index of the first robot that found no room.
struct Attempt {
  std::vector<Pose> poses;
  int failed = -1;
};

Attempt try_placement(int count, double between, double from_surface, double margin,
                      std::uint64_t seed, const Domain& d, const std::vector<Obstacle>& obstacles) {
  const double w = d.width() - 2.0 * margin;
  const double h = d.height() - 2.0 * margin;
  std::mt19937_64 rng(seed);
  Attempt out;
  for (int k = 0; k < count; ++k) {
    bool placed = false;
    for (int attempt = 0; attempt < kPlacementAttempts && !placed; ++attempt) {
      Pose p;
      p.x = d.xmin + margin + unit(rng) * w;
      p.y = d.ymin + margin + unit(rng) * h;
      p.theta = kPi - unit(rng) * 2.0 * kPi;  // (-pi, pi]
      const Eigen::Vector2d c = p.position();
      const bool ok =
          std::none_of(out.poses.begin(), out.poses.end(),
                       [&](const Pose& q) { return (c - q.position()).norm() < between; }) &&
          std::none_of(obstacles.begin(), obstacles.end(), [&](const Obstacle& o) {
            return (c - o.centre).norm() - o.radius < from_surface;
          });
      if (ok) {
        out.poses.push_back(p);
        placed = true;
      }
    }
    if (!placed) {
      out.failed = k;
      return out;
    }
  }
  return out;
}

double closest_pair(const std::vector<Pose>& poses) {
  double closest = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < poses.size(); ++i)
    for (std::size_t j = 0; j < i; ++j)
      closest = std::min(closest, (poses[i].position() - poses[j].position()).norm());
  return closest;
}

}  // namespace

bool could_pack(int count, double between, double w, double h) {
  const double area = (w + between) * (h + between);
  return count * kPi * 0.25 * between * between <= 0.9069 * area;
}

PlacementResult place_robots(const PlacementRequest& r, const Domain& d,
                             const std::vector<Obstacle>& obstacles) {
  PlacementResult out;
  out.width = d.width() - 2.0 * r.margin;
  out.height = d.height() - 2.0 * r.margin;
  if (out.width <= 0.0 || out.height <= 0.0) {
    out.outcome = PlacementOutcome::no_room;
    return out;
  }
  if (!could_pack(r.count, r.between, out.width, out.height)) {
    out.outcome = PlacementOutcome::cannot_pack;
    return out;
  }
  // Spread first: no robot starts inside another's avoidance zone.
  const double wanted = std::max(r.between, r.spread);
  if (wanted > r.between && could_pack(r.count, wanted, out.width, out.height)) {
    Attempt apart = try_placement(r.count, wanted, r.from_surface, r.margin, r.seed, d, obstacles);
    if (apart.failed < 0) {
      out.outcome = PlacementOutcome::spread;
      out.poses = std::move(apart.poses);
      return out;
    }
  }
  Attempt close = try_placement(r.count, r.between, r.from_surface, r.margin, r.seed, d, obstacles);
  out.poses = std::move(close.poses);
  if (close.failed >= 0) {
    out.outcome = PlacementOutcome::no_spot;
    out.failed = close.failed;
    return out;
  }
  if (wanted > r.between && r.count > 1) {
    out.outcome = PlacementOutcome::close;
    out.closest = closest_pair(out.poses);
  } else {
    out.outcome = PlacementOutcome::spread;
  }
  return out;
}

}  // namespace covsim
