#include "covsim/core/rear_turn.hpp"

namespace covsim {

namespace {

// How long the rear rule's turn is remembered after the robot leaves rear_blocked, s.
constexpr double kTurnMemory = 2.0;

}  // namespace

RearTurnMemory::RearTurnMemory(std::size_t robots)
    : turn_(robots, 0),
      kept_until_(robots, -1.0),
      backing_(robots, false),
      wedged_until_(robots, -1.0) {}

AvoidanceParams RearTurnMemory::held(std::size_t i, AvoidanceParams ap) const {
  if (backing_[i]) ap.R_d += ap.hysteresis;
  return ap;
}

StrategyResult RearTurnMemory::settle(std::size_t i, StrategyResult sr, const Command& nominal,
                                      bool safe_mode, double t, double wedge_hold,
                                      bool& rear_refused) {
  backing_[i] = sr.which == StrategyCase::avoid || sr.which == StrategyCase::avoid_ahead;
  if (safe_mode && sr.which == StrategyCase::rear_blocked) {
    rear_refused = true;
    wedged_until_[i] = t + wedge_hold;
    sr.cmd = nominal;
    sr.which = StrategyCase::coverage;
    sr.obstacle_bound = false;  // the nominal command goes out uncut: the barrier guards it
  }
  if (sr.which == StrategyCase::rear_blocked) {
    turn_[i] = sr.turn;
    kept_until_[i] = t + kTurnMemory;
  } else if (t >= kept_until_[i]) {
    turn_[i] = 0;
  }
  return sr;
}

}  // namespace covsim
