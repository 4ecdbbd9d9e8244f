// sensing.occlusion in whole runs: what the keys switch on, and what they leave alone.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "covsim/app/simulation.hpp"
#include "covsim/io/scene.hpp"

namespace covsim {
namespace {

std::string test_scene(const std::string& name) {
  return std::string(COVSIM_TEST_DIR) + "/scenes/" + name;
}

// Every pose and E of `steps` steps, bit for bit.
std::vector<double> trace(Simulation& sim, int steps) {
  std::vector<double> t;
  for (int k = 0; k < steps; ++k) {
    sim.step();
    for (std::size_t i = 0; i < sim.world().robot_count(); ++i) {
      const Pose p = sim.world().pose(i);
      t.insert(t.end(), {p.x, p.y, p.theta});
    }
    t.push_back(sim.global_error());
  }
  return t;
}

// Decided: sensing.occluded_by_robots without sensing.occlusion is a documented no-op (the
// key's text says "with sensing.occlusion"), not an error: the run is the blind one, bit for
// bit, and no camera looks for discs.
TEST(SimulationOcclusion, OccludedByRobotsAloneChangesNothing) {
  Simulation blind(load_scene(test_scene("small_obstacle.yaml")), 1);
  Simulation robots_only(
      load_scene(test_scene("small_obstacle.yaml"), {{"sensing.occluded_by_robots", "true"}}), 1);
  EXPECT_EQ(trace(blind, 200), trace(robots_only, 200));
  for (std::size_t i = 0; i < robots_only.team().size(); ++i)
    EXPECT_TRUE(robots_only.team().viewpoint(i).discs.empty());
}

// With occlusion a camera sees the obstacle in front of it and the run differs; the audit of a
// blind run changes none of its bits, and its seen map covers no more than the blind map.
TEST(SimulationOcclusion, OcclusionHidesAndTheAuditOnlyWatches) {
  // Robot 0 at (2.5, 2.5) looks along the diagonal at a cylinder 2.1 m ahead.
  const Override obstacle{"obstacles", "[{centre: [4, 4], radius: 0.4}]"};
  const Scene scene = load_scene(test_scene("small.yaml"), {obstacle});
  Simulation blind(scene, 1);
  Simulation audited(scene, 1);
  audited.audit_occlusion();
  Simulation occluded(
      load_scene(test_scene("small.yaml"),
                 {obstacle, {"sensing.occlusion", "true"}, {"sensing.occluded_by_robots", "true"}}),
      1);
  const std::vector<double> a = trace(blind, 300);
  EXPECT_EQ(a, trace(audited, 300));
  EXPECT_NE(a, trace(occluded, 300));
  EXPECT_GT(occluded.team().viewpoint(0).discs.size(), 0u);
  ASSERT_NE(audited.team().seen_map(), nullptr);
  EXPECT_GT(audited.team().seen_map()->uncovered_cells(),
            audited.team().global_map().uncovered_cells());
  EXPECT_GE(audited.team().unseen_covered_fraction(), 0.0);
  EXPECT_LT(audited.team().unseen_covered_fraction(), 0.1);
  EXPECT_EQ(occluded.team().seen_map(), nullptr);
}

}  // namespace
}  // namespace covsim
