// The scene's controllers through the simulation, and an external controller through the same
// safety layer, limits and world.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "covsim/app/simulation.hpp"
#include "covsim/io/scene.hpp"

namespace covsim {
namespace {

Scene small(const std::vector<Override>& more = {}) {
  std::vector<Override> o = more;
  o.push_back({"world", "kinematic"});
  return load_scene(std::string(COVSIM_TEST_DIR) + "/scenes/small.yaml", o);
}

// Drives its robots with a fixed command, or hands back the scene's.
class Fixed : public ExternalController {
 public:
  explicit Fixed(Command c, bool scene = false) : c_(c), scene_(scene) {}
  void command(const TeamView&, const std::vector<RobotView>& views,
               const std::function<ControlOutput(std::size_t)>& scene_command,
               std::vector<ControlOutput>& out) override {
    for (std::size_t k = 0; k < views.size(); ++k) {
      if (scene_) {
        out[k] = scene_command(k);
      } else {
        out[k].cmd = c_;
      }
    }
  }

 private:
  Command c_;
  bool scene_;
};

// Every controller covers: E never rises and falls on the small scene; the paper's and the
// isotropic run the paper's supervisor, the lawnmower its completion's, voronoi none.
TEST(Controllers, EveryControllerRunsAndCovers) {
  for (const char* name : {"paper", "isotropic", "lawnmower", "voronoi"}) {
    Simulation sim(small({{"controller", name}, {"time.duration", "20"}}), 1);
    EXPECT_EQ(sim.controller().name(), name);
    EXPECT_EQ(sim.supervisor() == nullptr, std::string(name) == "voronoi") << name;
    double previous = sim.global_error();
    for (int k = 0; k < 2000; ++k) {
      sim.step();
      ASSERT_LE(sim.global_error(), previous) << name << ": E rose at step " << k;
      previous = sim.global_error();
    }
    EXPECT_LT(sim.global_error(), 0.97) << name;  // at least 3 % of D covered in 20 s
  }
}

// The lawnmower finishes: on the small scene with an obstacle (three robots, safe mode, the
// supervisor's clearance brought to the scene's r), its plan and then the completion phase on
// the supervisor's waypoints bring E to 1 % well within 300 s, with no contact and every robot
// inside D. Measured: 1 % at 161 s (kinematic world).
TEST(Controllers, TheLawnmowerWithItsCompletionCoversTheSmallObstacleScene) {
  const Scene scene = load_scene(std::string(COVSIM_TEST_DIR) + "/scenes/small_obstacle.yaml",
                                 {{"controller", "lawnmower"},
                                  {"world", "kinematic"},
                                  {"supervisor.obstacle_clearance", "2"},
                                  {"time.duration", "300"}});
  Simulation sim(scene, 1);
  while (sim.time() < 300.0 - 1e-9 && sim.global_error() > 0.01) {
    sim.step();
    for (const Pose& q : sim.record().poses) ASSERT_TRUE(scene.domain.contains(q.position()));
    ASSERT_TRUE(sim.contacts().empty()) << "at t " << sim.time();
  }
  EXPECT_LE(sim.global_error(), 0.01) << "at t " << sim.time();
  EXPECT_LT(sim.time(), 250.0);
  RecordProperty("time_to_E_1%_s", std::to_string(sim.time()));
}

// Handing back the scene's commands changes nothing, bit for bit; the labels stay the scene
// controller's.
TEST(Controllers, ExternalControllerHandingBackTheScenesIsTheScene) {
  Simulation a(small(), 1), b(small(), 1);
  b.drive(std::make_shared<Fixed>(Command{}, true));
  for (int k = 0; k < 300; ++k) {
    a.step();
    b.step();
  }
  for (std::size_t i = 0; i < 2; ++i) {
    EXPECT_EQ(a.record().poses[i].x, b.record().poses[i].x);
    EXPECT_EQ(a.record().poses[i].theta, b.record().poses[i].theta);
    EXPECT_EQ(b.record().robots[i].label, nullptr);
  }
  EXPECT_EQ(a.global_error(), b.global_error());
}

// An external controller drives only its robots, logged as external; the paper-mode limits
// still bind its commands.
TEST(Controllers, ExternalControllerDrivesItsRobotsThroughTheLimits) {
  Simulation sim(small({{"limits.u_max", "0.2"}}), 1);
  sim.drive(std::make_shared<Fixed>(Command{5.0, 0.0}), {1});
  for (int k = 0; k < 50; ++k) sim.step();
  EXPECT_STREQ(sim.record().robots[1].label, "external");
  EXPECT_EQ(sim.record().robots[0].label, nullptr);
  EXPECT_DOUBLE_EQ(sim.record().robots[1].cmd.u, 0.2);
  EXPECT_GT(sim.counters().u_limit_binds, 0);
}

// A non-finite command stops the step before the world moves, naming the robot and the step.
TEST(Controllers, NonFiniteCommandIsAControllerErrorAndTheWorldStays) {
  Simulation sim(small(), 1);
  for (int k = 0; k < 10; ++k) sim.step();
  const Pose before = sim.record().poses[1];
  sim.drive(std::make_shared<Fixed>(Command{std::numeric_limits<double>::quiet_NaN(), 0.0}), {1});
  try {
    sim.step();
    FAIL() << "no error";
  } catch (const ControllerError& e) {
    EXPECT_EQ(e.robot, 1u);
    EXPECT_EQ(e.step, 11);
    EXPECT_NE(std::string(e.what()).find("robot 1 at step 11"), std::string::npos) << e.what();
  }
  EXPECT_EQ(sim.steps(), 10);
  EXPECT_EQ(sim.record().step, 10);
  EXPECT_EQ(sim.record().poses[1].x, before.x);
  EXPECT_THROW(sim.drive(std::make_shared<Fixed>(Command{}), {0, 0}), std::invalid_argument);
  EXPECT_THROW(sim.drive(std::make_shared<Fixed>(Command{}), {2}), std::invalid_argument);
}

// An external controller that throws stops the step, naming its robots and the step; while it
// drives, the run's controller is still the scene's by name and supervisor, and handing the
// robots back brings the scene's controller alone.
class Throwing : public ExternalController {
 public:
  void command(const TeamView&, const std::vector<RobotView>&,
               const std::function<ControlOutput(std::size_t)>&,
               std::vector<ControlOutput>&) override {
    throw std::runtime_error("no command today");
  }
};

TEST(Controllers, AFailingExternalControllerNamesItsRobotsAndTheStep) {
  Simulation sim(small(), 1);
  for (int k = 0; k < 4; ++k) sim.step();
  const std::string scene_name = sim.controller().name();
  const Supervisor* supervisor = sim.supervisor();
  sim.drive(std::make_shared<Throwing>(), {1});
  EXPECT_EQ(sim.controller().name(), scene_name);
  EXPECT_EQ(sim.controller().supervisor(), supervisor);
  try {
    sim.step();
    FAIL() << "no error";
  } catch (const ControllerError& e) {
    EXPECT_EQ(e.robot, 1u);
    EXPECT_EQ(e.step, 5);
    EXPECT_NE(std::string(e.what()).find("external controller failed for robots [1] at step 5"),
              std::string::npos)
        << e.what();
    EXPECT_NE(std::string(e.what()).find("no command today"), std::string::npos) << e.what();
  }
  EXPECT_EQ(sim.steps(), 4);
  sim.drive(nullptr);
  EXPECT_NO_THROW(sim.step());
  EXPECT_EQ(sim.steps(), 5);
}

// The kinematic world has D's walls as the Bullet world does: a robot driven at one stops a
// body radius inside, pressing it (a wall contact), and never leaves D.
TEST(Controllers, TheKinematicWorldsWallsHoldARobotDrivenOut) {
  Simulation sim(small(), 1);
  // Robot 1 starts at (7.5, 7.5) heading south-west: backing at 2 m/s heads north-east.
  sim.drive(std::make_shared<Fixed>(Command{-2.0, 0.0}), {1});
  for (int k = 0; k < 300; ++k) sim.step();
  const Pose p = sim.record().poses[1];
  EXPECT_NEAR(p.x, 10.0 - 0.4, 1e-12);
  EXPECT_NEAR(p.y, 10.0 - 0.4, 1e-12);
  EXPECT_GT(sim.counters().wall_contacts, 0);
  EXPECT_EQ(sim.counters().time_outside, 0.0);
}

// Without walls, a robot driven out of D is brought back by the return rule as soon as its
// centre is outside, and ends inside D.
TEST(Controllers, TheReturnRuleBringsBackARobotDrivenOutOfAnOpenArena) {
  Simulation sim(small({{"physics.walls", "false"}, {"time.duration", "60"}}), 1);
  sim.drive(std::make_shared<Fixed>(Command{-2.0, 0.0}), {1});
  for (int k = 0; k < 300; ++k) sim.step();
  EXPECT_GT(sim.record().robots[1].excursion, 1.0);  // 3 s at 2 m/s from (7.5, 7.5)
  EXPECT_EQ(sim.counters().returns, 0);
  sim.drive(nullptr);
  for (int k = 0; k < 3000; ++k) sim.step();
  EXPECT_GT(sim.counters().returns, 0);
  EXPECT_EQ(sim.record().robots[1].excursion, 0.0);
  const Pose p = sim.record().poses[1];
  EXPECT_TRUE(p.x > 0.0 && p.x < 10.0 && p.y > 0.0 && p.y < 10.0) << p.x << ", " << p.y;
}

// Robots on the grid's mirror axes: with the paper's exact poses (heading_jitter 0) law (11)'s
// omega is exactly zero and they creep along their axes; the seeded turn of the default sets
// every one of them moving.
TEST(Controllers, ASymmetricStartMovesOnlyWithItsSymmetryBroken) {
  const std::string file = std::string(COVSIM_TEST_DIR) + "/scenes/symmetric.yaml";
  for (const char* jitter : {"0", "0.001"}) {
    Simulation sim(load_scene(file, {{"world", "kinematic"}, {"robots.heading_jitter", jitter}}),
                   1);
    const std::vector<Pose> start = sim.scene().robots;
    double least = 1e9, most = 0.0;
    for (int k = 0; k < 2000; ++k) sim.step();
    for (std::size_t i = 0; i < start.size(); ++i) {
      const double moved = (sim.record().poses[i].position() - start[i].position()).norm();
      least = std::min(least, moved);
      most = std::max(most, moved);
    }
    if (std::string(jitter) == "0") {
      EXPECT_LT(most, 0.1) << "exact symmetric poses: no robot should get away in 20 s";
    } else {
      EXPECT_GT(least, 1.0) << "every robot moves once its symmetry is broken";
      for (std::size_t i = 0; i < start.size(); ++i) {
        const double turned =
            std::abs(start[i].theta - std::round(start[i].theta / (kPi / 4)) * (kPi / 4));
        EXPECT_GE(turned, 1e-4) << i;
        EXPECT_LE(turned, 1e-3) << i;
      }
    }
  }
}

}  // namespace
}  // namespace covsim
