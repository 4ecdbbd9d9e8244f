// The renderer's cameras as matrices, GL-free: the robot camera's view and projection, the
// overview's window onto D and its projection, and the inverse of the robot camera's depth.
// Frames follow OpenGL: eye x right, y up, looking along -z; clip space [-1, 1]^3.
#pragma once

#include <Eigen/Core>

#include "covsim/core/camera.hpp"
#include "covsim/core/geometry.hpp"

namespace covsim::render {

/// World to eye of the camera of a robot at pose p: at the mount (cam.mount_x ahead of the
/// axis, cam.mount_z up), looking along the heading pitched down by cam.pitch.
Eigen::Matrix4d robot_camera_view(const Pose& p, const CameraSpec& cam);

/// Perspective projection of the robot camera: horizontal field of view 2 alpha, the vertical
/// one from the aspect cam.width / cam.height, depth from cam.near_plane to `far` (m), which
/// the renderer takes from camera_far_plane (core/camera.hpp). Its pinhole model is
/// camera_intrinsics(cam, alpha, far).
Eigen::Matrix4d robot_camera_projection(const CameraSpec& cam, double alpha, double far);

/// Distance along the optical axis (m) of a window depth d in [0, 1] of that projection; 0 for
/// d >= 1, the far plane, where nothing was drawn (the sky).
inline float depth_metres(double d, double near, double far) {
  return d >= 1.0 ? 0.0f : static_cast<float>(near * far / (far - d * (far - near)));
}

/// The overview's window onto the ground: D plus 4 % of its larger side on each side, widened
/// one way so that pixels are square.
struct OverviewWindow {
  double cx = 0.0, cy = 0.0;  ///< centre, m
  double hx = 0.0, hy = 0.0;  ///< half-width and half-height, m
  double metres_per_pixel = 0.0;

  double left() const { return cx - hx; }
  double top() const { return cy + hy; }
};
OverviewWindow overview_window(const Domain& d, int width, int height);

/// Width in pixels of the lines the overview draws on the ground (footprint outlines,
/// waypoints) in an image width x height: 2 per 250 pixels of its shorter side, at least 2.
int overview_line_width(int width, int height);

/// Orthographic projection of the window, looking straight down: heights zlo..ztop (m) map to
/// depth 1..-1, so that higher is nearer.
Eigen::Matrix4d overview_projection(const OverviewWindow& w, double zlo, double ztop);

}  // namespace covsim::render
