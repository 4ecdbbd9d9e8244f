// Chatter: a robot that switches between states many times while it hardly moves (the law
// turning it one way and the rear rule the other, say) passes for motion in the logs unless it
// is counted. Every step is seen.
#pragma once

#include <cstdint>
#include <optional>
#include <vector>

#include "covsim/app/step_record.hpp"
#include "covsim/io/run_log.hpp"

namespace covsim {

/// What counts as chattering: a run of label switches (timeseries.csv's `mode` changing
/// between steps), each within `gap` of the one before, at least `min_switches` of them, over
/// which the robot's mean speed (path length over the run's span) stays below `max_speed`.
/// The stretch spans the first switch to the last.
struct ChatterRule {
  double gap = 2.0;         ///< s
  int min_switches = 10;    ///< switches in one stretch
  double max_speed = 0.05;  ///< m/s
};

struct ChatterStretch {
  int robot = 0;
  double start = 0.0, end = 0.0;  ///< s: the first and last switch
  std::int64_t switches = 0;
  double path = 0.0;  ///< m travelled over it
  double seconds() const { return end - start; }
};

/// Per robot: switches over the run and its chattering stretches. feed() once per step
/// (step >= 1), close() at the end; memory is one open run per robot.
class ChatterRecorder {
 public:
  explicit ChatterRecorder(std::size_t robots, ChatterRule rule = {});
  void feed(const StepRecord& rec);
  void close();

  std::int64_t switches(std::size_t robot) const { return robots_[robot].switches; }
  /// The longest chattering stretch of a robot, or of any robot (`nullopt`: none).
  std::optional<ChatterStretch> longest(std::size_t robot) const { return robots_[robot].longest; }
  std::optional<ChatterStretch> longest() const;
  /// Robot-seconds spent chattering.
  double total_seconds() const;
  /// summary.json's `chatter`: the rule, per robot {switches, stretches, longest_s, total_s},
  /// and the longest {seconds, robot, start, switches, path} or null.
  JsonObject json() const;

 private:
  struct Robot {
    const char* label = nullptr;
    Eigen::Vector2d last = Eigen::Vector2d::Zero();
    double path = 0.0;  ///< m, over the run so far
    std::int64_t switches = 0;
    // The open run of switches.
    bool open = false;
    double first = 0.0, latest = 0.0, path_at_first = 0.0, path_at_latest = 0.0;
    std::int64_t in_run = 0;
    std::int64_t stretches = 0;
    double total = 0.0;
    std::optional<ChatterStretch> longest;
  };
  void end_run(std::size_t i);

  ChatterRule rule_;
  std::vector<Robot> robots_;
  bool started_ = false;
};

}  // namespace covsim
