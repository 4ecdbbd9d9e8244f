// Chatter: many label switches with little motion is a chattering stretch; as many switches
// while driving on, or switches spread out in time, are not.
#include "covsim/app/chatter.hpp"

#include <gtest/gtest.h>

namespace covsim {
namespace {

// `seconds` of steps of `dt` for one robot moving along x at `speed`, its label flipping between
// coverage and rear_blocked every `flip` steps.
ChatterRecorder feed(double seconds, double dt, double speed, int flip) {
  ChatterRecorder c(1);
  StepRecord rec;
  rec.robots.resize(1);
  const auto steps = static_cast<std::int64_t>(seconds / dt);
  for (std::int64_t k = 0; k <= steps; ++k) {
    rec.step = k;
    rec.t = static_cast<double>(k) * dt;
    rec.robots[0].pose = Pose{speed * rec.t, 0.0, 0.0};
    rec.robots[0].strategy =
        (k / flip) % 2 == 0 ? StrategyCase::coverage : StrategyCase::rear_blocked;
    c.feed(rec);
  }
  c.close();
  return c;
}

TEST(Chatter, AWedgedRobotFlippingInPlaceChatters) {
  // 0.19 m per 10 s, a flip every 0.1 s (the 20-robot wedge of the paper mode): the stretch
  // runs from the first flip (0.1 s) to the last (30 s).
  const ChatterRecorder c = feed(30.0, 0.01, 0.019, 10);
  EXPECT_EQ(c.switches(0), 300);
  ASSERT_TRUE(c.longest().has_value());
  EXPECT_NEAR(c.longest()->seconds(), 29.9, 1e-9);
  EXPECT_EQ(c.longest()->switches, 300);
  EXPECT_NEAR(c.longest()->path, 0.019 * 29.9, 1e-9);
  EXPECT_NEAR(c.total_seconds(), 29.9, 1e-9);
}

TEST(Chatter, SwitchesWhileDrivingOnOrFarApartAreNotChatter) {
  // As many flips, at 0.3 m/s.
  const ChatterRecorder moving = feed(30.0, 0.01, 0.3, 10);
  EXPECT_EQ(moving.switches(0), 300);
  EXPECT_FALSE(moving.longest().has_value());
  // Standing still, but a switch only every 3 s: each run has one switch.
  const ChatterRecorder sparse = feed(60.0, 0.01, 0.0, 300);
  EXPECT_EQ(sparse.switches(0), 20);
  EXPECT_FALSE(sparse.longest().has_value());
  // Nine switches in a burst are too few.
  const ChatterRecorder burst = feed(0.95, 0.01, 0.0, 10);
  EXPECT_EQ(burst.switches(0), 9);
  EXPECT_FALSE(burst.longest().has_value());
}

TEST(Chatter, SummaryJsonHasTheRuleAndEveryRobot) {
  const std::string j = feed(30.0, 0.01, 0.019, 10).json().dump(-1);
  EXPECT_NE(j.find("\"rule\":{\"gap_s\":2.0,\"min_switches\":10,\"max_mean_speed\":0.05}"),
            std::string::npos)
      << j;
  EXPECT_NE(j.find("\"switches\":300"), std::string::npos) << j;
  EXPECT_NE(j.find("\"robots\":[{\"switches\":300,\"stretches\":1"), std::string::npos) << j;
  EXPECT_NE(ChatterRecorder(2).json().dump(-1).find("\"longest\":null"), std::string::npos);
}

}  // namespace
}  // namespace covsim
