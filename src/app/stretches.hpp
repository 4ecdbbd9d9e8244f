// Stretches: the maximal runs of consecutive steps a robot spends in each non-coverage state
// (an avoidance branch, a supervisor mode, a safety intervention, a drive-limit bind, the
// deadlock rule, being outside D), with their start, end and extreme values. Every step is
// seen, so a one-step burst between two timeseries rows still gets its row in modes.csv.
#pragma once

#include <array>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "covsim/app/step_record.hpp"
#include "covsim/io/run_log.hpp"

namespace covsim {

/// The states a stretch is kept for, in the order of summary.json's `longest_stretch`.
enum class StretchState : std::uint8_t {
  avoid,           ///< StrategyCase::avoid
  avoid_ahead,     ///< StrategyCase::avoid_ahead
  rear_blocked,    ///< StrategyCase::rear_blocked
  to_waypoint,     ///< AgentMode::to_waypoint
  turning,         ///< AgentMode::turning
  obstacle_bound,  ///< the obstacles' surface rule cut u
  rear_rule,       ///< safe mode refused the rear rule's backing away
  limits,          ///< the scene's limits (u_max, omega_max) clipped the command
  safety,          ///< the safety layer changed the command
  drive_limit,     ///< the drive profile's limits bound
  deadlock,        ///< the safety layer's deadlock rule steered
  outside,         ///< outside D (RobotStep::excursion > 0)
};
inline constexpr std::size_t kStretchStates = 12;
/// Every state, in declaration order.
const std::array<StretchState, kStretchStates>& all_stretch_states();
const char* to_string(StretchState s);

/// One stretch: robot `robot` was in `state` over [start, end] for `steps` consecutive steps.
struct Stretch {
  int robot = 0;
  StretchState state = StretchState::avoid;
  double start = 0.0;  ///< the first step's t
  double end = 0.0;    ///< the last step's t_end
  std::int64_t steps = 0;
  double u_min = 0.0, u_max = 0.0;                ///< applied command over the stretch
  double omega_min = 0.0, omega_max = 0.0;        ///< applied command over the stretch
  double wanted_u_min = 0.0, wanted_u_max = 0.0;  ///< the controller's u before limits, safety
  double excursion_max = 0.0;                     ///< RobotStep::excursion, m (0 inside D)
  double duration() const { return end - start; }
};

inline constexpr char kModesHeader[] =
    "robot,state,start,end,duration,steps,u_min,u_max,omega_min,omega_max,wanted_u_min,"
    "wanted_u_max,excursion_max";
std::string format_stretch_row(const Stretch& s);  ///< kModesHeader's columns

/// The longest stretch of one state over the run (the first of equal ones).
struct LongestStretch {
  double seconds = 0.0;
  int robot = 0;
  double start = 0.0;
};

/// Follows every robot's state step by step and hands each stretch to `on_end` when it ends:
/// in the order stretches end, ties by robot, then by state name. Work per step is a fixed
/// number of comparisons per robot; memory is one open stretch per robot and state.
class StretchRecorder {
 public:
  explicit StretchRecorder(std::function<void(const Stretch&)> on_end);

  /// One step's record (step >= 1; the record of the state before the first step is
  /// ignored). A record that does not follow the previous one (step + 1) first closes every
  /// open stretch.
  void feed(const StepRecord& rec);
  /// Ends every open stretch at the last fed step's end; feed() may follow (new stretches).
  void close();

  /// Per state (all_stretch_states() order), the longest stretch ended so far, if any.
  const std::array<std::optional<LongestStretch>, kStretchStates>& longest() const {
    return longest_;
  }
  /// summary.json's `longest_stretch`: every state's key, {seconds, robot, start} or null.
  JsonObject longest_json() const;

 private:
  struct Open {
    bool active = false;
    Stretch s;
  };
  void end(Open& o);

  std::function<void(const Stretch&)> on_end_;
  std::vector<std::array<Open, kStretchStates>> open_;  ///< per robot, per state
  std::array<std::optional<LongestStretch>, kStretchStates> longest_{};
  std::int64_t last_step_ = -1;
};

}  // namespace covsim
