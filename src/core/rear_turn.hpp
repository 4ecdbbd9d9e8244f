// What a controller that uses the switching strategy keeps of the rear rule from step to step,
// and what safe mode does with its refusal: one place for the paper's controller and the
// baselines that avoid robots the same way.
#pragma once

#include <cstddef>
#include <vector>

#include "covsim/core/strategy.hpp"

namespace covsim {

class RearTurnMemory {
 public:
  explicit RearTurnMemory(std::size_t robots);

  /// The direction of robot i's last rear_blocked turn while it is remembered, else 0: the
  /// switching strategy's committed_turn.
  int committed(std::size_t i) const { return turn_[i]; }

  /// Robot i's strategy result at time t, settled. In safe mode the barrier guards every
  /// direction: a robot that may not back away keeps `nominal` under the barrier instead of
  /// turning in place, which in a crowd could be refused both ways for good (rear_refused is
  /// set; logged as coverage). The rear rule's turn is kept for a while after the robot leaves
  /// rear_blocked: it leaves with the neighbour at the cone's edge, and a fresh choice on
  /// re-entry would turn it back and forth across that edge.
  StrategyResult settle(std::size_t i, StrategyResult sr, const Command& nominal, bool safe_mode,
                        double t, bool& rear_refused);

 private:
  std::vector<int> turn_;
  std::vector<double> kept_until_;
};

}  // namespace covsim
