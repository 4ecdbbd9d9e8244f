#include "covsim/app/state_check.hpp"

#include <gtest/gtest.h>

#include <limits>

namespace covsim {
namespace {

std::vector<RobotCheck> two_robots() {
  return {{Pose{1.0, 2.0, 0.5}, Command{0.3, -0.1}, 12.5},
          {Pose{4.0, 5.0, -1.0}, Command{0.0, 0.2}, 3.0}};
}

TEST(StateCheck, FiniteStateHasNoFault) { EXPECT_FALSE(state_fault(10, 0.1, two_robots(), 0.5)); }

TEST(StateCheck, NamesTheStepTheRobotAndTheQuantity) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  struct Case {
    void (*spoil)(RobotCheck&, double);
    const char* what;
  };
  const Case cases[] = {
      {[](RobotCheck& r, double v) { r.pose.x = v; }, "robot 1: x is"},
      {[](RobotCheck& r, double v) { r.pose.y = v; }, "robot 1: y is"},
      {[](RobotCheck& r, double v) { r.pose.theta = v; }, "robot 1: theta is"},
      {[](RobotCheck& r, double v) { r.cmd.u = v; }, "robot 1: command u is"},
      {[](RobotCheck& r, double v) { r.cmd.omega = v; }, "robot 1: command omega is"},
      {[](RobotCheck& r, double v) { r.e = v; }, "robot 1: coverage error e_i is"}};
  for (const Case& c : cases) {
    for (double bad : {nan, inf, -inf}) {
      std::vector<RobotCheck> robots = two_robots();
      c.spoil(robots[1], bad);
      const auto fault = state_fault(42, 0.42, robots, 0.5);
      ASSERT_TRUE(fault) << c.what;
      EXPECT_NE(fault->find("step 42 (t = 0.42 s)"), std::string::npos) << *fault;
      EXPECT_NE(fault->find(c.what), std::string::npos) << *fault;
    }
  }
  const auto global = state_fault(3, 0.03, two_robots(), nan);
  ASSERT_TRUE(global);
  EXPECT_NE(global->find("global error E"), std::string::npos) << *global;
}

TEST(StateCheck, TheFirstFaultyRobotIsNamed) {
  std::vector<RobotCheck> robots = two_robots();
  robots[0].cmd.u = std::numeric_limits<double>::infinity();
  robots[1].pose.x = std::numeric_limits<double>::quiet_NaN();
  const auto fault = state_fault(1, 0.01, robots, 0.5);
  ASSERT_TRUE(fault);
  EXPECT_NE(fault->find("robot 0: command u"), std::string::npos) << *fault;
}

}  // namespace
}  // namespace covsim
