// The colours a run's pictures share: the obstacles' in the overview, for the heatmaps.
#include "covsim/app/render_options.hpp"

#include <gtest/gtest.h>

namespace covsim {
namespace {

void expect_tan(const Eigen::Vector3f& c) {
  EXPECT_NEAR(c.x(), 0.55f, 1e-3);
  EXPECT_NEAR(c.y(), 0.47f, 1e-3);
  EXPECT_NEAR(c.z(), 0.38f, 1e-3);
}

TEST(ObstacleColour, IsTheTopOfTheObstacleMeshAsTheOverviewSeesIt) {
  Scene s;
  s.render.obstacle_mesh = std::string(COVSIM_ASSET_DIR) + "/cylinder.obj";
  expect_tan(obstacle_colour(s));  // assets/cylinder.mtl's diffuse colour
}

TEST(ObstacleColour, FallsBackToTheBuiltInCylinderWhenTheMeshWillNotLoad) {
  Scene s;
  s.render.obstacle_mesh = "/nonexistent/covsim_no_such_mesh.obj";
  expect_tan(obstacle_colour(s));
}

}  // namespace
}  // namespace covsim
