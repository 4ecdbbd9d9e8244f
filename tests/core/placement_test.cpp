// Random placement: every pose keeps the margin inside D, the asked distance from the others
// and from the obstacles' surfaces; the same seed gives the same poses; a request that D
// cannot hold says why.
#include "covsim/core/placement.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

namespace covsim {
namespace {

const Domain kD{-10.0, -5.0, 10.0, 5.0};
const std::vector<Obstacle> kObstacles{{{0.0, 0.0}, 1.5, 1.0}, {{-6.0, 2.0}, 1.0, 1.0}};

PlacementRequest request(int count, double between, double spread = 0.0) {
  PlacementRequest r;
  r.count = count;
  r.between = between;
  r.spread = spread;
  r.from_surface = 0.8;
  r.margin = 0.5;
  r.seed = 42;
  return r;
}

double closest_pair(const std::vector<Pose>& poses) {
  double closest = INFINITY;
  for (std::size_t i = 0; i < poses.size(); ++i)
    for (std::size_t j = 0; j < i; ++j)
      closest = std::min(closest, (poses[i].position() - poses[j].position()).norm());
  return closest;
}

// Every pose, over many seeds: inside D by the margin, apart by `apart`, clear of the surfaces.
void expect_kept(const PlacementRequest& r, const std::vector<Pose>& poses, double apart) {
  ASSERT_EQ(poses.size(), static_cast<std::size_t>(r.count));
  for (std::size_t i = 0; i < poses.size(); ++i) {
    const Pose& p = poses[i];
    EXPECT_GE(p.x - kD.xmin, r.margin) << i;
    EXPECT_GE(kD.xmax - p.x, r.margin) << i;
    EXPECT_GE(p.y - kD.ymin, r.margin) << i;
    EXPECT_GE(kD.ymax - p.y, r.margin) << i;
    EXPECT_GT(p.theta, -kPi) << i;
    EXPECT_LE(p.theta, kPi) << i;
    for (std::size_t j = 0; j < i; ++j)
      EXPECT_GE((p.position() - poses[j].position()).norm(), apart) << i << " " << j;
    for (const Obstacle& o : kObstacles)
      EXPECT_GE((p.position() - o.centre).norm() - o.radius, r.from_surface) << i;
  }
}

TEST(Placement, EveryPoseKeepsTheMarginTheDistanceAndTheSurfaces) {
  for (std::uint64_t seed = 0; seed < 50; ++seed) {
    PlacementRequest r = request(12, 2.0);
    r.seed = seed;
    const PlacementResult p = place_robots(r, kD, kObstacles);
    ASSERT_EQ(p.outcome, PlacementOutcome::spread) << seed;
    EXPECT_DOUBLE_EQ(p.width, 19.0);
    EXPECT_DOUBLE_EQ(p.height, 9.0);
    expect_kept(r, p.poses, 2.0);
  }
}

TEST(Placement, TheSameSeedGivesTheSamePosesAndAnotherOthers) {
  const PlacementRequest r = request(8, 2.0, 3.0);
  const PlacementResult a = place_robots(r, kD, kObstacles);
  const PlacementResult b = place_robots(r, kD, kObstacles);
  ASSERT_EQ(a.poses.size(), 8u);
  ASSERT_EQ(b.poses.size(), 8u);
  for (std::size_t i = 0; i < a.poses.size(); ++i) {
    EXPECT_EQ(a.poses[i].x, b.poses[i].x) << i;
    EXPECT_EQ(a.poses[i].y, b.poses[i].y) << i;
    EXPECT_EQ(a.poses[i].theta, b.poses[i].theta) << i;
  }
  PlacementRequest other = r;
  other.seed = 43;
  EXPECT_NE(place_robots(other, kD, kObstacles).poses[0].x, a.poses[0].x);
}

// The spread distance where D holds it; else the least distance, with the closest pair said.
TEST(Placement, SpreadWhereItFitsElseCloseWithTheClosestPair) {
  const PlacementRequest wide = request(6, 1.0, 4.0);
  const PlacementResult spread = place_robots(wide, kD, kObstacles);
  ASSERT_EQ(spread.outcome, PlacementOutcome::spread);
  expect_kept(wide, spread.poses, 4.0);
  // 30 robots 4 m apart do not pack into 19 x 9 m; 1 m apart they do.
  const PlacementRequest crowded = request(30, 1.0, 4.0);
  EXPECT_FALSE(could_pack(30, 4.0, 19.0, 9.0));
  const PlacementResult close = place_robots(crowded, kD, kObstacles);
  ASSERT_EQ(close.outcome, PlacementOutcome::close);
  expect_kept(crowded, close.poses, 1.0);
  EXPECT_DOUBLE_EQ(close.closest, closest_pair(close.poses));
  EXPECT_LT(close.closest, 4.0);
  // A lone robot has no pair to keep apart: spread.
  EXPECT_EQ(place_robots(request(1, 1.0, 40.0), kD, kObstacles).outcome, PlacementOutcome::spread);
}

TEST(Placement, ARequestDCannotHoldSaysWhy) {
  PlacementRequest no_room = request(2, 1.0);
  no_room.margin = 5.0;  // D is 10 m high: nothing is left
  const PlacementResult a = place_robots(no_room, kD, kObstacles);
  EXPECT_EQ(a.outcome, PlacementOutcome::no_room);
  EXPECT_TRUE(a.poses.empty());
  EXPECT_DOUBLE_EQ(a.height, 0.0);

  const PlacementResult b = place_robots(request(100, 3.0), kD, kObstacles);
  EXPECT_EQ(b.outcome, PlacementOutcome::cannot_pack);
  EXPECT_TRUE(b.poses.empty());

  // Packable by area, but an obstacle fills D: the first robot finds no spot.
  const std::vector<Obstacle> filling{{{0.0, 0.0}, 20.0, 1.0}};
  const PlacementResult c = place_robots(request(3, 1.0), kD, filling);
  EXPECT_EQ(c.outcome, PlacementOutcome::no_spot);
  EXPECT_EQ(c.failed, 0);
  EXPECT_TRUE(c.poses.empty());

  // Only D's four corners stay clear, each too small for two: the fifth finds no spot, and the
  // four placed before come back.
  const std::vector<Obstacle> corners{{{0.0, 0.0}, 9.5, 1.0}};
  const PlacementResult d = place_robots(request(5, 1.0), kD, corners);
  EXPECT_EQ(d.outcome, PlacementOutcome::no_spot);
  EXPECT_EQ(d.failed, 4);
  ASSERT_EQ(d.poses.size(), 4u);
  for (const Pose& q : d.poses) {
    EXPECT_GT(std::abs(q.x), 9.0);
    EXPECT_GT(std::abs(q.y), 3.5);
  }
}

}  // namespace
}  // namespace covsim
