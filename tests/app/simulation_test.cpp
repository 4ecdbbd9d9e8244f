#include "covsim/app/simulation.hpp"

#include <gtest/gtest.h>

#include <filesystem>

#include "covsim/app/run.hpp"
#include "covsim/io/scene.hpp"
#include "support/files.hpp"

namespace covsim {
namespace {

namespace fs = std::filesystem;

std::string scene_file(const std::string& name) {
  return std::string(COVSIM_SOURCE_DIR) + "/scenes/" + name;
}
std::string test_scene(const std::string& name) {
  return std::string(COVSIM_TEST_DIR) + "/scenes/" + name;
}

// A run is a pure function of its scene file: same scene, byte-identical log; the thread
// count changes nothing.
TEST(Simulation, RunsAreDeterministic) {
  const Scene s = load_scene(test_scene("small_obstacle.yaml"), {{"outputs.plots", "false"}});
  const fs::path a = fresh_temp_dir("sim_test_det_a"), b = fresh_temp_dir("sim_test_det_b"),
                 c = fresh_temp_dir("sim_test_det_c");
  run_scene(s, {a, 1, true, false, std::nullopt});
  run_scene(s, {b, 1, true, false, std::nullopt});
  run_scene(s, {c, 2, true, false, std::nullopt});
  const std::string ta = read_file(a / "timeseries.csv");
  EXPECT_GT(ta.size(), 1000u);
  EXPECT_EQ(ta, read_file(b / "timeseries.csv"));
  EXPECT_EQ(ta, read_file(c / "timeseries.csv"));
  EXPECT_EQ(read_file(a / "global.csv"), read_file(c / "global.csv"));
  for (const fs::path& d : {a, b, c}) fs::remove_all(d);
}

TEST(Simulation, ExtensiveQuantitiesAreConsistent) {
  Scene s = load_scene(test_scene("small.yaml"));
  Simulation sim(s, 1);
  double prev_E = sim.global_error();
  EXPECT_DOUBLE_EQ(prev_E, 1.0);
  for (int k = 0; k < 300; ++k) {
    sim.step();
    // Coverage only accumulates: E never increases.
    ASSERT_LE(sim.global_error(), prev_E);
    prev_E = sim.global_error();
  }
  EXPECT_LT(prev_E, 1.0);
  EXPECT_NEAR(sim.time(), 3.0, 1e-12);
  // Q = sum of the Q_i, cell by cell.
  const CoverageMap& g = sim.team().global_map();
  for (std::size_t k = 0; k < g.values().size(); k += 97) {
    float sum = 0.0f;
    for (std::size_t i = 0; i < sim.team().size(); ++i) sum += sim.team().own_map(i).values()[k];
    EXPECT_NEAR(g.values()[k], sum, 1e-5f);
  }
}

// The paper's section 3 with the local law alone: the agents stall with part of D uncovered.
TEST(PaperScenario, LocalLawStallsWithPartOfTheDomainUncovered) {
  const Scene s = load_scene(scene_file("panagou2015_local.yaml"), {{"time.duration", "180"}});
  Simulation sim(s, 1);
  while (sim.time() < s.duration - 1e-9) sim.step();
  const double E = sim.global_error();
  EXPECT_GT(E, 0.05) << "the local law alone should leave part of D uncovered";
  EXPECT_LT(E, 0.6);
  ASSERT_TRUE(sim.supervisor()->first_stall_time().has_value());
  EXPECT_EQ(sim.supervisor()->activations(), 0);
}

// With the supervisor the paper scene reaches E <= 1 %.
TEST(PaperScenario, SupervisorDrivesTheErrorToOnePercent) {
  const Scene s = load_scene(scene_file("panagou2015.yaml"));
  Simulation sim(s, 1);
  while (sim.time() < s.duration - 1e-9 && sim.global_error() > 0.01) sim.step();
  EXPECT_LE(sim.global_error(), 0.01) << "at t = " << sim.time();
  // The team's stall test or the idle test sent someone somewhere.
  EXPECT_GE(sim.supervisor()->activations() + sim.supervisor()->sends_alone(), 1);
  // events.csv counts what summary.json counts: one `activated` row an activation of the
  // team, one `sent_alone` row a robot sent alone.
  int activated = 0, alone = 0;
  for (const SupervisorEvent& e : sim.supervisor()->events()) {
    activated += e.kind == SupervisorEvent::Kind::activated ? 1 : 0;
    alone += e.kind == SupervisorEvent::Kind::sent_alone ? 1 : 0;
  }
  EXPECT_EQ(activated, sim.supervisor()->activations());
  EXPECT_EQ(alone, sim.supervisor()->sends_alone());
}

// In safe mode no distance falls below r, in any shipped scene.
class SafeModeScene : public ::testing::TestWithParam<std::string> {};
TEST_P(SafeModeScene, NoDistanceBelowR) {
  const Scene s = load_scene(scene_file(GetParam()), {{"mode", "safe"}, {"time.duration", "60"}});
  Simulation sim(s, 1);
  while (sim.time() < s.duration - 1e-9) sim.step();
  EXPECT_EQ(sim.counters().violations, 0);
  EXPECT_EQ(sim.counters().contact_onsets, 0);
  if (s.robots.size() > 1) {
    EXPECT_GE(sim.counters().min_pair_distance, s.avoidance.r);
  }
  if (!s.obstacles.empty()) {
    EXPECT_GE(sim.counters().min_obstacle_clearance, s.avoidance.r);
  }
}
INSTANTIATE_TEST_SUITE_P(Shipped, SafeModeScene,
                         ::testing::Values("panagou2015.yaml", "panagou2015_local.yaml",
                                           "head_on.yaml", "crowded.yaml", "obstacle_course.yaml"),
                         [](const ::testing::TestParamInfo<std::string>& p) {
                           return p.param.substr(0, p.param.find('.'));
                         });

// Robot 0 faces robot 1 dead ahead inside R_d, so the strategy tells it to back away, but a
// cylinder stands right behind it. In the Bullet world, with the rear rule running on the
// ray-cast readings, it must never touch the cylinder.
const std::string kBackedIn = R"(name: backed_in
world: bullet
mode: paper
physics: {walls: false}
domain: {min: [0, 0], max: [20, 10]}
grid: {resolution: 0.1}
time: {dt: 0.01, duration: 5}
supervisor: {enabled: false}
robots:
  poses: [[8, 5, 0], [13, 5, 3.141592653589793]]
obstacles:
  - {centre: [6.2, 5], radius: 1.0}
outputs: {plots: false, robot_heatmaps: false, heatmap_times: []}
)";

TEST(RearRule, RobotDoesNotBackIntoWhatItsRearRaysSee) {
  const Scene s = load_scene_text(kBackedIn, "backed_in.yaml");
  Simulation sim(s, 1);
  auto distance = [&] { return (sim.world().pose(0).position() - s.obstacles[0].centre).norm(); };
  sim.step();
  // Straight behind, 1.8 m from the centre of a cylinder of radius 1: the middle ray reads 0.8.
  double nearest = 1e9;
  for (const RearReading& r : sim.rear(0)) {
    if (r.kind == HitKind::obstacle && r.range) nearest = std::min(nearest, *r.range);
  }
  EXPECT_NEAR(nearest, 0.8, 0.05);
  int blocked_steps = sim.record().robots[0].strategy == StrategyCase::rear_blocked ? 1 : 0;
  // The rear fan names what it saw.
  bool saw_cylinder = false;
  auto look = [&] {
    for (const RearReading& r : sim.rear(0))
      saw_cylinder = saw_cylinder || (r.kind == HitKind::obstacle && r.id == 0 && r.range);
  };
  look();
  while (sim.time() < s.duration - 1e-9) {
    const double before = distance();
    sim.step();
    look();
    if (sim.record().robots[0].strategy != StrategyCase::rear_blocked) continue;
    ++blocked_steps;
    // Told to back away, it holds: no reverse command and no step towards the cylinder.
    EXPECT_GE(sim.record().robots[0].cmd.u, 0.0) << "t = " << sim.time();
    EXPECT_GE(distance(), before - 1e-6) << "t = " << sim.time();
  }
  EXPECT_GT(blocked_steps, 0);
  EXPECT_EQ(sim.counters().rear_blocks, blocked_steps);
  EXPECT_TRUE(saw_cylinder);
  EXPECT_EQ(sim.counters().contact_onsets, 0);
}

// The same geometry without the cylinder: the robot does back away, so the test above
// shows the rear rule at work and not a robot that never moves.
TEST(RearRule, WithNothingBehindTheRobotBacksAway) {
  const Scene s = load_scene_text(kBackedIn, "backed_in.yaml", {{"obstacles", "[]"}});
  Simulation sim(s, 1);
  const double x0 = sim.world().pose(0).x;
  // 1 s: from rest the jackal backs up at 2 m/s^2, so about 1 m.
  for (int k = 0; k < 100; ++k) sim.step();
  EXPECT_LT(sim.world().pose(0).x, x0 - 0.5);
  EXPECT_EQ(sim.counters().rear_blocks, 0);
}

// Driven at a cylinder with the controllers on and mode: safe, a robot never touches it.
TEST(SafeMode, RobotAimedAtACylinderNeverTouchesIt) {
  const Scene s = load_scene_text(kBackedIn, "aimed.yaml",
                                  {{"mode", "safe"},
                                   {"robots.poses", "[[2, 5, 0]]"},
                                   {"obstacles", "[{centre: [9, 5], radius: 1.0}]"},
                                   {"time.duration", "30"}});
  Simulation sim(s, 1);
  while (sim.time() < s.duration - 1e-9) sim.step();
  EXPECT_EQ(sim.counters().contact_onsets, 0);
  EXPECT_GE(sim.counters().min_obstacle_clearance, s.avoidance.r);
}

// A robot pushed against the walls of its box: contacts with walls are counted in their own
// slots (they once landed in robot slots, out of bounds for a single robot).
TEST(Contacts, WallContactsAreCounted) {
  const Scene s = load_scene(test_scene("walls.yaml"));
  Simulation sim(s, 1);
  int steps_touching = 0;
  bool was = false;
  std::int64_t onsets = 0;
  while (sim.time() < s.duration - 1e-9) {
    sim.step();
    bool wall = false;
    for (const Contact& c : sim.contacts())
      wall = wall || c.kind_b == HitKind::wall || c.kind_a == HitKind::wall;
    steps_touching += wall;
    if (wall && !was) ++onsets;
    was = wall;
  }
  ASSERT_GT(steps_touching, 0) << "the scene no longer drives the robot into a wall";
  EXPECT_EQ(sim.counters().contact_onsets, onsets);
}

TEST(HeadOn, PaperStrategyKeepsAHeadOnPairApart) {
  const Scene s = load_scene(scene_file("head_on.yaml"));
  Simulation sim(s, 1);
  while (sim.time() < s.duration - 1e-9) sim.step();
  EXPECT_GT(sim.counters().min_pair_distance, s.avoidance.r);
  EXPECT_GT(sim.counters().avoid_steps, 0);
}

}  // namespace
}  // namespace covsim
