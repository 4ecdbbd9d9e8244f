// A robot's forward camera as plain data: the scene holds it, the renderer draws with it, the
// perception reads its pixels back into the world and the run writes its intrinsics.
#pragma once

#include <cstddef>
#include <cstdint>

#include "covsim/core/geometry.hpp"

namespace covsim {

/// A pinhole at the mount (in the robot's body frame: +x forward, z up), looking along the
/// heading, horizontal field of view 2 alpha (the sensing cone). The camera draws the world
/// to camera_far_plane, beyond the sensing range R, so that its ground reaches the horizon.
struct CameraSpec {
  int width = 320;           ///< pixels
  int height = 240;          ///< pixels
  double mount_x = 0.30;     ///< m ahead of the robot's axis
  double mount_z = 0.35;     ///< m above the ground
  double pitch = 0.0;        ///< rad, positive looks down
  double near_plane = 0.05;  ///< m
};

/// The far plane of the robot cameras: far enough to see across D and the ground beyond it
/// (the diagonal of D plus 4 R, at least 50 m), and never nearer than R.
double camera_far_plane(const Domain& d, double R);

/// The pinhole model of a camera in the convention of ROS CameraInfo: pixel (u, v) with u to the
/// right and v down, integer values at pixel centres, u = fx X / Z + cx, v = fy Y / Z + cy in
/// the optical frame (X right, Y down, Z along the optical axis). Square pixels: fx = fy.
struct CameraIntrinsics {
  int width = 0, height = 0;
  double fx = 0, fy = 0, cx = 0, cy = 0;
  double near_plane = 0, far_plane = 0;  ///< m along the optical axis
};
CameraIntrinsics camera_intrinsics(const CameraSpec& cam, double alpha, double far_plane);

/// The body-id image's value for a body: robots 1..n (robot i is i + 1), then obstacles
/// n + 1.. (obstacle k is n + 1 + k); 0 is the ground and the sky.
inline std::uint32_t robot_body_id(std::size_t robot) {
  return static_cast<std::uint32_t>(robot + 1);
}
inline std::uint32_t obstacle_body_id(std::size_t robots, std::size_t obstacle) {
  return static_cast<std::uint32_t>(robots + 1 + obstacle);
}

}  // namespace covsim
