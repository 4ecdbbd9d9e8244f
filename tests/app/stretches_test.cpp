#include "covsim/app/stretches.hpp"

#include <gtest/gtest.h>

#include <set>
#include <string>
#include <vector>

namespace covsim {
namespace {

constexpr double kDt = 0.25;

// A run of two robots; step k covers [(k - 1) dt, k dt].
struct Steps {
  std::vector<Stretch> rows;
  StretchRecorder rec{[this](const Stretch& s) { rows.push_back(s); }};
  std::int64_t step = 0;

  // One step: each robot's strategy, command, wanted u and excursion.
  void step_with(const std::vector<RobotStep>& robots) {
    StepRecord r;
    r.step = ++step;
    r.t = kDt * static_cast<double>(step - 1);
    r.t_end = kDt * static_cast<double>(step);
    r.robots = robots;
    rec.feed(r);
  }
};

RobotStep robot(StrategyCase c, double u = 0.0, double omega = 0.0, double wanted_u = 0.0) {
  RobotStep r;
  r.strategy = c;
  r.cmd = {u, omega};
  r.wanted = {wanted_u, omega};
  return r;
}

std::vector<std::string> csv(const std::vector<Stretch>& rows) {
  std::vector<std::string> out;
  for (const Stretch& s : rows) out.push_back(format_stretch_row(s));
  return out;
}

TEST(Stretches, RowsDurationsExtremesAndLongest) {
  Steps run;
  using S = StrategyCase;
  const S cov = S::coverage, av = S::avoid, rb = S::rear_blocked;
  // Robot 0: avoid 3 steps, coverage, avoid 2 steps, coverage. Robot 1: rear_blocked to the end.
  run.step_with({robot(av, 0.5, 0.1, 1.0), robot(rb, 0.0, 1.0, -0.5)});
  run.step_with({robot(av, -0.25, -0.3, 2.0), robot(rb, 0.0, 1.0, -0.5)});
  run.step_with({robot(av, 0.75, 0.2, 1.5), robot(rb, 0.0, -1.0, -0.75)});
  run.step_with({robot(cov, 1.0, 0.0, 1.0), robot(rb, 0.0, 1.0, -0.5)});
  EXPECT_EQ(run.rows.size(), 1u);  // robot 0's first avoid ended at t = 0.75
  run.step_with({robot(av, 0.125, 0.5, 0.5), robot(rb, 0.0, 1.0, -0.5)});
  run.step_with({robot(av, 0.25, 0.5, 0.25), robot(rb, 0.0, 1.0, -0.5)});
  run.step_with({robot(cov, 1.0, 0.0, 1.0), robot(rb, 0.0, 1.0, -0.5)});
  ASSERT_EQ(run.rows.size(), 2u);
  run.rec.close();
  ASSERT_EQ(run.rows.size(), 3u);

  const Stretch& a = run.rows[0];
  EXPECT_EQ(a.robot, 0);
  EXPECT_EQ(a.state, StretchState::avoid);
  EXPECT_DOUBLE_EQ(a.start, 0.0);
  EXPECT_DOUBLE_EQ(a.end, 0.75);
  EXPECT_DOUBLE_EQ(a.duration(), 0.75);
  EXPECT_EQ(a.steps, 3);
  EXPECT_DOUBLE_EQ(a.u_min, -0.25);
  EXPECT_DOUBLE_EQ(a.u_max, 0.75);
  EXPECT_DOUBLE_EQ(a.omega_min, -0.3);
  EXPECT_DOUBLE_EQ(a.omega_max, 0.2);
  EXPECT_DOUBLE_EQ(a.wanted_u_min, 1.0);
  EXPECT_DOUBLE_EQ(a.wanted_u_max, 2.0);
  EXPECT_DOUBLE_EQ(a.excursion_max, 0.0);

  const Stretch& b = run.rows[1];
  EXPECT_EQ(b.robot, 0);
  EXPECT_EQ(b.state, StretchState::avoid);
  EXPECT_DOUBLE_EQ(b.start, 1.0);
  EXPECT_DOUBLE_EQ(b.end, 1.5);
  EXPECT_EQ(b.steps, 2);

  const Stretch& c = run.rows[2];  // open at the end: closed at the last step's end
  EXPECT_EQ(c.robot, 1);
  EXPECT_EQ(c.state, StretchState::rear_blocked);
  EXPECT_DOUBLE_EQ(c.start, 0.0);
  EXPECT_DOUBLE_EQ(c.end, 1.75);
  EXPECT_EQ(c.steps, 7);
  EXPECT_DOUBLE_EQ(c.omega_min, -1.0);
  EXPECT_DOUBLE_EQ(c.omega_max, 1.0);
  EXPECT_DOUBLE_EQ(c.wanted_u_min, -0.75);
  EXPECT_DOUBLE_EQ(c.wanted_u_max, -0.5);

  EXPECT_EQ(csv(run.rows),
            (std::vector<std::string>{"0,avoid,0,0.75,0.75,3,-0.25,0.75,-0.3,0.2,1,2,0",
                                      "0,avoid,1,1.5,0.5,2,0.125,0.25,0.5,0.5,0.25,0.5,0",
                                      "1,rear_blocked,0,1.75,1.75,7,0,0,-1,1,-0.75,-0.5,0"}));

  const auto& longest = run.rec.longest();
  ASSERT_TRUE(longest[static_cast<std::size_t>(StretchState::avoid)]);
  EXPECT_DOUBLE_EQ(longest[static_cast<std::size_t>(StretchState::avoid)]->seconds, 0.75);
  EXPECT_EQ(longest[static_cast<std::size_t>(StretchState::avoid)]->robot, 0);
  EXPECT_DOUBLE_EQ(longest[static_cast<std::size_t>(StretchState::avoid)]->start, 0.0);
  ASSERT_TRUE(longest[static_cast<std::size_t>(StretchState::rear_blocked)]);
  EXPECT_DOUBLE_EQ(longest[static_cast<std::size_t>(StretchState::rear_blocked)]->seconds, 1.75);
  EXPECT_EQ(longest[static_cast<std::size_t>(StretchState::rear_blocked)]->robot, 1);
  EXPECT_FALSE(longest[static_cast<std::size_t>(StretchState::avoid_ahead)]);
  EXPECT_FALSE(longest[static_cast<std::size_t>(StretchState::turning)]);

  const std::string json = run.rec.longest_json().dump(0);
  EXPECT_EQ(json,
            "{\"avoid\":{\"seconds\":0.75,\"robot\":0,\"start\":0.0},\"avoid_ahead\":null,"
            "\"rear_blocked\":{\"seconds\":1.75,\"robot\":1,\"start\":0.0},\"to_waypoint\":null,"
            "\"turning\":null,\"obstacle_bound\":null,\"rear_rule\":null,\"limits\":null,"
            "\"safety\":null,\"drive_limit\":null,\"deadlock\":null,"
            "\"outside\":null}");
}

// A burst of one step between two timeseries rows (record_every much longer than dt) still
// gets its row, for every kind of state.
TEST(Stretches, OneStepBurstsAppear) {
  Steps run;
  for (int k = 0; k < 10; ++k) {
    RobotStep r = robot(StrategyCase::coverage, 1.0, 0.0, 1.0);
    if (k == 4) {
      r.strategy = StrategyCase::avoid_ahead;
      r.mode = AgentMode::turning;
      r.safety_modified = true;
      r.drive_limited = true;
      r.deadlock = true;
      r.excursion = 0.03;
      r.cmd = {0.2, -0.4};
      r.wanted = {1.5, -0.4};
    }
    run.step_with({r});
  }
  run.rec.close();
  ASSERT_EQ(run.rows.size(), 6u);
  // They all end together: by state name.
  EXPECT_EQ(csv(run.rows),
            (std::vector<std::string>{"0,avoid_ahead,1,1.25,0.25,1,0.2,0.2,-0.4,-0.4,1.5,1.5,0.03",
                                      "0,deadlock,1,1.25,0.25,1,0.2,0.2,-0.4,-0.4,1.5,1.5,0.03",
                                      "0,drive_limit,1,1.25,0.25,1,0.2,0.2,-0.4,-0.4,1.5,1.5,0.03",
                                      "0,outside,1,1.25,0.25,1,0.2,0.2,-0.4,-0.4,1.5,1.5,0.03",
                                      "0,safety,1,1.25,0.25,1,0.2,0.2,-0.4,-0.4,1.5,1.5,0.03",
                                      "0,turning,1,1.25,0.25,1,0.2,0.2,-0.4,-0.4,1.5,1.5,0.03"}));
}

TEST(Stretches, RowsInTheOrderTheyEndTiesByRobotThenName) {
  Steps run;
  RobotStep idle = robot(StrategyCase::coverage);
  RobotStep wp = idle;
  wp.mode = AgentMode::to_waypoint;
  RobotStep wp_avoid = wp;
  wp_avoid.strategy = StrategyCase::avoid;
  run.step_with({wp, wp_avoid, idle});    // 0: to_waypoint; 1: to_waypoint, avoid
  run.step_with({wp, wp, wp_avoid});      // 1's avoid ends at 0.25
  run.step_with({idle, idle, wp_avoid});  // 0's and 1's to_waypoint end at 0.5
  run.rec.close();                        // 2's end at 0.75
  std::vector<std::string> got;
  for (const Stretch& s : run.rows) {
    got.push_back(std::to_string(s.robot) + ":" + to_string(s.state) + "@" + format_double(s.end));
  }
  EXPECT_EQ(got, (std::vector<std::string>{"1:avoid@0.25", "0:to_waypoint@0.5", "1:to_waypoint@0.5",
                                           "2:avoid@0.75", "2:to_waypoint@0.75"}));
}

TEST(Stretches, NothingBeforeTheFirstStepAndAGapClosesStretches) {
  Steps run;
  StepRecord before;  // the record of t = 0 before any step
  before.robots = {robot(StrategyCase::avoid)};
  run.rec.feed(before);
  run.step_with({robot(StrategyCase::avoid)});
  run.step += 2;  // two steps never fed
  run.step_with({robot(StrategyCase::avoid)});
  run.rec.close();
  ASSERT_EQ(run.rows.size(), 2u);
  EXPECT_EQ(run.rows[0].steps, 1);
  EXPECT_DOUBLE_EQ(run.rows[0].start, 0.0);
  EXPECT_DOUBLE_EQ(run.rows[0].end, 0.25);
  EXPECT_DOUBLE_EQ(run.rows[1].start, 0.75);
}

TEST(Stretches, EveryStateHasAUniqueName) {
  std::set<std::string> names;
  for (StretchState s : all_stretch_states()) names.insert(to_string(s));
  EXPECT_EQ(names.size(), kStretchStates);
  EXPECT_EQ(names.count("coverage"), 0u);
  EXPECT_EQ(std::string(kModesHeader),
            "robot,state,start,end,duration,steps,u_min,u_max,omega_min,omega_max,wanted_u_min,"
            "wanted_u_max,excursion_max");
  EXPECT_EQ(StretchRecorder(nullptr).longest_json().size(), kStretchStates);
}

}  // namespace
}  // namespace covsim
