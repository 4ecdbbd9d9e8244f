// The state is checked after every step: a quantity that stops being finite ends the run as
// failed with a message that names it, instead of filling the logs with NaN.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "covsim/core/command.hpp"
#include "covsim/core/geometry.hpp"

namespace covsim {

/// One robot's state after a step.
struct RobotCheck {
  Pose pose;
  Command cmd;
  double e = 0.0;  ///< coverage error e_i
};

/// The first quantity that is not finite, as `step N (t = T s): robot i: x is nan`, or nullopt.
std::optional<std::string> state_fault(std::int64_t step, double t,
                                       const std::vector<RobotCheck>& robots, double global_error);

}  // namespace covsim
