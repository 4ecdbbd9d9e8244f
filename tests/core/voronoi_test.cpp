// The Voronoi baseline: the weighted centroids of the robots' cells, the goal projected onto
// the uncovered set, and where the cone sees it from.
#include <gtest/gtest.h>

#include <cmath>
#include <memory>

#include "covsim/core/visibility.hpp"
#include "covsim/core/voronoi_controller.hpp"

namespace covsim {
namespace {

CoverageMap map_of(const Grid& g, double c_star = 0.7) {
  auto mask = std::make_shared<const std::vector<std::uint8_t>>(domain_mask(g, {}));
  return CoverageMap(g, mask, c_star, CoverageMap::Tracking::coverage_only);
}

// Adds 1 (over C*) to Q where `covered` says so.
template <class F>
void cover(CoverageMap& m, F covered) {
  const Grid& g = m.grid();
  FootprintPatch p;
  for (int iy = 0; iy < g.ny; ++iy) {
    p.iy.push_back(iy);
    p.ix0.push_back(0);
    p.count.push_back(g.nx);
    p.offset.push_back(static_cast<int>(p.dq.size()));
    for (int ix = 0; ix < g.nx; ++ix)
      p.dq.push_back(covered(g.centre_x(ix), g.centre_y(iy)) ? 1.0f : 0.0f);
  }
  m.deposit(p);
}

TEST(WeightedCentroids, AreTheCentroidsOfTheHalvesOfAUniformSquare) {
  const Grid g = make_grid(Domain{0, 0, 10, 10}, 0.05);
  const CoverageMap m = map_of(g);
  // The cells split at x = 4, the bisector of the two robots: [0, 4] and [4, 10].
  const auto c = weighted_centroids(m, {{3.0, 5.0, 0.0}, {5.0, 5.0, 2.0}});
  ASSERT_TRUE(c[0] && c[1]);
  EXPECT_NEAR(c[0]->x(), 2.0, 1e-9);
  EXPECT_NEAR(c[0]->y(), 5.0, 1e-9);
  EXPECT_NEAR(c[1]->x(), 7.0, 1e-9);
  EXPECT_NEAR(c[1]->y(), 5.0, 1e-9);
  // Side by side along y: the lower and upper halves.
  const auto d = weighted_centroids(m, {{5.0, 2.0, 0.0}, {5.0, 8.0, 0.0}});
  EXPECT_NEAR(d[0]->y(), 2.5, 1e-9);
  EXPECT_NEAR(d[1]->y(), 7.5, 1e-9);
}

TEST(WeightedCentroids, WeighByTheCoverageStillMissing) {
  const Grid g = make_grid(Domain{0, 0, 10, 10}, 0.05);
  CoverageMap m = map_of(g);
  // The left robot's half is covered where x < 2: its mass is [2, 4] x [0, 10].
  cover(m, [](double x, double) { return x < 2.0; });
  auto c = weighted_centroids(m, {{3.0, 5.0, 0.0}, {5.0, 5.0, 0.0}});
  EXPECT_NEAR(c[0]->x(), 3.0, 1e-9);
  EXPECT_NEAR(c[1]->x(), 7.0, 1e-9);
  // Its whole half covered: no centroid.
  cover(m, [](double x, double) { return x < 4.0; });
  c = weighted_centroids(m, {{3.0, 5.0, 0.0}, {5.0, 5.0, 0.0}});
  EXPECT_FALSE(c[0].has_value());
  EXPECT_TRUE(c[1].has_value());
}

TEST(Viewpoint, SeesTheGoalFromInsideDAndOffTheObstacles) {
  const Domain d{0, 0, 20, 20};
  // In the open: the point at the distance on the line to the robot.
  auto w = viewpoint(d, {}, {10.0, 10.0}, {0.0, 10.0}, 3.0, 1.0, 3.5);
  ASSERT_TRUE(w.has_value());
  EXPECT_NEAR((*w - Eigen::Vector2d(7.0, 10.0)).norm(), 0.0, 1e-12);
  // A goal on D's edge, the robot beside it along the edge: not from outside D nor within the
  // margin, but from inside, still at the distance.
  w = viewpoint(d, {}, {0.025, 10.0}, {0.4, 9.0}, 3.0, 1.0, 3.5);
  ASSERT_TRUE(w.has_value());
  EXPECT_GE(w->x(), 1.0);
  EXPECT_NEAR((*w - Eigen::Vector2d(0.025, 10.0)).norm(), 3.0, 1e-12);
  // A goal on an obstacle's surface: nothing at 3 m keeps 3.5 m off it, so from 4.5 m.
  const std::vector<Obstacle> o{{{10.0, 10.0}, 1.0, 1.0}};
  w = viewpoint(d, o, {11.0, 10.0}, {18.0, 10.0}, 3.0, 1.0, 3.5);
  ASSERT_TRUE(w.has_value());
  EXPECT_NEAR((*w - Eigen::Vector2d(11.0, 10.0)).norm(), 4.5, 1e-12);
  EXPECT_GE((*w - o[0].centre).norm() - 1.0, 3.5);
  // A goal on the obstacle's far side from the robot: the nearest point at the distance looks
  // at it through the obstacle; under occlusion the viewpoint sees it past the obstacle.
  const Eigen::Vector2d far(11.05, 10.0);
  w = viewpoint(d, o, far, {2.0, 10.0}, 3.0, 1.0, 0.5);
  ASSERT_TRUE(w.has_value());
  EXPECT_TRUE(blocks(Disc{o[0].centre, 1.0}, *w, far));
  w = viewpoint(d, o, far, {2.0, 10.0}, 3.0, 1.0, 0.5, true);
  ASSERT_TRUE(w.has_value());
  EXPECT_FALSE(blocks(Disc{o[0].centre, 1.0}, *w, far));
  EXPECT_NEAR((*w - far).norm(), 3.0, 1e-12);
  // Nowhere in a D too small for the margin.
  EXPECT_FALSE(viewpoint(Domain{0, 0, 1.5, 1.5}, {}, {0.7, 0.7}, {0.2, 0.2}, 3.0, 1.0, 3.5));
}

// What the controller aims at after its first computation on `m`.
std::vector<std::optional<Eigen::Vector2d>> goals_on(const CoverageMap& m,
                                                     const std::vector<Pose>& poses) {
  VoronoiController c(VoronoiParams{}, poses.size());
  const std::vector<bool> progressing(poses.size(), true);
  const std::vector<Obstacle> obstacles;
  TeamView tv;
  tv.poses = &poses;
  tv.global = &m;
  tv.obstacles = &obstacles;
  tv.touches = &progressing;
  tv.progressing = &progressing;
  c.begin_step(tv);
  std::vector<std::optional<Eigen::Vector2d>> out;
  for (std::size_t i = 0; i < poses.size(); ++i) out.push_back(c.goal(i));
  return out;
}

TEST(VoronoiController, AimsAtItsCellsCentroidOnUncoveredGround) {
  const Grid g = make_grid(Domain{0, 0, 10, 10}, 0.05);
  CoverageMap m = map_of(g);
  auto goals = goals_on(m, {{3.0, 5.0, 0.0}, {5.0, 5.0, 0.0}});
  EXPECT_NEAR((*goals[0] - Eigen::Vector2d(2.0, 5.0)).norm(), 0.0, 0.05);
  EXPECT_NEAR((*goals[1] - Eigen::Vector2d(7.0, 5.0)).norm(), 0.0, 0.05);
  // The left half covered but for a band round its edge: the centroid (2, 5) is covered ground,
  // the goal the nearest uncovered cell of the robot's own cell.
  cover(m, [](double x, double y) { return x > 0.5 && x < 3.5 && y > 0.5 && y < 9.5; });
  goals = goals_on(m, {{3.0, 5.0, 0.0}, {5.0, 5.0, 0.0}});
  ASSERT_TRUE(goals[0].has_value());
  EXPECT_LT(m.at(static_cast<int>(goals[0]->x() / g.h), static_cast<int>(goals[0]->y() / g.h)),
            0.7f);
  EXPECT_LT(goals[0]->x(), 4.0);  // in its own cell: the band at x in [3.5, 4]
  EXPECT_NEAR(goals[0]->x(), 3.525, 1e-9);
  EXPECT_NEAR(goals[0]->y(), 5.025, 0.05);
  // Nothing left in its cell: the nearest uncovered cell of D, in the other robot's cell.
  cover(m, [](double x, double) { return x < 4.0; });
  goals = goals_on(m, {{3.0, 5.0, 0.0}, {5.0, 5.0, 0.0}});
  ASSERT_TRUE(goals[0].has_value());
  EXPECT_NEAR(goals[0]->x(), 4.025, 1e-9);
}

TEST(VoronoiController, VisitsTheSpecksBelowMinRegionAreaOnceNothingElseIsLeft) {
  // Two specks of one cell each, far below min_region_area, one in each robot's cell: without
  // an end phase every robot's goal is none and the team parks with E > 0 for good.
  const Grid g = make_grid(Domain{0, 0, 10, 10}, 0.05);
  CoverageMap m = map_of(g);
  const Eigen::Vector2d left = g.centre(g.index(4, 100)), right = g.centre(g.index(190, 20));
  cover(m, [&](double x, double y) {
    const Eigen::Vector2d p(x, y);
    return (p - left).norm() > 1e-6 && (p - right).norm() > 1e-6;
  });
  auto goals = goals_on(m, {{3.0, 5.0, 0.0}, {6.0, 5.0, 0.0}});
  ASSERT_TRUE(goals[0] && goals[1]);
  EXPECT_NEAR((*goals[0] - left).norm(), 0.0, 1e-12);  // each robot its own cell's speck
  EXPECT_NEAR((*goals[1] - right).norm(), 0.0, 1e-12);
  // Both in the first robot's cell: it takes the nearer, the other the nearest speck of D.
  goals = goals_on(m, {{3.0, 5.0, 0.0}, {9.9, 9.9, 0.0}});
  ASSERT_TRUE(goals[0] && goals[1]);
  EXPECT_NEAR((*goals[0] - left).norm(), 0.0, 1e-12);
  EXPECT_NEAR((*goals[1] - right).norm(), 0.0, 1e-12);
}

}  // namespace
}  // namespace covsim
