// A robot camera's calibration as ROS CameraInfo YAML (the file camera_calibration_parsers and
// camera_info_manager read), so that a vision user loads the frames' intrinsics as those of a
// real camera. The pinhole has no distortion and is its own rectified camera. covsim adds the
// clip planes, the depth PNGs' units and the camera's mount on the robot; ROS's readers
// ignore keys they do not know.
#pragma once

#include <Eigen/Core>
#include <filesystem>
#include <string>

#include "covsim/core/camera.hpp"

namespace covsim {

/// What write_depth_png's 16-bit depth PNGs hold (src/io/png.hpp): millimetres along the
/// optical axis, 0 where nothing was seen, clamped at 65535.
inline constexpr double kDepthScaleM = 0.001;  ///< metres per depth PNG unit
inline constexpr int kDepthNoReturn = 0;       ///< the value of pixels that saw nothing
inline constexpr double kDepthMaxM = 65.535;   ///< the largest depth a PNG holds, m

/// The rotation from the camera's optical frame (X right, Y down, Z along the optical axis:
/// ROS's `_optical` frame) to the robot's body frame (x forward, y left, z up): its columns are
/// X, Y and Z in the body frame, so p_body = mount + R p_optical. `pitch` in rad, positive
/// looks down (CameraSpec::pitch).
Eigen::Matrix3d body_from_optical(double pitch);

/// The YAML text: image_width, image_height, camera_name, camera_matrix (K), distortion_model
/// plumb_bob with zero coefficients, rectification_matrix (identity), projection_matrix
/// (K | 0), then near_plane_m, far_plane_m, depth_scale_m, depth_no_return, depth_max_m and
/// mount (x_m, y_m, z_m in the body frame, pitch_rad, body_from_optical as a 3 x 3 row-major
/// matrix). K is camera_intrinsics(cam, alpha, far_plane).
std::string camera_info_yaml(const std::string& camera_name, const CameraSpec& cam, double alpha,
                             double far_plane);

/// Writes camera_info_yaml to `file` whole (a temporary sibling renamed into place), creating
/// its folder. Throws std::runtime_error naming the file when it cannot.
void write_camera_info(const std::filesystem::path& file, const std::string& camera_name,
                       const CameraSpec& cam, double alpha, double far_plane);

}  // namespace covsim
