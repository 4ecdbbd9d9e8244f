#include "covsim/render/camera_math.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

namespace covsim::render {

Eigen::Matrix4d robot_camera_view(const Pose& p, const CameraSpec& cam) {
  // Camera frame: forward f (heading, pitched down by `pitch`), left l, up u = f x l.
  const double ct = std::cos(p.theta), st = std::sin(p.theta), cp = std::cos(cam.pitch),
               sp = std::sin(cam.pitch);
  const Eigen::Vector3d f(ct * cp, st * cp, -sp), l(-st, ct, 0.0);
  const Eigen::Vector3d u = f.cross(l);
  const Eigen::Vector3d eye(p.x + cam.mount_x * ct, p.y + cam.mount_x * st, cam.mount_z);
  Eigen::Matrix4d view = Eigen::Matrix4d::Identity();
  view.block<1, 3>(0, 0) = -l.transpose();  // eye x: right
  view.block<1, 3>(1, 0) = u.transpose();   // eye y: up
  view.block<1, 3>(2, 0) = -f.transpose();  // eye z: backwards
  view.block<3, 1>(0, 3) = -view.topLeftCorner<3, 3>() * eye;
  return view;
}

Eigen::Matrix4d robot_camera_projection(const CameraSpec& cam, double alpha, double far) {
  const double near = cam.near_plane;
  const double t = std::tan(alpha);
  const double aspect = static_cast<double>(cam.width) / cam.height;
  Eigen::Matrix4d proj = Eigen::Matrix4d::Zero();
  proj(0, 0) = 1.0 / t;
  proj(1, 1) = aspect / t;
  proj(2, 2) = -(far + near) / (far - near);
  proj(2, 3) = -2.0 * far * near / (far - near);
  proj(3, 2) = -1.0;
  return proj;
}

OverviewWindow overview_window(const Domain& d, int width, int height) {
  const double margin = 0.04 * std::max(d.width(), d.height());
  OverviewWindow w;
  w.hx = d.width() / 2 + margin;
  w.hy = d.height() / 2 + margin;
  const double aspect = static_cast<double>(width) / height;
  if (w.hx / w.hy < aspect)
    w.hx = w.hy * aspect;
  else
    w.hy = w.hx / aspect;
  w.cx = (d.xmin + d.xmax) / 2;
  w.cy = (d.ymin + d.ymax) / 2;
  w.metres_per_pixel = 2.0 * w.hx / width;
  return w;
}

int overview_line_width(int width, int height) {
  return 2 * std::max(1, static_cast<int>(std::lround(std::min(width, height) / 250.0)));
}

Eigen::Matrix4d overview_projection(const OverviewWindow& w, double zlo, double ztop) {
  Eigen::Matrix4d proj = Eigen::Matrix4d::Identity();
  proj(0, 0) = 1.0 / w.hx;
  proj(0, 3) = -w.cx / w.hx;
  proj(1, 1) = 1.0 / w.hy;
  proj(1, 3) = -w.cy / w.hy;
  proj(2, 2) = -2.0 / (ztop - zlo);
  proj(2, 3) = 1.0 + 2.0 * zlo / (ztop - zlo);
  return proj;
}

}  // namespace covsim::render
