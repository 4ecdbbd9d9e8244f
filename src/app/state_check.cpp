#include "covsim/app/state_check.hpp"

#include <cmath>
#include <utility>

#include "covsim/io/run_log.hpp"

namespace covsim {

std::optional<std::string> state_fault(std::int64_t step, double t,
                                       const std::vector<RobotCheck>& robots, double global_error) {
  const auto where = [&](const std::string& who, const char* what, double v) {
    return "step " + std::to_string(step) + " (t = " + format_double(t) + " s): " + who + ": " +
           what + " is " + format_double(v);
  };
  for (std::size_t i = 0; i < robots.size(); ++i) {
    const RobotCheck& r = robots[i];
    const std::pair<const char*, double> values[] = {{"x", r.pose.x},
                                                     {"y", r.pose.y},
                                                     {"theta", r.pose.theta},
                                                     {"command u", r.cmd.u},
                                                     {"command omega", r.cmd.omega},
                                                     {"coverage error e_i", r.e}};
    for (const auto& [what, v] : values) {
      if (!std::isfinite(v)) return where("robot " + std::to_string(i), what, v);
    }
  }
  if (!std::isfinite(global_error)) return where("the team", "global error E", global_error);
  return std::nullopt;
}

}  // namespace covsim
