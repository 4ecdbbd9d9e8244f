#include "covsim/io/camera_info.hpp"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <stdexcept>
#include <system_error>
#include <vector>

#include "covsim/io/output_dir.hpp"
#include "covsim/io/run_log.hpp"

namespace covsim {
namespace {

// A ROS matrix: rows, cols and the values row by row on one line.
void matrix(YAML::Emitter& out, const char* key, int rows, int cols,
            const std::vector<double>& data) {
  out << YAML::Key << key << YAML::Value << YAML::BeginMap;
  out << YAML::Key << "rows" << YAML::Value << rows;
  out << YAML::Key << "cols" << YAML::Value << cols;
  out << YAML::Key << "data" << YAML::Value << YAML::Flow << YAML::BeginSeq;
  for (double v : data) out << format_double(v);
  out << YAML::EndSeq << YAML::EndMap;
}

}  // namespace

Eigen::Matrix3d body_from_optical(double pitch) {
  const double c = std::cos(pitch), s = std::sin(pitch);
  Eigen::Matrix3d r;
  // Columns: X (right = -y), Y (down, tilted back by the pitch), Z (forward, tilted down).
  r.col(0) << 0.0, -1.0, 0.0;
  r.col(1) << -s, 0.0, -c;
  r.col(2) << c, 0.0, -s;
  return r;
}

std::string camera_info_yaml(const std::string& camera_name, const CameraSpec& cam, double alpha,
                             double far_plane) {
  const CameraIntrinsics k = camera_intrinsics(cam, alpha, far_plane);
  YAML::Emitter out;
  out << YAML::BeginMap;
  out << YAML::Key << "image_width" << YAML::Value << k.width;
  out << YAML::Key << "image_height" << YAML::Value << k.height;
  out << YAML::Key << "camera_name" << YAML::Value << camera_name;
  matrix(out, "camera_matrix", 3, 3, {k.fx, 0, k.cx, 0, k.fy, k.cy, 0, 0, 1});
  out << YAML::Key << "distortion_model" << YAML::Value << "plumb_bob";
  matrix(out, "distortion_coefficients", 1, 5, {0, 0, 0, 0, 0});
  matrix(out, "rectification_matrix", 3, 3, {1, 0, 0, 0, 1, 0, 0, 0, 1});
  matrix(out, "projection_matrix", 3, 4, {k.fx, 0, k.cx, 0, 0, k.fy, k.cy, 0, 0, 0, 1, 0});
  out << YAML::Newline << YAML::Comment("covsim: clip planes along the optical axis, m");
  out << YAML::Key << "near_plane_m" << YAML::Value << format_double(k.near_plane);
  out << YAML::Key << "far_plane_m" << YAML::Value << format_double(k.far_plane);
  out << YAML::Newline
      << YAML::Comment(
             "covsim: robot_<i>_depth/*.png, 16-bit: depth along the optical axis = value * "
             "depth_scale_m; depth_no_return where nothing was seen");
  out << YAML::Key << "depth_scale_m" << YAML::Value << format_double(kDepthScaleM);
  out << YAML::Key << "depth_no_return" << YAML::Value << kDepthNoReturn;
  out << YAML::Key << "depth_max_m" << YAML::Value << format_double(kDepthMaxM);
  out << YAML::Newline
      << YAML::Comment(
             "covsim: the camera on the robot, body frame x forward, y left, z up from the "
             "ground under the robot's axis; p_body = (x_m, y_m, z_m) + body_from_optical * "
             "p_optical, optical frame X right, Y down, Z forward; pitch_rad > 0 looks down");
  out << YAML::Key << "mount" << YAML::Value << YAML::BeginMap;
  out << YAML::Key << "x_m" << YAML::Value << format_double(cam.mount_x);
  out << YAML::Key << "y_m" << YAML::Value << format_double(0.0);
  out << YAML::Key << "z_m" << YAML::Value << format_double(cam.mount_z);
  out << YAML::Key << "pitch_rad" << YAML::Value << format_double(cam.pitch);
  const Eigen::Matrix3d r = body_from_optical(cam.pitch);
  std::vector<double> rows;  // +0 for -0, which would print as "-0"
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) rows.push_back(r(i, j) == 0.0 ? 0.0 : r(i, j));
  }
  matrix(out, "body_from_optical", 3, 3, rows);
  out << YAML::EndMap << YAML::EndMap;
  if (!out.good()) throw std::logic_error("camera_info_yaml: " + out.GetLastError());
  return std::string(out.c_str()) + "\n";
}

void write_camera_info(const std::filesystem::path& file, const std::string& camera_name,
                       const CameraSpec& cam, double alpha, double far_plane) {
  std::error_code ec;
  if (file.has_parent_path()) std::filesystem::create_directories(file.parent_path(), ec);
  if (ec) {
    throw std::runtime_error("cannot write '" + file.string() +
                             "': cannot create its folder: " + ec.message());
  }
  write_file_atomic(file, camera_info_yaml(camera_name, cam, alpha, far_plane));
}

}  // namespace covsim
