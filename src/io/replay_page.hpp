// covsim replay's page: one HTML file that plays a run folder back in a browser from file://
// with nothing else (its script, style and data inline; a plain canvas). It shows D, the
// obstacles, the robots with their cones and paths, the coverage keyframes the run recorded
// (io/coverage_keyframes.hpp), the supervisor's waypoints and events, and E(t), the minimum
// pair distance and obstacle clearance with a cursor at the current time.
#pragma once

#include <Eigen/Core>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <vector>

namespace covsim {

/// A run folder that cannot be replayed: the message names the file and the reason.
class ReplayInputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// The page of the run folder `run`, the robots drawn in `colours` (RGB in [0, 1], robot i in
/// colours[i % size]). Reads scene.yaml, timeseries.csv, global.csv, events.csv and the
/// coverage keyframes; throws ReplayInputError when one is missing or does not read.
std::string replay_page(const std::filesystem::path& run,
                        const std::vector<Eigen::Vector3f>& colours);

}  // namespace covsim
