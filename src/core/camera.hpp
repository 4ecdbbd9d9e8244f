// A robot's forward camera as plain data: the scene holds it, the renderer draws with it.
#pragma once

namespace covsim {

/// A pinhole at the mount (in the robot's body frame: +x forward, z up), looking along the
/// heading, horizontal field of view 2 alpha (the sensing cone), far plane R.
struct CameraSpec {
  int width = 320;           ///< pixels
  int height = 240;          ///< pixels
  double mount_x = 0.30;     ///< m ahead of the robot's axis
  double mount_z = 0.35;     ///< m above the ground
  double pitch = 0.0;        ///< rad, positive looks down
  double near_plane = 0.05;  ///< m
};

}  // namespace covsim
