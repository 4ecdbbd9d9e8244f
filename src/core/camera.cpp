#include "covsim/core/camera.hpp"

#include <algorithm>
#include <cmath>

namespace covsim {

double camera_far_plane(const Domain& d, double R) {
  return std::max({std::hypot(d.width(), d.height()) + 4.0 * R, 50.0, R});
}

CameraIntrinsics camera_intrinsics(const CameraSpec& cam, double alpha, double far_plane) {
  CameraIntrinsics k;
  k.width = cam.width;
  k.height = cam.height;
  // The projection maps tan(alpha) to the image's left and right edges, and its vertical field
  // follows from the aspect, so the pixels are square.
  k.fx = 0.5 * cam.width / std::tan(alpha);
  k.fy = k.fx;
  k.cx = 0.5 * (cam.width - 1);
  k.cy = 0.5 * (cam.height - 1);
  k.near_plane = cam.near_plane;
  k.far_plane = far_plane;
  return k;
}

}  // namespace covsim
