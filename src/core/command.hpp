// What a controller asks of a robot over one step: the unicycle's two inputs.
#pragma once

namespace covsim {

struct Command {
  double u = 0.0;      ///< forward speed along the heading, m/s
  double omega = 0.0;  ///< yaw rate, rad/s
};

}  // namespace covsim
