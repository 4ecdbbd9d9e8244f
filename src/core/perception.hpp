// Camera perception: one robot's rendered depth and body-id images back into the world, as
// the bodies it sees (range, bearing, estimated centre), and the score of those estimates
// against the poses. Pure: the images come in as plain data (core/image.hpp).
#pragma once

#include <Eigen/Core>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <vector>

#include "covsim/core/avoidance.hpp"
#include "covsim/core/camera.hpp"
#include "covsim/core/geometry.hpp"
#include "covsim/core/image.hpp"
#include "covsim/core/strategy.hpp"

namespace covsim {

/// The camera of a robot at a pose, in the world: at the mount, its optical frame (ROS:
/// X right, Y down, Z along the axis) as world vectors. The same frame as the renderer's
/// robot_camera_view (src/render/camera_math.cpp).
struct CameraFrame {
  Eigen::Vector3d eye = Eigen::Vector3d::Zero();
  Eigen::Vector3d right = Eigen::Vector3d::UnitY();
  Eigen::Vector3d down = -Eigen::Vector3d::UnitZ();
  Eigen::Vector3d forward = Eigen::Vector3d::UnitX();
};
CameraFrame camera_frame(const Pose& robot, const CameraSpec& cam);

/// The world point that pixel (u, v) (integer values at pixel centres) shows at `depth`
/// metres along the optical axis.
Eigen::Vector3d back_project(const CameraFrame& f, const CameraIntrinsics& k, double u, double v,
                             double depth);

/// Where a world point lands in the image: (u, v, depth along the axis); depth <= 0 behind.
Eigen::Vector3d project(const CameraFrame& f, const CameraIntrinsics& k, const Eigen::Vector3d& p);

struct PerceptionParams {
  std::size_t robots = 0;    ///< n: ids 1..n are robots, n + 1.. obstacles (core/camera.hpp)
  double body_radius = 0.4;  ///< m, every robot's (robots are known to be discs this size)
  int min_pixels = 12;       ///< a body seen in fewer pixels is not detected
};

/// One body a camera frame shows.
struct Detection {
  std::uint32_t body = 0;  ///< its id in the id image
  int index = -1;          ///< robot or obstacle index
  bool is_obstacle = false;
  int pixels = 0;
  Eigen::Vector2d position = Eigen::Vector2d::Zero();  ///< estimated centre, world, m
  double radius = 0.0;   ///< obstacles: the fitted radius (0: no fit, position is a surface point)
  double range = 0.0;    ///< m, from the observer's centre to `position`
  double bearing = 0.0;  ///< rad, of `position` in the observer's body frame
};

/// The bodies robot `observer` at `robot` sees in its depth and id images (the renderer's
/// robot_sensor), in order of id. Each body's pixels are back-projected to world points, and
/// in each image column the one nearest the camera in the plane is kept: a point of the
/// body's circle (its side wall; its cap and what stands on it lie farther in that column).
/// From those points:
///  - a robot: the circle of radius body_radius that fits them best (robots are known discs),
///    started from the nearest point pushed back by body_radius along the camera's ray;
///  - an obstacle: the least-squares circle (Kasa), centre and radius.
/// A fit that leaves the camera inside, lies beyond the nearest pixel, or misses the points
/// (rms over 2 cm + 0.5 % of the range) is replaced: for a robot by the pushed-back nearest
/// point, for an obstacle by the nearest point with radius 0 (its distance is the true gap
/// along that ray). Bodies cut by the image's edge or by another body are fitted on the arc
/// that shows; a short arc fits a free circle poorly, and obstacles there fall back.
/// The observer's own id, pixels with depth 0 and ids beyond the robots and `obstacles` are
/// ignored. Throws std::invalid_argument when the images do not match k's size.
std::vector<Detection> detect_bodies(const DepthImage& depth, const IdImage& ids,
                                     const CameraSpec& cam, const CameraIntrinsics& k,
                                     const Pose& robot, std::size_t observer, std::size_t obstacles,
                                     const PerceptionParams& p);

/// The velocity of a body estimated at `last` one frame (`period` s) before `now`, or none when
/// it would exceed 1.5 x `top_speed` (m/s; infinite: no bound): then the estimate jumped (a
/// body half hidden in one frame and whole in the next) rather than the body moved, and a
/// velocity that large would drive (27b) for a whole frame.
std::optional<Eigen::Vector2d> tracked_velocity(const Eigen::Vector2d& last,
                                                const Eigen::Vector2d& now, double period,
                                                double top_speed);

/// A detection as the switching strategy's neighbour. `velocity` is what the caller tracked
/// (zero for obstacles); heading is 0: only the safety layer's look-ahead reads it, and it
/// keeps the poses.
Neighbour to_neighbour(const Detection& d, const Eigen::Vector2d& velocity);

/// A body's true state, for scoring.
struct TrueBody {
  Eigen::Vector2d position = Eigen::Vector2d::Zero();
  double radius = 0.0;  ///< obstacles' radius; for robots the body radius (occlusion only)
  int index = -1;
  bool is_obstacle = false;
};

/// Detections scored against the truth, frame after frame. The truth that counts is what the
/// strategy acts on: the bodies whose true centre is in view (strategy's in_view: within R_d
/// of the centre for robots, of the surface for obstacles, |bearing| < alpha).
struct PerceptionScore {
  std::int64_t frames = 0;            ///< camera frames scored (one per robot each time)
  std::int64_t truth_in_view = 0;     ///< true bodies in view
  std::int64_t found = 0;             ///< of those, detected with an estimate in view
  std::int64_t truth_unoccluded = 0;  ///< in view, and the segment from the camera to the
                                      ///< centre misses every other body's disc
  std::int64_t unoccluded_found = 0;  ///< of those, detected with an estimate in view
  std::int64_t detected_in_view = 0;  ///< detections whose estimate is in view
  std::int64_t detected_correct = 0;  ///< of those, of a body truly in view
  std::vector<double> range_error;    ///< m, |range - true range|, true bodies in view seen
  std::vector<double> bearing_error;  ///< rad, |bearing - true bearing|, the same bodies
  std::vector<double> radius_error;   ///< m, fitted obstacle radius - true, the same bodies

  /// found / truth_in_view (1 when nothing was in view), and the same for the others.
  double recall() const;
  double recall_unoccluded() const;
  double precision() const;  ///< detected_correct / detected_in_view (1 when none)
};

/// Scores one camera frame of the robot `observer` at `robot`: `truth` is every robot
/// (indices 0..n-1, the observer among them) and obstacle; `eye` the camera's position.
void score_frame(const AvoidanceParams& ap, const Pose& robot, std::size_t observer,
                 const Eigen::Vector2d& eye, const std::vector<TrueBody>& truth,
                 const std::vector<Detection>& detections, PerceptionScore& score);

}  // namespace covsim
