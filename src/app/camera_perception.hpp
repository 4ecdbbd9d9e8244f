// Camera perception in the run loop (avoidance.perception: camera): every 1 / perception_rate
// simulated seconds each robot's depth and body-id images are rendered off screen (on the
// run's renderer, which the frame recorder shares) and read back into detections; between frames
// the last detections hold, as a real camera at that rate gives them. Each frame's detections are
// scored against the poses.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "covsim/core/perception.hpp"
#include "covsim/core/strategy.hpp"
#include "covsim/io/run_log.hpp"
#include "covsim/io/scene.hpp"

namespace covsim {

class Renderer;

class CameraPerception {
 public:
  /// Renders on `renderer` (open_renderer's; not null).
  CameraPerception(const Scene& scene, std::shared_ptr<Renderer> renderer);
  ~CameraPerception();
  CameraPerception(const CameraPerception&) = delete;
  CameraPerception& operator=(const CameraPerception&) = delete;

  /// When t has reached the next frame time: renders every robot's view of `poses`, detects,
  /// and scores the detections against `poses`, `velocities` (m/s) and the scene's obstacles;
  /// returns whether it did. A robot seen in this frame and the last gets the finite
  /// difference of its two estimates as velocity, one seen first zero.
  bool update(double t, const std::vector<Pose>& poses,
              const std::vector<Eigen::Vector2d>& velocities);
  /// What robot i perceives: its last frame's detections as neighbours.
  const std::vector<Neighbour>& neighbours(std::size_t robot) const;
  std::int64_t frames() const;
  const PerceptionScore& score() const;
  /// m/s, |tracked velocity - true velocity| of the robots in view that had one.
  const std::vector<double>& velocity_error() const;
  /// "<EGL device>, GL_RENDERER <renderer>".
  std::string device_line() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// summary.json's `perception`: where the strategy's neighbours came from, what the safety
/// barrier used, and with a camera its rate, frames and score (recall, precision, range and
/// bearing errors as mean and 95th percentile).
JsonObject perception_summary(const Scene& scene, const CameraPerception* perception);

}  // namespace covsim
