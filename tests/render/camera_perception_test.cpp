// Camera perception in the loop: detections from the renderer's depth and id images against
// the poses they were rendered from, the strategy fed by them in a run, and the refusal of
// perception without rendering.
#include "covsim/app/camera_perception.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>

#include "covsim/app/cli.hpp"
#include "covsim/app/render_options.hpp"
#include "covsim/app/run.hpp"
#include "covsim/app/simulation.hpp"
#include "covsim/core/statistics.hpp"
#include "support/files.hpp"

namespace covsim {
namespace {

namespace fs = std::filesystem;

// The obstacle course's sensing and avoidance (R = R_d = 6, r = 3, alpha = pi/6) and five of
// its cylinders in a 14 x 14 m domain, so that robots placed at random see each other; the
// paper's switching strategy under the safety layer, so that what a robot perceives decides.
std::string scene_text(const std::vector<Pose>& robots, double side = 14.0, bool obstacles = true) {
  std::ostringstream y;
  y.precision(17);
  y << "name: perception_test\nseed: 1\nmode: safe\nworld: kinematic\n"
    << "domain: {min: [0, 0], max: [" << side << ", 14]}\ngrid: {resolution: 0.05}\n"
    << "time: {dt: 0.01, duration: 1}\nstop_when_covered: false\n"
    << "sensing: {range: 6, half_angle: 0.5235987755982988}\n"
    << "avoidance: {r: 3, detection_radius: 6, beta: 0.2617993877991494, perception: camera,\n"
       "            safe_guard: strategy}\n"
    << "supervisor: {enabled: false}\n"
    << "robots:\n  body_radius: 0.4\n  poses:\n";
  for (const Pose& p : robots) y << "    - [" << p.x << ", " << p.y << ", " << p.theta << "]\n";
  y << (obstacles ? "obstacles:\n" : "obstacles: []\n");
  if (obstacles)
    y << "  - {centre: [3.5, 3.5], radius: 1.0, height: 1.0}\n"
      << "  - {centre: [10, 3], radius: 0.5, height: 0.8}\n"
      << "  - {centre: [7, 7], radius: 1.5, height: 1.5}\n"
      << "  - {centre: [3, 10.5], radius: 0.6, height: 0.8}\n"
      << "  - {centre: [10.5, 10.5], radius: 1.2, height: 1.0}\n";
  y << "render: {video: false}\n"
    << "outputs: {plots: false, robot_heatmaps: false, heatmap_times: []}\n";
  return y.str();
}

// n robots at uniform random poses, at least 1.2 m from each other and 0.6 m from the
// cylinders' surfaces and D's edges.
std::vector<Pose> random_poses(std::mt19937& rng, int n) {
  const std::vector<std::pair<Eigen::Vector2d, double>> cyl = {
      {{3.5, 3.5}, 1.0}, {{10, 3}, 0.5}, {{7, 7}, 1.5}, {{3, 10.5}, 0.6}, {{10.5, 10.5}, 1.2}};
  std::uniform_real_distribution<double> xy(0.6, 13.4), th(-kPi, kPi);
  std::vector<Pose> out;
  while (static_cast<int>(out.size()) < n) {
    const Pose p{xy(rng), xy(rng), th(rng)};
    bool ok = true;
    for (const auto& [c, r] : cyl) ok = ok && (p.position() - c).norm() > r + 0.6;
    for (const Pose& q : out) ok = ok && (p.position() - q.position()).norm() > 1.2;
    if (ok) out.push_back(p);
  }
  return out;
}

TEST(CameraPerception, DetectionsMatchThePosesTheyWereRenderedFrom) {
  std::mt19937 rng(7);
  PerceptionScore total;
  std::int64_t frames = 0;
  for (int trial = 0; trial < 12; ++trial) {
    const Scene s = load_scene_text(scene_text(random_poses(rng, 8)), "perception_test");
    CameraPerception cam(s, open_renderer(s, false, std::nullopt));
    const std::vector<Eigen::Vector2d> still(s.robots.size(), Eigen::Vector2d::Zero());
    ASSERT_TRUE(cam.update(0.0, s.robots, still));
    // Held until the next frame, 1 / perception_rate later.
    EXPECT_FALSE(cam.update(0.5 / s.perception_rate, s.robots, still));
    frames += cam.frames();
    const PerceptionScore& p = cam.score();
    total.truth_in_view += p.truth_in_view;
    total.found += p.found;
    total.truth_unoccluded += p.truth_unoccluded;
    total.unoccluded_found += p.unoccluded_found;
    total.detected_in_view += p.detected_in_view;
    total.detected_correct += p.detected_correct;
    for (double e : p.range_error) total.range_error.push_back(e);
    for (double e : p.bearing_error) total.bearing_error.push_back(e);
    for (double e : p.radius_error) total.radius_error.push_back(std::abs(e));
    // Every detection is a body of the scene and none is the observer itself.
    for (std::size_t i = 0; i < s.robots.size(); ++i) {
      for (const Neighbour& n : cam.neighbours(i)) {
        EXPECT_FALSE(!n.is_obstacle && n.id == static_cast<int>(i));
        EXPECT_LT(n.id, static_cast<int>(n.is_obstacle ? s.obstacles.size() : s.robots.size()));
        EXPECT_EQ(n.velocity, Eigen::Vector2d::Zero());  // first frame: nothing tracked
      }
    }
  }
  EXPECT_EQ(frames, 12);
  ASSERT_GT(total.truth_unoccluded, 40);
  const double range_p95 = quantile(total.range_error, 0.95);
  const double bearing_p95 = quantile(total.bearing_error, 0.95) * 180.0 / kPi;
  std::cout << "perception: " << total.truth_in_view << " in view, recall " << total.recall()
            << ", unoccluded " << total.truth_unoccluded << " recall " << total.recall_unoccluded()
            << ", precision " << total.precision() << ", range error mean "
            << sample_mean(total.range_error) << " p95 " << range_p95 << " m, bearing error mean "
            << sample_mean(total.bearing_error) * 180.0 / kPi << " p95 " << bearing_p95
            << " deg, radius error p95 " << quantile(total.radius_error, 0.95) << " m\n";
  // Measured (llvmpipe, 320 x 240): unoccluded recall 1, precision 0.98 (bodies cut by the
  // image's edge, centre outside the cone, estimate inside), range p95 2.7 mm, bearing p95
  // 0.04 deg, obstacle radius p95 7 mm.
  EXPECT_GE(total.recall_unoccluded(), 0.97);
  EXPECT_GE(total.precision(), 0.95);
  EXPECT_LT(range_p95, 0.01);
  EXPECT_LT(bearing_p95, 0.25);
  EXPECT_LT(quantile(total.radius_error, 0.95), 0.02);
}

TEST(CameraPerception, HeadOnRobotsBackAwayAsWithPoses) {
  // Face to face 5.5 m apart, inside R_d, more than R_d from D's edges behind them: each
  // sees the other dead ahead (sigma = 0) and backs away, from its camera as from the poses.
  const std::vector<Pose> robots = {{7.25, 7.0, 0.0}, {12.75, 7.0, kPi}};
  const Scene cam = load_scene_text(scene_text(robots, 20.0, false), "perception_test");
  Scene poses = cam;
  poses.perception = PerceptionSource::poses;
  Simulation a(cam, 1), b(poses, 1);
  ASSERT_NE(a.perception(), nullptr);
  EXPECT_EQ(b.perception(), nullptr);
  // Until they part beyond R_d (about t = 0.17 s), when the held frame and the poses differ.
  std::vector<double> x1;  // robot 1's x at the steps' starts
  for (int k = 0; k < 15; ++k) {
    x1.push_back(a.record().poses[1].x);
    a.step();
    b.step();
    for (std::size_t i = 0; i < 2; ++i) {
      EXPECT_EQ(a.record().robots[i].strategy, StrategyCase::avoid_ahead) << k;
      EXPECT_EQ(b.record().robots[i].strategy, StrategyCase::avoid_ahead) << k;
      EXPECT_NEAR(a.record().robots[i].wanted.u, b.record().robots[i].wanted.u, 1e-9) << k;
    }
  }
  // Steps from t = 0 to 0.14: frames at t = 0, 0.05 and 0.10, each held 0.05 s.
  EXPECT_EQ(a.perception()->frames(), 3);
  ASSERT_EQ(a.perception()->neighbours(0).size(), 1u);
  const Neighbour& seen = a.perception()->neighbours(0)[0];
  EXPECT_EQ(seen.id, 1);
  EXPECT_NEAR(seen.position.x(), x1[10], 0.01);
  // Tracked from frame to frame: robot 1 backs away along +x, as it moved between the frames
  // (from rest, at least half as far as the drive's full acceleration takes it).
  const double accel = cam.profile.max_linear_acceleration;
  EXPECT_GT(x1[10] - x1[5], 0.5 * 0.5 * accel * (0.10 * 0.10 - 0.05 * 0.05));
  EXPECT_NEAR(seen.velocity.x(), (x1[10] - x1[5]) / 0.05, 0.2);
  EXPECT_NEAR(seen.velocity.y(), 0.0, 0.1);
}

TEST(CameraPerception, WithoutRenderingIsRefusedBeforeAnythingIsWritten) {
  const fs::path dir = fresh_temp_dir("perception_test_refused");
  fs::create_directories(dir);
  const fs::path scene = dir / "scene.yaml";
  { std::ofstream(scene) << scene_text({{4, 7, 0}, {9, 7, kPi}}); }
  for (const std::vector<std::string>& extra :
       {std::vector<std::string>{"--no-render"},
        std::vector<std::string>{"--set", "render.enabled=false"}}) {
    std::vector<std::string> args = {"run", scene.string(), "--out", (dir / "out").string(),
                                     "--quiet"};
    args.insert(args.end(), extra.begin(), extra.end());
    std::ostringstream out, err;
    EXPECT_EQ(cli_main(args, out, err), 2) << err.str();
    EXPECT_NE(err.str().find("avoidance.perception"), std::string::npos) << err.str();
    EXPECT_FALSE(fs::exists(dir / "out"));
  }
  fs::remove_all(dir);
}

}  // namespace
}  // namespace covsim
