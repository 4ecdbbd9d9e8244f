// Off-screen rendering: camera geometry and the body-id image against the pinhole model, golden
// images, the overview's ground against its image, multisampling, failure paths and
// determinism. Runs on whatever EGL offers; on Mesa's llvmpipe the output is byte-stable, a GPU
// needs the goldens' tolerance.
//
// COVSIM_UPDATE_GOLDEN=1 rewrites tests/render/golden/*.png from this machine's output.
#include "covsim/render/renderer.hpp"

#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <optional>
#include <string>

#include "covsim/io/heatmap.hpp"
#include "covsim/io/mesh_loader.hpp"
#include "covsim/io/png.hpp"
#include "covsim/render/camera_math.hpp"
#include "support/files.hpp"

namespace fs = std::filesystem;
using namespace covsim;

namespace {

// With COVSIM_RENDER_TEST_CHILD=no-device this binary only tries to start a renderer and exits
// 0 when that fails with a RenderError that mentions --no-render (see NoEglVendor below). It
// runs before GoogleTest's main, in a process whose EGL has not loaded any vendor yet.
const int kChildMode = [] {
  const char* mode = std::getenv("COVSIM_RENDER_TEST_CHILD");
  if (mode == nullptr || std::string(mode) != "no-device") return 0;
  try {
    Renderer r{RenderOptions{}};
    std::printf("unexpectedly made a renderer on %s (%s)\n", r.device().c_str(),
                r.gl_renderer().c_str());
    std::fflush(stdout);
    std::_Exit(2);
  } catch (const RenderError& e) {
    std::printf("%s\n", e.what());
    std::fflush(stdout);
    std::_Exit(std::strstr(e.what(), "--no-render") != nullptr ? 0 : 3);
  } catch (const std::exception& e) {
    std::printf("not a RenderError: %s\n", e.what());
    std::fflush(stdout);
    std::_Exit(4);
  }
}();

const TriangleMesh& robot_mesh() {
  static const TriangleMesh m = load_mesh(fs::path(COVSIM_ASSET_DIR) / "robot.obj");
  return m;
}
const TriangleMesh& cylinder_mesh() {
  static const TriangleMesh m = load_mesh(fs::path(COVSIM_ASSET_DIR) / "cylinder.obj");
  return m;
}

RenderOptions options(int cam_w, int cam_h, int ov_w, int ov_h) {
  RenderOptions o;
  o.robot_mesh = robot_mesh();
  o.obstacle_mesh = cylinder_mesh();
  o.camera.width = cam_w;
  o.camera.height = cam_h;
  o.overview_width = ov_w;
  o.overview_height = ov_h;
  return o;
}

std::size_t px(const BgrImage& img, int col, int row) {
  return (static_cast<std::size_t>(row) * static_cast<std::size_t>(img.width) +
          static_cast<std::size_t>(col)) *
         3;
}

float depth_at(const DepthImage& d, int col, int row) {
  return d.pixels[static_cast<std::size_t>(row) * static_cast<std::size_t>(d.width) +
                  static_cast<std::size_t>(col)];
}

std::uint32_t id_at(const IdImage& ids, int col, int row) {
  return ids.pixels[static_cast<std::size_t>(row) * static_cast<std::size_t>(ids.width) +
                    static_cast<std::size_t>(col)];
}

// The mean column and the first and last rows of the pixels showing body `id`; n = 0: none.
struct Silhouette {
  int n = 0;
  double mean_col = 0;
  int top = 0, bottom = -1;
};
Silhouette silhouette(const IdImage& ids, std::uint32_t id, int row_lo = 0, int row_hi = -1) {
  Silhouette s;
  s.top = ids.height;
  if (row_hi < 0) row_hi = ids.height - 1;
  double sum = 0;
  for (int row = row_lo; row <= row_hi; ++row) {
    for (int col = 0; col < ids.width; ++col) {
      if (id_at(ids, col, row) != id) continue;
      ++s.n;
      sum += col;
      s.top = std::min(s.top, row);
      s.bottom = std::max(s.bottom, row);
    }
  }
  if (s.n > 0) s.mean_col = sum / s.n;
  return s;
}

// ------------------------------------------------------------------------------------------------
// Camera geometry: a thin marker cylinder in front of a robot at the origin heading +x.

class CameraGeometry : public ::testing::Test {
 protected:
  static constexpr int kW = 320, kH = 240;
  static constexpr double kMarkerR = 0.1, kMarkerH = 1.0;

  void SetUp() override {
    RenderOptions o = options(kW, kH, 64, 64);
    o.camera.mount_x = 0.0;             // on the robot's axis: distances are from the robot
    o.camera.mount_z = kMarkerH / 2.0;  // level with the marker's centre
    o.camera.pitch = 0.0;
    renderer_.emplace(o);
    scene_.domain = {-10, -10, 10, 10};
    scene_.robots = {Pose{0, 0, 0}};
    scene_.robot_colours = {{0.9f, 0.2f, 0.2f}};
    scene_.sensing.R = 6.0;
    scene_.sensing.alpha = kPi / 6;
  }

  void render_marker(std::optional<Eigen::Vector2d> at, BgrImage& c, DepthImage& d,
                     IdImage* ids = nullptr) {
    scene_.obstacles.clear();
    if (at) scene_.obstacles.push_back(Obstacle{*at, kMarkerR, kMarkerH});
    renderer_->robot_camera(scene_, 0, c, &d, ids);
  }
  CameraIntrinsics intrinsics() const {
    return camera_intrinsics(options(kW, kH, 64, 64).camera, scene_.sensing.alpha,
                             camera_far_plane(scene_.domain, scene_.sensing.R));
  }
  static Eigen::Vector2d polar(double phi, double dist) {
    return {dist * std::cos(phi), dist * std::sin(phi)};
  }

  std::optional<Renderer> renderer_;
  RenderScene scene_;
};

TEST_F(CameraGeometry, MarkerAppearsAtThePinholeColumnAndDepth) {
  const double alpha = scene_.sensing.alpha;
  const int row = kH / 2 - 3;  // just above the horizon: only sky and the marker
  for (double phi : {0.0, 0.25, -0.25, 0.45, -0.45}) {
    for (double dist : {2.0, 4.5}) {
      SCOPED_TRACE("phi " + std::to_string(phi) + ", d " + std::to_string(dist));
      BgrImage c;
      DepthImage d;
      render_marker(polar(phi, dist), c, d);
      ASSERT_EQ(c.width, kW);
      ASSERT_EQ(c.height, kH);
      ASSERT_EQ(d.width, kW);
      ASSERT_EQ(d.pixels.size(), static_cast<std::size_t>(kW * kH));
      double sum = 0;
      int n = 0;
      for (int col = 0; col < kW; ++col) {
        if (depth_at(d, col, row) > 0.0f) {
          sum += col + 0.5;
          ++n;
        }
      }
      ASSERT_GT(n, 0) << "marker not seen";
      const double u_measured = sum / n;
      // Positive bearing (to the robot's left) is to the left of the image's centre.
      const double u_predicted = kW / 2.0 - (kW / 2.0) * std::tan(phi) / std::tan(alpha);
      EXPECT_NEAR(u_measured, u_predicted, 1.5);
      // Width: the silhouette spans the two tangent bearings phi +- asin(r / d).
      const double b = std::asin(kMarkerR / dist);
      const double width = (kW / 2.0) * (std::tan(phi + b) - std::tan(phi - b)) / std::tan(alpha);
      EXPECT_NEAR(n, width, 2.0);
      // Depth along the optical axis of the marker's nearest point: (d - r) cos(phi), which is
      // d cos(phi) - r to within r (1 - cos phi) < 1 cm.
      const int col = std::clamp(static_cast<int>(std::floor(u_predicted)), 0, kW - 1);
      EXPECT_NEAR(depth_at(d, col, row), (dist - kMarkerR) * std::cos(phi), 0.02);
      // The marker's vertical extent: its top is at height 1, 0.5 m above the camera.
      const double v_top = kH / 2.0 - (kH / 2.0) * (0.5 / ((dist - kMarkerR) * std::cos(phi))) /
                                          (std::tan(alpha) / (static_cast<double>(kW) / kH));
      const int top_row = static_cast<int>(std::ceil(v_top)) + 1;
      ASSERT_GT(top_row, 3);
      ASSERT_LT(top_row, row);
      EXPECT_EQ(depth_at(d, col, top_row - 3), 0.0f) << "above the marker's top";
      EXPECT_GT(depth_at(d, col, top_row + 1), 0.0f) << "just below the marker's top";
    }
  }
}

TEST_F(CameraGeometry, MarkerOutsideTheConeIsNotSeen) {
  BgrImage empty, c;
  DepthImage empty_d, d;
  render_marker(std::nullopt, empty, empty_d);
  const double alpha = scene_.sensing.alpha;
  const double dist = 3.0, b = std::asin(kMarkerR / dist);

  // Just inside each side of the cone it is seen ...
  for (const Eigen::Vector2d& at :
       {polar(alpha - b - 0.02, dist), polar(-(alpha - b - 0.02), dist)}) {
    render_marker(at, c, d);
    EXPECT_NE(c.pixels, empty.pixels)
        << "marker at (" << at.x() << ", " << at.y() << ") should be seen";
  }
  // ... and just outside it is not: the image equals the empty scene's byte for byte.
  for (const Eigen::Vector2d& at :
       {polar(alpha + b + 0.01, dist), polar(-(alpha + b + 0.01), dist)}) {
    render_marker(at, c, d);
    EXPECT_EQ(c.pixels, empty.pixels)
        << "marker at (" << at.x() << ", " << at.y() << ") should not be seen";
    EXPECT_EQ(d.pixels, empty_d.pixels);
  }
  // Nothing above the horizon in the empty scene: sky, depth 0.
  for (int row = 0; row < kH / 2 - 1; ++row) {
    for (int col = 0; col < kW; ++col) ASSERT_EQ(depth_at(empty_d, col, row), 0.0f);
  }
  // Below it the ground, out to the far plane, well beyond R: the level camera 0.5 m up sees
  // the ground of row v at Z = 0.5 fy / (v - cy), or the sky where that lies beyond the far plane.
  const double far = camera_far_plane(scene_.domain, scene_.sensing.R);
  const CameraIntrinsics k = intrinsics();
  float deepest = 0.0f;
  for (int row = kH / 2; row < kH; ++row) {
    const double z = 0.5 * k.fy / (row - k.cy);
    const float got = depth_at(empty_d, kW / 2, row);
    if (z > far * 1.001) {
      EXPECT_EQ(got, 0.0f) << "row " << row << " Z " << z;
    } else if (z < far * 0.999) {
      EXPECT_NEAR(got, z, 1e-3 * z) << "row " << row;
    }
    deepest = std::max(deepest, got);
  }
  EXPECT_GT(deepest, 4 * scene_.sensing.R);
}

TEST_F(CameraGeometry, ObstacleBeyondRIsDrawnWhole) {
  // A 1 m cylinder of radius 0.5 at 2.5 R straight ahead: all of it, from the ground to its
  // top, at the rows the pinhole model gives, every pixel deeper than R.
  const double R = scene_.sensing.R, dist = 2.5 * R, r = 0.5;
  scene_.obstacles = {Obstacle{{dist, 0.0}, r, kMarkerH}};
  BgrImage c;
  DepthImage d;
  IdImage ids;
  renderer_->robot_camera(scene_, 0, c, &d, &ids);
  const Silhouette sil = silhouette(ids, obstacle_body_id(1, 0));
  ASSERT_GT(sil.n, 0) << "obstacle beyond R not drawn";
  const CameraIntrinsics k = intrinsics();
  // The camera sits level with the middle of the cylinder (0.5 m up): its top's front edge
  // at Z = dist - r, 0.5 m above the axis; its base's front edge 0.5 m below.
  const double z = dist - r;
  EXPECT_NEAR(sil.top, k.cy - k.fy * 0.5 / z, 1.5);
  EXPECT_NEAR(sil.bottom, k.cy + k.fy * 0.5 / z, 1.5);
  EXPECT_NEAR(sil.mean_col, k.cx, 0.5);
  for (int row = 0; row < kH; ++row) {
    for (int col = 0; col < kW; ++col) {
      if (id_at(ids, col, row) != obstacle_body_id(1, 0)) continue;
      ASSERT_GT(depth_at(d, col, row), R) << "col " << col << " row " << row;
      ASSERT_LT(depth_at(d, col, row), dist + r);
    }
  }
}

// The robot mesh is drawn at the robots' body radius: a robot seen broadside at 3 m spans the
// tangent bearings of a disc of robot_radius, half the columns at half the radius.
TEST(RendererRobotRadius, TheRobotMeshIsScaledToTheBodyRadius) {
  const auto columns = [](double radius) {
    RenderOptions o = options(320, 240, 64, 64);
    o.camera.mount_x = 0.0;
    o.camera.mount_z = 0.15;
    o.robot_radius = radius;
    Renderer r(o);
    RenderScene scene;
    scene.domain = {-10, -10, 10, 10};
    scene.sensing.R = 6.0;
    scene.sensing.alpha = 0.5;
    scene.robots = {Pose{0, 0, 0}, Pose{3, 0, kPi / 2}};
    DepthImage d;
    IdImage ids;
    r.robot_sensor(scene, 0, d, ids);
    int lo = ids.width, hi = -1;
    for (int row = 0; row < ids.height; ++row) {
      for (int col = 0; col < ids.width; ++col) {
        if (id_at(ids, col, row) != robot_body_id(1)) continue;
        lo = std::min(lo, col);
        hi = std::max(hi, col);
      }
    }
    return hi - lo + 1;
  };
  const int full = columns(0.0), at_04 = columns(0.4), at_02 = columns(0.2);
  const double fx = 160.0 / std::tan(0.5);
  // robot.obj reaches 0.40 m from its axis: radius 0.4 draws it as it is.
  EXPECT_NEAR(at_04, full, 1);
  EXPECT_NEAR(at_02, 2.0 * fx * std::tan(std::asin(0.2 / 3.0)), 3.0);
  EXPECT_LT(at_02, 0.6 * full);
  RenderOptions bad = options(32, 32, 32, 32);
  bad.robot_radius = -1.0;
  EXPECT_THROW(Renderer{bad}, RenderError);
}

TEST_F(CameraGeometry, IdImageShowsEachBodyAtItsPinholeColumn) {
  // A cylinder ahead to the left and another robot ahead to the right: each body's pixels
  // carry its id, centred on the column u = fx X / Z + cx of its axis.
  const Eigen::Vector2d cyl = polar(0.3, 3.0), other = polar(-0.25, 4.0);
  scene_.obstacles = {Obstacle{cyl, 0.2, kMarkerH}};
  scene_.robots.push_back(Pose{other.x(), other.y(), 1.0});
  const CameraIntrinsics k = intrinsics();
  DepthImage d;
  IdImage ids;
  renderer_->robot_sensor(scene_, 0, d, ids);
  ASSERT_EQ(ids.width, kW);
  ASSERT_EQ(ids.height, kH);
  ASSERT_EQ(ids.pixels.size(), static_cast<std::size_t>(kW * kH));
  // Optical frame of the level camera at the origin: X right (-y), Y down, Z ahead (+x).
  const auto u_of = [&](const Eigen::Vector2d& p) { return k.fx * -p.y() / p.x() + k.cx; };
  const auto v_of = [&](const Eigen::Vector2d& p, double height) {
    return k.fy * (kMarkerH / 2.0 - height) / p.x() + k.cy;
  };
  // Rows through the middle of each body: the cylinder at 0.5 m, the chassis at 0.2 m.
  const int cyl_row = static_cast<int>(std::lround(v_of(cyl, 0.5)));
  const int bot_row = static_cast<int>(std::lround(v_of(other, 0.2)));
  const Silhouette sc = silhouette(ids, obstacle_body_id(2, 0), cyl_row, cyl_row);
  const Silhouette sr = silhouette(ids, robot_body_id(1), bot_row, bot_row);
  ASSERT_GT(sc.n, 0);
  ASSERT_GT(sr.n, 0);
  EXPECT_NEAR(sc.mean_col, u_of(cyl), 1.0);
  EXPECT_NEAR(sr.mean_col, u_of(other), 1.5);
  // Its width: between the tangent bearings of a disc of radius 0.2 at 3 m.
  const double b = std::asin(0.2 / 3.0);
  EXPECT_NEAR(sc.n, k.fx * (std::tan(0.3 + b) - std::tan(0.3 - b)), 2.0);
  // Depth where the ids say cylinder: its front, about 3 m - r along the ray.
  const int col = static_cast<int>(std::lround(u_of(cyl)));
  ASSERT_EQ(id_at(ids, col, cyl_row), obstacle_body_id(2, 0));
  EXPECT_NEAR(depth_at(d, col, cyl_row), (3.0 - 0.2) * std::cos(0.3), 0.03);
  // Only ground (0) and these two bodies anywhere; sky has id 0 and depth 0.
  for (int row = 0; row < kH; ++row) {
    for (int c = 0; c < kW; ++c) {
      const std::uint32_t id = id_at(ids, c, row);
      ASSERT_TRUE(id == 0 || id == robot_body_id(1) || id == obstacle_body_id(2, 0)) << id;
      if (id != 0) {
        ASSERT_GT(depth_at(d, c, row), 0.0f);
      }
    }
  }
  EXPECT_EQ(id_at(ids, kW / 2, 2), 0u);
  EXPECT_EQ(depth_at(d, kW / 2, 2), 0.0f);
}

TEST_F(CameraGeometry, SensorDepthIsTheCameraDepth) {
  scene_.obstacles = {Obstacle{polar(0.2, 3.0), 0.3, kMarkerH},
                      Obstacle{polar(-0.1, 9.0), 0.6, 2.0}};
  scene_.robots.push_back(Pose{2.5, -0.6, 0.4});
  for (int samples : {1, 4}) {
    SCOPED_TRACE("samples " + std::to_string(samples));
    RenderOptions o = options(kW, kH, 64, 64);
    o.camera.mount_x = 0.0;
    o.camera.mount_z = kMarkerH / 2.0;
    o.samples = samples;
    Renderer r(o);
    BgrImage c;
    DepthImage camera_depth, sensor_depth;
    IdImage camera_ids, sensor_ids;
    r.robot_camera(scene_, 0, c, &camera_depth);
    r.robot_sensor(scene_, 0, sensor_depth, sensor_ids);
    ASSERT_EQ(sensor_depth.pixels.size(), camera_depth.pixels.size());
    int bodies = 0;
    for (std::size_t k = 0; k < sensor_ids.pixels.size(); ++k) {
      if (sensor_ids.pixels[k] == 0) continue;
      ++bodies;
      ASSERT_EQ(sensor_depth.pixels[k], camera_depth.pixels[k]) << "pixel " << k;
    }
    EXPECT_GT(bodies, 1000);
    EXPECT_EQ(sensor_depth.pixels, camera_depth.pixels) << "the ground and sky too";
    r.robot_camera(scene_, 0, c, nullptr, &camera_ids);
    EXPECT_EQ(camera_ids.pixels, sensor_ids.pixels);
  }
}

TEST_F(CameraGeometry, OwnBodyDoesNotBlockTheCameraButOthersDo) {
  // With the default mount the camera sits inside the robot's camera box: still a clear view.
  RenderOptions o = options(kW, kH, 64, 64);
  Renderer r(o);
  BgrImage alone, with_other;
  DepthImage d;
  r.robot_camera(scene_, 0, alone, &d);
  for (int row = 0; row < kH / 2 - 1; ++row) ASSERT_EQ(depth_at(d, kW / 2, row), 0.0f);
  // A second robot 2 m ahead shows up in the centre, in its colour (red dominant).
  scene_.robots.push_back(Pose{2.3, 0.0, kPi / 2});
  scene_.robot_colours.push_back({0.9f, 0.1f, 0.1f});
  IdImage ids;
  r.robot_camera(scene_, 0, with_other, &d, &ids);
  const int row = kH / 2 + 20;  // below the horizon: the other robot's chassis
  EXPECT_NEAR(depth_at(d, kW / 2, row), 2.3 - 0.4 - 0.3, 0.03);  // its front, seen from the mount
  EXPECT_EQ(id_at(ids, kW / 2, row), robot_body_id(1));
  const std::size_t i = px(with_other, kW / 2, row);
  // Its side turned from the sun, in shade but red: R well above G and B.
  EXPECT_GT(with_other.pixels[i + 2], with_other.pixels[i + 1] + 50);
  EXPECT_GT(with_other.pixels[i + 2], with_other.pixels[i + 0] + 50);
  // Each robot's own body is missing from its own id image, however close the others stand.
  scene_.robots.push_back(Pose{-1.5, 0.0, 0.0});  // behind robot 0, looking at its back
  for (std::size_t k = 0; k < scene_.robots.size(); ++k) {
    r.robot_sensor(scene_, k, d, ids);
    EXPECT_EQ(std::count(ids.pixels.begin(), ids.pixels.end(), robot_body_id(k)), 0) << k;
  }
  EXPECT_GT(std::count(ids.pixels.begin(), ids.pixels.end(), robot_body_id(0)), 100)
      << "robot 2 sees robot 0";
}

// ------------------------------------------------------------------------------------------------
// Golden images

struct GoldenScene {
  BgrImage checker, own;
  RenderScene scene;

  GoldenScene() {
    scene.domain = {0, 0, 10, 8};
    scene.robots = {Pose{3.0, 3.0, 0.3}, Pose{6.5, 4.5, 2.6}};
    scene.robot_colours = {{0.12f, 0.47f, 0.71f}, {0.84f, 0.15f, 0.16f}};
    // Robot 0 (at 3, 3 heading 0.3) sees the first inside R, the second beyond it.
    scene.obstacles = {Obstacle{{5.5, 3.2}, 0.5, 1.2}, Obstacle{{9.2, 6.0}, 0.4, 1.5}};
    scene.sensing.R = 6.0;
    scene.sensing.alpha = kPi / 6;
    scene.waypoints = {{8.5, 6.5}};
    const int nx = 20, ny = 16;  // 0.5 m cells
    checker = {nx, ny, std::vector<std::uint8_t>(nx * ny * 3)};
    own = {nx, ny, std::vector<std::uint8_t>(nx * ny * 3)};
    for (int r = 0; r < ny; ++r) {
      for (int c = 0; c < nx; ++c) {
        const std::size_t i = (static_cast<std::size_t>(r) * nx + static_cast<std::size_t>(c)) * 3;
        const bool dark = ((r / 4) + (c / 4)) % 2 == 0;  // 2 m squares: the 1 m grid shows
        const std::array<std::uint8_t, 3> a = dark ? std::array<std::uint8_t, 3>{120, 60, 30}
                                                   : std::array<std::uint8_t, 3>{200, 220, 230};
        std::copy(a.begin(), a.end(), checker.pixels.begin() + static_cast<std::ptrdiff_t>(i));
        // The robots' own map: a gradient from green (left) to magenta (right).
        own.pixels[i + 0] = static_cast<std::uint8_t>(40 + 10 * c);
        own.pixels[i + 1] = static_cast<std::uint8_t>(230 - 10 * c);
        own.pixels[i + 2] = static_cast<std::uint8_t>(40 + 10 * c);
      }
    }
    scene.overview_ground = &checker;
    scene.robot_ground = {nullptr, &own};  // robot 0: none, falls back
  }
};

fs::path golden_path(const std::string& name) {
  return fs::path(COVSIM_TEST_DIR) / "render" / "golden" / name;
}

void write_png(const fs::path& file, const BgrImage& img) {
  const fs::path dir = fresh_temp_dir("golden");
  {
    PngSequence seq(dir);
    seq.write(img);
  }
  fs::create_directories(file.parent_path());
  fs::copy_file(dir / "000000.png", file, fs::copy_options::overwrite_existing);
  fs::remove_all(dir);
}

void expect_golden(const BgrImage& img, const std::string& name) {
  const fs::path file = golden_path(name);
  const char* update = std::getenv("COVSIM_UPDATE_GOLDEN");
  if (update != nullptr && std::string(update) == "1") {
    write_png(file, img);
    std::printf("wrote %s\n", file.string().c_str());
    return;
  }
  BgrImage g;
  ASSERT_NO_THROW(g = read_image_bgr(file))
      << "missing golden " << file << " (COVSIM_UPDATE_GOLDEN=1 writes it)";
  ASSERT_EQ(g.width, img.width);
  ASSERT_EQ(g.height, img.height);
  ASSERT_EQ(g.pixels.size(), img.pixels.size());
  int max_diff = 0;
  double sum = 0;
  for (std::size_t i = 0; i < g.pixels.size(); ++i) {
    const int diff = std::abs(static_cast<int>(g.pixels[i]) - static_cast<int>(img.pixels[i]));
    max_diff = std::max(max_diff, diff);
    sum += diff;
  }
  const double mean = sum / static_cast<double>(g.pixels.size());
  // Mesa's llvmpipe reproduces the goldens exactly; a GPU rasterises edges a little differently.
  const bool ok = max_diff <= 8 && mean <= 0.5;
  EXPECT_TRUE(ok) << name << ": max per-channel difference " << max_diff << " (limit 8), mean "
                  << mean << " (limit 0.5)";
  if (!ok) {
    const fs::path actual = fs::temp_directory_path() / ("covsim_actual_" + name);
    write_png(actual, img);
    std::printf("actual image written to %s\n", actual.string().c_str());
  }
}

TEST(RendererGolden, RobotCamerasAndOverview) {
  GoldenScene g;
  RenderOptions o = options(160, 120, 128, 128);
  o.camera.pitch = 0.15;
  Renderer r(o);
  BgrImage c0, c1, ov;
  r.robot_camera(g.scene, 0, c0, nullptr);
  r.robot_camera(g.scene, 1, c1, nullptr);
  r.overview(g.scene, ov);
  ASSERT_EQ(ov.width, 128);
  ASSERT_EQ(ov.height, 128);
  expect_golden(c0, "camera_robot0.png");
  expect_golden(c1, "camera_robot1_own_ground.png");
  expect_golden(ov, "overview.png");
}

// ------------------------------------------------------------------------------------------------
// The overview: ground image, orientation, footprints

// Pixels of ground points in the overview, through the renderer's own window onto D.
struct OverviewFrame {
  render::OverviewWindow w;
  OverviewFrame(const Domain& d, int width, int height)
      : w(render::overview_window(d, width, height)) {}
  int col(double x) const {
    return static_cast<int>(std::floor((x - w.left()) / w.metres_per_pixel));
  }
  int row(double y) const {
    return static_cast<int>(std::floor((w.top() - y) / w.metres_per_pixel));
  }
};

TEST(RendererOverview, GroundShowsTheImageRightWayUp) {
  // 4 x 3 blocks of distinct colours, each block 5 x 5 cells; row 0 of the image is the top.
  const int bx = 4, by = 3, cells = 5, nx = bx * cells, ny = by * cells;
  BgrImage img{nx, ny, std::vector<std::uint8_t>(nx * ny * 3)};
  auto block_colour = [](int i, int j) {  // block column i (from the left), row j (from the top)
    return std::array<std::uint8_t, 3>{static_cast<std::uint8_t>(30 + 60 * i),
                                       static_cast<std::uint8_t>(40 + 90 * j),
                                       static_cast<std::uint8_t>(200 - 20 * i - 50 * j)};
  };
  for (int r = 0; r < ny; ++r) {
    for (int c = 0; c < nx; ++c) {
      const auto b = block_colour(c / cells, r / cells);
      std::copy(b.begin(), b.end(),
                img.pixels.begin() + (static_cast<std::ptrdiff_t>(r) * nx + c) * 3);
    }
  }
  RenderScene s;
  s.domain = {-2, 1, 10, 10};  // 12 m x 9 m: 3 m blocks
  s.overview_ground = &img;
  s.robots = {Pose{-1.5, 9.5, -0.5}};  // in the top-left block's corner, away from its centre
  s.robot_colours = {{1, 1, 1}};
  s.sensing.R = 1.0;
  Renderer r(options(32, 32, 240, 180));
  BgrImage ov;
  r.overview(s, ov);
  ASSERT_EQ(ov.width, 240);
  ASSERT_EQ(ov.height, 180);
  const OverviewFrame f(s.domain, 240, 180);
  for (int j = 0; j < by; ++j) {
    for (int i = 0; i < bx; ++i) {
      const double x = s.domain.xmin + 3.0 * i + 1.5, y = s.domain.ymax - 3.0 * j - 1.5;
      const auto want = block_colour(i, j);
      for (int dy = -3; dy <= 3; dy += 3) {
        for (int dx = -3; dx <= 3; dx += 3) {
          const std::size_t k = px(ov, f.col(x) + dx, f.row(y) + dy);
          for (int ch = 0; ch < 3; ++ch) {
            EXPECT_NEAR(ov.pixels[k + ch], want[ch], 1)
                << "block (" << i << ", " << j << ") channel " << ch;
          }
        }
      }
    }
  }
  // Outside D: the darker ground, well below the mid grey of plain ground.
  const std::size_t out = px(ov, 1, 1);
  EXPECT_LT(ov.pixels[out], 80);
  EXPECT_EQ(ov.pixels[out], ov.pixels[out + 1]);
}

TEST(RendererOverview, RobotsFootprintsAndWaypointsWhereTheyBelong) {
  RenderScene s;
  s.domain = {0, 0, 12, 9};
  s.robots = {Pose{2, 7, 0}};
  s.robot_colours = {{0.1f, 0.9f, 0.1f}};
  s.obstacles = {Obstacle{{9, 2}, 0.8, 1.0}};
  s.waypoints = {{3, 2}};
  s.sensing.R = 6.0;
  s.sensing.alpha = kPi / 6;
  Renderer r(options(32, 32, 240, 180));
  BgrImage ov;
  r.overview(s, ov);
  const OverviewFrame f(s.domain, 240, 180);
  auto at = [&](double x, double y) { return px(ov, f.col(x), f.row(y)); };
  // The robot (green chassis) at (2, 7): the upper left, not the lower left.
  const std::size_t rb = at(1.85, 7.0);
  EXPECT_GT(ov.pixels[rb + 1], ov.pixels[rb + 2] + 80);
  const std::size_t mirror = at(1.85, 2.0);
  EXPECT_EQ(ov.pixels[mirror + 1], ov.pixels[mirror + 2])
      << "plain grey where the robot's mirror image would be";
  // The footprint's arc crosses the axis at (2 + R, 7), its edges run at +-alpha: white there.
  for (const Eigen::Vector2d& p :
       {Eigen::Vector2d(8.0, 7.0),
        Eigen::Vector2d(2 + 3 * std::cos(kPi / 6), 7 + 3 * std::sin(kPi / 6)),
        Eigen::Vector2d(2 + 3 * std::cos(kPi / 6), 7 - 3 * std::sin(kPi / 6))}) {
    const std::size_t k = at(p.x(), p.y());
    for (int ch = 0; ch < 3; ++ch)
      EXPECT_EQ(ov.pixels[k + ch], 255) << "footprint at (" << p.x() << ", " << p.y() << ")";
  }
  // Inside the footprint, off its outline: plain ground.
  const std::size_t inside = at(5.0, 7.0);
  EXPECT_NEAR(ov.pixels[inside], 128, 1);
  // The obstacle's top (lit grey-brown: red > blue) at (9, 2).
  const std::size_t ob = at(9.0, 2.0);
  EXPECT_GT(ov.pixels[ob + 2], ov.pixels[ob] + 20);
  // The waypoint at (3, 2): a black cross through its centre.
  const std::size_t wp = at(3.0, 2.0);
  for (int ch = 0; ch < 3; ++ch) EXPECT_LT(ov.pixels[wp + ch], 10);
}

// ------------------------------------------------------------------------------------------------
// Failure paths

std::string self_exe() {
  char buf[4096];
  const ssize_t n = ::readlink("/proc/self/exe", buf, sizeof buf - 1);
  if (n <= 0) return {};
  buf[n] = '\0';
  return buf;
}

TEST(RendererFailure, NoEglVendorSaysRunWithNoRender) {
  // GLVND reads its vendor list once per process: hide it from a fresh child of this binary.
  const std::string exe = self_exe();
  ASSERT_FALSE(exe.empty());
  const std::string cmd =
      "env -u COVSIM_EGL_DEVICE __EGL_VENDOR_LIBRARY_FILENAMES=/nonexistent.json "
      "__EGL_VENDOR_LIBRARY_DIRS=/nonexistent COVSIM_RENDER_TEST_CHILD=no-device '" +
      exe + "' 2>&1";
  FILE* p = ::popen(cmd.c_str(), "r");
  ASSERT_NE(p, nullptr);
  std::string out;
  char buf[512];
  while (std::fgets(buf, sizeof buf, p) != nullptr) out += buf;
  const int status = ::pclose(p);
  ASSERT_TRUE(WIFEXITED(status)) << out;
  EXPECT_EQ(WEXITSTATUS(status), 0) << out;
  EXPECT_NE(out.find("--no-render"), std::string::npos) << out;
  EXPECT_NE(out.find("surfaceless"), std::string::npos) << "the message lists what was tried:\n"
                                                        << out;
}

TEST(RendererFailure, BadDeviceIndexIsNamed) {
  RenderOptions o = options(32, 32, 32, 32);
  o.device = 99;
  try {
    Renderer r(o);
    FAIL() << "made a renderer on device 99";
  } catch (const RenderError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("EGL device 99"), std::string::npos) << m;
    EXPECT_NE(m.find("exist"), std::string::npos) << "says how many there are: " << m;
  }
}

TEST(RendererFailure, BadDeviceFromTheEnvironmentIsNamed) {
  const char* old = std::getenv("COVSIM_EGL_DEVICE");
  const std::optional<std::string> saved = old ? std::optional<std::string>(old) : std::nullopt;
  for (const char* value : {"99", "gpu"}) {
    ::setenv("COVSIM_EGL_DEVICE", value, 1);
    try {
      Renderer r(options(32, 32, 32, 32));
      ADD_FAILURE() << "made a renderer with COVSIM_EGL_DEVICE=" << value;
    } catch (const RenderError& e) {
      const std::string m = e.what();
      EXPECT_NE(m.find("COVSIM_EGL_DEVICE"), std::string::npos) << m;
      EXPECT_NE(m.find(value), std::string::npos) << m;
    }
  }
  if (saved)
    ::setenv("COVSIM_EGL_DEVICE", saved->c_str(), 1);
  else
    ::unsetenv("COVSIM_EGL_DEVICE");
}

TEST(RendererFailure, BadResolutionNamesTheSetting) {
  struct Case {
    int cw, ch, ow, oh;
    const char* says;
  };
  for (const Case& c : {Case{0, 240, 500, 500, "camera.width = 0: must be in [16, 8192]"},
                        Case{320, 8193, 500, 500, "camera.height = 8193: must be in [16, 8192]"},
                        Case{320, 240, 15, 500, "overview_width = 15"},
                        Case{320, 240, 500, -3, "overview_height = -3"}}) {
    try {
      Renderer r(options(c.cw, c.ch, c.ow, c.oh));
      ADD_FAILURE() << "accepted " << c.says;
    } catch (const RenderError& e) {
      EXPECT_NE(std::string(e.what()).find(c.says), std::string::npos) << e.what();
    }
  }
}

TEST(RendererFailure, BadSamplesAreNamed) {
  for (int n : {17, -4}) {
    RenderOptions o = options(32, 32, 32, 32);
    o.samples = n;
    try {
      Renderer r(o);
      ADD_FAILURE() << "accepted samples = " << n;
    } catch (const RenderError& e) {
      EXPECT_NE(
          std::string(e.what()).find("samples = " + std::to_string(n) + ": must be in [0, 16]"),
          std::string::npos)
          << e.what();
    }
  }
}

TEST(RendererSamples, ClampedToTheDeviceAndReported) {
  for (int n : {1, 2, 4, 16}) {
    RenderOptions o = options(32, 32, 32, 32);
    o.samples = n;
    Renderer r(o);
    EXPECT_GE(r.samples(), 1) << n;
    EXPECT_LE(r.samples(), n == 1 ? 1 : 16) << n;
    if (n == 1) {
      EXPECT_EQ(r.samples(), 1);
    }
  }
  // 0 chooses by device: no multisampling on a software rasteriser, 4 on a GPU (if it has 4).
  RenderOptions o = options(32, 32, 32, 32);
  o.samples = 0;
  Renderer r(o);
  const std::string name = r.gl_renderer();
  if (name.find("llvmpipe") != std::string::npos || name.find("softpipe") != std::string::npos) {
    EXPECT_EQ(r.samples(), 1) << name;
  } else {
    EXPECT_GE(r.samples(), 1) << name;
  }
}

TEST(RendererSamples, MultisamplingBlendsEdgesOnly) {
  // A robot camera at 1 and 4 samples: pixels whose 3 x 3 neighbourhood shows one body (or
  // only ground and sky) barely change, edge pixels do; the 4-sample image has colours
  // between a body's and its background's that the 1-sample one lacks.
  GoldenScene g;
  BgrImage one, four;
  IdImage ids;
  DepthImage d;
  for (int n : {1, 4}) {
    RenderOptions o = options(160, 120, 32, 32);
    o.samples = n;
    Renderer r(o);
    if (n > 1 && r.samples() == 1) GTEST_SKIP() << "no multisampling on " << r.gl_renderer();
    r.robot_camera(g.scene, 0, n == 1 ? one : four, &d, &ids);
  }
  ASSERT_EQ(one.pixels.size(), four.pixels.size());
  int interior_changed = 0, edge_changed = 0, interior = 0;
  for (int row = 1; row < ids.height - 1; ++row) {
    for (int col = 1; col < ids.width - 1; ++col) {
      bool uniform = true;
      for (int dr = -1; dr <= 1; ++dr) {
        for (int dc = -1; dc <= 1; ++dc)
          uniform &= id_at(ids, col + dc, row + dr) == id_at(ids, col, row);
      }
      const std::size_t k = px(one, col, row);
      int diff = 0;
      for (int ch = 0; ch < 3; ++ch)
        diff = std::max(diff, std::abs(one.pixels[k + ch] - four.pixels[k + ch]));
      if (uniform && id_at(ids, col, row) != 0) {
        ++interior;
        interior_changed += diff > 8;
      } else if (!uniform) {
        edge_changed += diff > 8;
      }
    }
  }
  EXPECT_GT(interior, 500);
  EXPECT_LT(interior_changed, interior / 50) << "multisampling changed the inside of bodies";
  EXPECT_GT(edge_changed, 20) << "multisampling left the bodies' edges as they were";
}

TEST(RendererFailure, BadFrameInputsAreNamed) {
  Renderer r(options(32, 32, 32, 32));
  GoldenScene g;
  BgrImage c;
  EXPECT_THROW(r.robot_camera(g.scene, 2, c, nullptr), RenderError);
  DepthImage d;
  IdImage ids;
  try {
    r.robot_sensor(g.scene, 2, d, ids);
    ADD_FAILURE() << "robot_sensor accepted robot 2 of 2";
  } catch (const RenderError& e) {
    EXPECT_NE(std::string(e.what()).find("robot_sensor: robot 2 of 2"), std::string::npos)
        << e.what();
  }
  const BgrImage short_image{20, 16, std::vector<std::uint8_t>(10)};
  RenderScene s = g.scene;
  s.overview_ground = &short_image;
  try {
    r.overview(s, c);
    ADD_FAILURE() << "accepted a 10-byte ground image";
  } catch (const RenderError& e) {
    EXPECT_NE(std::string(e.what()).find("overview_ground"), std::string::npos) << e.what();
  }
}

// ------------------------------------------------------------------------------------------------
// Determinism, device

TEST(RendererDeterminism, SameSceneSameBytes) {
  GoldenScene g;
  RenderOptions o = options(160, 120, 128, 128);
  o.samples = 4;
  BgrImage a, b, c, ov_a, ov_b;
  DepthImage da, db;
  IdImage ia, ib;
  {
    Renderer r(o);
    r.robot_camera(g.scene, 0, a, &da, &ia);
    r.overview(g.scene, ov_a);
    r.robot_camera(g.scene, 1, c, nullptr);  // something else in between
    r.robot_sensor(g.scene, 1, db, ib);
    r.robot_camera(g.scene, 0, b, &db, &ib);
    r.overview(g.scene, ov_b);
    EXPECT_EQ(a.pixels, b.pixels);
    EXPECT_EQ(da.pixels, db.pixels);
    EXPECT_EQ(ia.pixels, ib.pixels);
    EXPECT_EQ(ov_a.pixels, ov_b.pixels);
  }
  Renderer fresh(o);  // and from a fresh context, two renderers alive at once
  Renderer other(o);
  fresh.robot_camera(g.scene, 0, b, nullptr);
  other.overview(g.scene, ov_b);
  EXPECT_EQ(a.pixels, b.pixels);
  EXPECT_EQ(ov_a.pixels, ov_b.pixels);
}

TEST(RendererInfo, ReportsDeviceAndRenderer) {
  Renderer r(options(32, 32, 32, 32));
  EXPECT_FALSE(r.device().empty());
  EXPECT_FALSE(r.gl_renderer().empty());
  std::printf("device: %s\nGL_RENDERER: %s\n", r.device().c_str(), r.gl_renderer().c_str());
  RecordProperty("device", r.device());
  RecordProperty("gl_renderer", r.gl_renderer());
}

}  // namespace
