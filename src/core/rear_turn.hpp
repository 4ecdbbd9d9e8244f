// What a controller that uses the switching strategy keeps from step to step: the rear rule's
// turn, what safe mode does with its refusal, and the guards against chatter where the
// strategy acts under the safety layer (avoidance.hysteresis, avoidance.wedge_hold): one place
// for the paper's controller and the baselines that avoid robots the same way.
#pragma once

#include <cstddef>
#include <vector>

#include "covsim/core/avoidance.hpp"
#include "covsim/core/strategy.hpp"

namespace covsim {

class RearTurnMemory {
 public:
  explicit RearTurnMemory(std::size_t robots);

  /// The direction of robot i's last rear_blocked turn while it is remembered, else 0: the
  /// switching strategy's committed_turn.
  int committed(std::size_t i) const { return turn_[i]; }

  /// Safe mode: robot i's backing was refused less than wedge_hold (settle's) before t, so it
  /// keeps to its law or plan under the barrier instead of trying to back away again the next
  /// step, which has it switch between the two a few times a second while it hardly moves.
  bool wedged(std::size_t i, double t) const { return t < wedged_until_[i]; }
  /// Safe mode: the strategy's parameters for robot i, R_d widened by ap.hysteresis while it
  /// backs away, so that it goes on until its neighbours are that much beyond R_d.
  AvoidanceParams held(std::size_t i, AvoidanceParams ap) const;

  /// Robot i's strategy result at time t, settled. In safe mode the barrier guards every
  /// direction: a robot that may not back away keeps `nominal` under the barrier instead of
  /// turning in place, which in a crowd could be refused both ways for good (rear_refused is
  /// set; logged as coverage). The rear rule's turn is kept for a while after the robot leaves
  /// rear_blocked: it leaves with the neighbour at the cone's edge, and a fresh choice on
  /// re-entry would turn it back and forth across that edge.
  /// A refusal starts robot i's wedge_hold (s); sr's case says whether it backs away.
  StrategyResult settle(std::size_t i, StrategyResult sr, const Command& nominal, bool safe_mode,
                        double t, double wedge_hold, bool& rear_refused);

 private:
  std::vector<int> turn_;
  std::vector<double> kept_until_;
  std::vector<bool> backing_;
  std::vector<double> wedged_until_;
};

}  // namespace covsim
