// The camera's ROS CameraInfo YAML: read back with yaml-cpp it holds camera_intrinsics, and a
// world point taken through its mount, body_from_optical and K lands on the pixel where the
// renderer's view and projection matrices put it.
#include "covsim/io/camera_info.hpp"

#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <Eigen/Geometry>
#include <cmath>
#include <filesystem>
#include <string>
#include <vector>

#include "covsim/render/camera_math.hpp"
#include "support/files.hpp"

namespace covsim {
namespace {

namespace fs = std::filesystem;

std::vector<double> data_of(const YAML::Node& m, int rows, int cols) {
  EXPECT_EQ(m["rows"].as<int>(), rows);
  EXPECT_EQ(m["cols"].as<int>(), cols);
  return m["data"].as<std::vector<double>>();
}

CameraSpec tilted_camera() {
  CameraSpec cam;
  cam.width = 320;
  cam.height = 240;
  cam.mount_x = 0.3;
  cam.mount_z = 0.35;
  cam.pitch = 0.2;
  cam.near_plane = 0.05;
  return cam;
}

TEST(CameraInfo, ReadsBackAsRosCameraInfoWithTheIntrinsics) {
  const CameraSpec cam = tilted_camera();
  const double alpha = 0.6, far = 80.0;
  const CameraIntrinsics k = camera_intrinsics(cam, alpha, far);
  const YAML::Node y = YAML::Load(camera_info_yaml("robot_3", cam, alpha, far));
  EXPECT_EQ(y["image_width"].as<int>(), 320);
  EXPECT_EQ(y["image_height"].as<int>(), 240);
  EXPECT_EQ(y["camera_name"].as<std::string>(), "robot_3");
  EXPECT_EQ(data_of(y["camera_matrix"], 3, 3),
            (std::vector<double>{k.fx, 0, k.cx, 0, k.fy, k.cy, 0, 0, 1}));
  EXPECT_EQ(y["distortion_model"].as<std::string>(), "plumb_bob");
  EXPECT_EQ(data_of(y["distortion_coefficients"], 1, 5), std::vector<double>(5, 0.0));
  EXPECT_EQ(data_of(y["rectification_matrix"], 3, 3),
            (std::vector<double>{1, 0, 0, 0, 1, 0, 0, 0, 1}));
  EXPECT_EQ(data_of(y["projection_matrix"], 3, 4),
            (std::vector<double>{k.fx, 0, k.cx, 0, 0, k.fy, k.cy, 0, 0, 0, 1, 0}));
  EXPECT_EQ(y["near_plane_m"].as<double>(), 0.05);
  EXPECT_EQ(y["far_plane_m"].as<double>(), 80.0);
  EXPECT_EQ(y["depth_scale_m"].as<double>(), 0.001);
  EXPECT_EQ(y["depth_no_return"].as<int>(), 0);
  EXPECT_EQ(y["depth_max_m"].as<double>(), 65.535);
  EXPECT_EQ(y["mount"]["x_m"].as<double>(), 0.3);
  EXPECT_EQ(y["mount"]["y_m"].as<double>(), 0.0);
  EXPECT_EQ(y["mount"]["z_m"].as<double>(), 0.35);
  EXPECT_EQ(y["mount"]["pitch_rad"].as<double>(), 0.2);
  const std::vector<double> r = data_of(y["mount"]["body_from_optical"], 3, 3);
  const Eigen::Matrix3d want = body_from_optical(0.2);
  for (int i = 0; i < 9; ++i) EXPECT_EQ(r[static_cast<std::size_t>(i)], want(i / 3, i % 3)) << i;
}

TEST(CameraInfo, BodyFromOpticalIsARotationLookingAlongThePitchedHeading) {
  const Eigen::Matrix3d r = body_from_optical(0.3);
  EXPECT_NEAR((r.transpose() * r - Eigen::Matrix3d::Identity()).norm(), 0.0, 1e-15);
  EXPECT_NEAR(r.determinant(), 1.0, 1e-15);
  EXPECT_TRUE(r.col(2).isApprox(Eigen::Vector3d(std::cos(0.3), 0, -std::sin(0.3))));  // Z
  EXPECT_TRUE(r.col(0).isApprox(Eigen::Vector3d(0, -1, 0)));                          // X right
  EXPECT_LT(r.col(1).z(), 0.0) << "Y points down";
}

TEST(CameraInfo, KProjectsWorldPointsWhereTheRendererDoes) {
  const CameraSpec cam = tilted_camera();
  const double alpha = 0.6, far = 80.0;
  const YAML::Node y = YAML::Load(camera_info_yaml("robot_0", cam, alpha, far));
  const std::vector<double> kd = y["camera_matrix"]["data"].as<std::vector<double>>();
  const std::vector<double> rd = y["mount"]["body_from_optical"]["data"].as<std::vector<double>>();
  Eigen::Matrix3d K, R;
  for (int i = 0; i < 9; ++i) {
    K(i / 3, i % 3) = kd[static_cast<std::size_t>(i)];
    R(i / 3, i % 3) = rd[static_cast<std::size_t>(i)];
  }
  const Eigen::Vector3d mount(y["mount"]["x_m"].as<double>(), y["mount"]["y_m"].as<double>(),
                              y["mount"]["z_m"].as<double>());
  const Pose pose{2.0, -1.0, 0.7};
  const Eigen::Matrix4d pv =
      render::robot_camera_projection(cam, alpha, far) * render::robot_camera_view(pose, cam);
  const Eigen::Matrix3d world_from_body =
      Eigen::AngleAxisd(pose.theta, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  const Eigen::Vector3d body_origin(pose.x, pose.y, 0.0);
  int seen = 0;
  for (double ahead : {1.0, 3.0, 9.0}) {
    for (double side : {-2.0, 0.0, 1.5}) {
      for (double z : {0.0, 0.4, 1.2}) {
        const Eigen::Vector3d p_body(ahead, side, z);
        const Eigen::Vector3d w = body_origin + world_from_body * p_body;
        // The renderer: clip space, then window pixels with row 0 at the top and pixel centres
        // at integer (u, v).
        const Eigen::Vector4d clip = pv * Eigen::Vector4d(w.x(), w.y(), w.z(), 1.0);
        const double nx = clip.x() / clip.w(), ny = clip.y() / clip.w();
        const double u_gl = (nx + 1.0) / 2.0 * cam.width - 0.5;
        const double v_gl = (1.0 - ny) / 2.0 * cam.height - 0.5;
        // The YAML: p_optical = R^T (p_body - mount), then K.
        const Eigen::Vector3d p_opt = R.transpose() * (p_body - mount);
        ASSERT_GT(p_opt.z(), 0.0);
        const Eigen::Vector3d uvw = K * p_opt;
        EXPECT_NEAR(uvw.x() / uvw.z(), u_gl, 1e-9) << ahead << " " << side << " " << z;
        EXPECT_NEAR(uvw.y() / uvw.z(), v_gl, 1e-9) << ahead << " " << side << " " << z;
        // The depth PNGs hold Z: the renderer's eye depth is -z_eye.
        const Eigen::Vector4d eye =
            render::robot_camera_view(pose, cam) * Eigen::Vector4d(w.x(), w.y(), w.z(), 1.0);
        EXPECT_NEAR(p_opt.z(), -eye.z(), 1e-12);
        if (u_gl >= 0 && u_gl < cam.width && v_gl >= 0 && v_gl < cam.height) ++seen;
      }
    }
  }
  EXPECT_GE(seen, 10) << "most points are in the image, so the check means something";
}

TEST(CameraInfo, WriteCreatesTheFolderAndTheFile) {
  const fs::path dir = fresh_temp_dir("camera_info");
  const fs::path file = dir / "robot_1" / "camera_info.yaml";
  write_camera_info(file, "robot_1", tilted_camera(), 0.6, 80.0);
  const YAML::Node y = YAML::LoadFile(file.string());
  EXPECT_EQ(y["camera_name"].as<std::string>(), "robot_1");
  EXPECT_EQ(std::distance(fs::directory_iterator(dir / "robot_1"), fs::directory_iterator()), 1)
      << "no temporary file left";
  fs::remove_all(dir);
}

}  // namespace
}  // namespace covsim
