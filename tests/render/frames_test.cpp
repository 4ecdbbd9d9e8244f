// A run's camera outputs end to end: the paper scene for a few seconds writes the expected
// frames and videos, which reopen; a run whose EGL cannot start fails cleanly.
#include "covsim/app/frames.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>

#include "covsim/app/run.hpp"
#include "covsim/app/scene_check.hpp"
#include "covsim/io/depth_preview.hpp"
#include "covsim/io/frame_panels.hpp"
#include "covsim/io/heatmap.hpp"
#include "covsim/io/scene.hpp"
#include "covsim/io/video.hpp"
#include "support/files.hpp"

namespace covsim {
namespace {

namespace fs = std::filesystem;

const std::string kPaper = std::string(COVSIM_SOURCE_DIR) + "/scenes/panagou2015.yaml";

TEST(Frames, PaperSceneWritesFramesAndVideosThatReopen) {
  const Scene s = load_scene(kPaper, {{"time.duration", "3"},
                                      {"render.png", "true"},
                                      {"render.depth", "true"},
                                      {"outputs.plots", "false"},
                                      {"outputs.robot_heatmaps", "false"}});
  const fs::path out = fresh_temp_dir("frames_test_paper");
  run_scene(s, {out, 1, true, true, std::nullopt});
  // t = 0, 0.1, ..., 3.0: 31 frames of each stream.
  for (const std::string stream :
       {"overview", "robot_0", "robot_4", "robot_2_depth", "robot_3_depth_preview"}) {
    EXPECT_TRUE(fs::exists(out / "frames" / stream / "000000.png")) << stream;
    EXPECT_TRUE(fs::exists(out / "frames" / stream / "000030.png")) << stream;
    EXPECT_FALSE(fs::exists(out / "frames" / stream / "000031.png")) << stream;
  }
  const BgrImage cam = read_image_bgr(out / "frames" / "robot_0" / "000010.png");
  EXPECT_EQ(cam.width, s.render.camera.width);
  EXPECT_EQ(cam.height, s.render.camera.height);
  // The paper's D is 50 x 50: a square overview, with the colour bar's panel beside it.
  const BgrImage over = read_image_bgr(out / "frames" / "overview" / "000030.png");
  EXPECT_EQ(s.render.overview_width, 800);
  EXPECT_EQ(s.render.overview_height, 800);
  EXPECT_EQ(over.width, 800 + overview_panel_width(800));
  EXPECT_EQ(over.height, 800);
  const BgrImage preview = read_image_bgr(out / "frames" / "robot_3_depth_preview" / "000030.png");
  EXPECT_EQ(preview.width, s.render.camera.width);
  EXPECT_EQ(preview.height, s.render.camera.height + kDepthLegendHeight);
  for (const char* v : {"overview.mp4", "robots.mp4", "depth.mp4"}) {
    ASSERT_TRUE(fs::exists(out / "video" / v)) << v;
    EXPECT_EQ(count_video_frames(out / "video" / v), 31) << v;
  }
  // Five robots: 3 x 2 tiles with a key in the sixth cell, one row per robot per frame in the
  // index, a calibration per camera.
  const MosaicLayout l = mosaic_layout(5, s.render.camera.width, s.render.camera.height);
  EXPECT_EQ(l.cols, 3);
  EXPECT_EQ(l.rows, 2);
  const std::string index = read_file(out / "frames" / "index.csv");
  EXPECT_EQ(std::count(index.begin(), index.end(), '\n'), 1 + 31 * 5);
  EXPECT_NE(index.find("\n30,3,4,"), std::string::npos) << index.substr(index.size() - 300);
  for (int i = 0; i < 5; ++i) {
    EXPECT_TRUE(fs::exists(out / "frames" / ("robot_" + std::to_string(i)) / "camera_info.yaml"))
        << i;
  }
  const std::string summary = read_file(out / "summary.json");
  for (const char* key : {"\"render\"", "\"device\"", "\"gl_renderer\"", "\"frames\": 31"}) {
    EXPECT_NE(summary.find(key), std::string::npos) << key << " in\n" << summary;
  }
  fs::remove_all(out);
}

TEST(Frames, NoRenderWritesNoFrames) {
  const Scene s = load_scene(kPaper, {{"time.duration", "1"}, {"outputs.plots", "false"}});
  const fs::path out = fresh_temp_dir("frames_test_norender");
  run_scene(s, {out, 1, true, false, std::nullopt});
  EXPECT_FALSE(fs::exists(out / "video"));
  EXPECT_FALSE(fs::exists(out / "frames"));
  EXPECT_NE(read_file(out / "summary.json").find("\"enabled\": false"), std::string::npos);
  fs::remove_all(out);
}

// 36 cameras of 2000 x 1500 make a mosaic of 6 x 6 tiles, 12,000 px wide: refused before the
// output folder exists, naming the key; without video, or with --no-render, the same scene runs.
TEST(Frames, MosaicTooLargeForAVideoIsRefusedBeforeAnythingIsWritten) {
  const Scene s = load_scene(kPaper, {{"time.duration", "0.1"},
                                      {"robots.placement.count", "36"},
                                      {"robots.placement.clearance", "0.5"},
                                      {"render.camera.width", "2000"},
                                      {"render.camera.height", "1500"}});
  const fs::path out = fresh_temp_dir("frames_test_mosaic_too_large");
  fs::remove_all(out);
  try {
    run_scene(s, {out, 1, true, true, std::nullopt});
    FAIL() << "a 12,000 px mosaic was accepted";
  } catch (const SceneError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("render.robots"), std::string::npos) << m;
    EXPECT_NE(m.find("render.camera.width"), std::string::npos) << m;
  }
  EXPECT_FALSE(fs::exists(out));
  EXPECT_NO_THROW(check_frame_outputs(s, false));
  Scene no_video = s;
  no_video.render.video = false;
  EXPECT_NO_THROW(check_frame_outputs(no_video, true));
}

// Without EGL vendor files GLVND finds no implementation: the run fails with what was tried
// and the way out, exit status 1, and leaves no output folder.
TEST(Frames, NoEglDeviceFailsCleanly) {
  const fs::path out = fresh_temp_dir("frames_test_noegl");
  const fs::path log = out.string() + ".log";
  const std::string cmd =
      "__EGL_VENDOR_LIBRARY_FILENAMES=/nonexistent.json __EGL_VENDOR_LIBRARY_DIRS=/nonexistent " +
      std::string(COVSIM_BINARY) + " run " + kPaper + " --duration 1 --quiet --out " +
      out.string() + " > " + log.string() + " 2>&1";
  const int status = std::system(cmd.c_str());
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 1);
  const std::string msg = read_file(log);
  EXPECT_NE(msg.find("--no-render"), std::string::npos) << msg;
  EXPECT_FALSE(fs::exists(out));
  fs::remove(log);
}

TEST(Frames, UnwritableOutputFolderFailsCleanly) {
  const fs::path base = fresh_temp_dir("frames_test_unwritable");
  fs::create_directories(base);
  std::ofstream(base / "file") << "x";
  const Scene s = load_scene(kPaper, {{"time.duration", "1"}});
  EXPECT_THROW(run_scene(s, {base / "file" / "run", 1, true, true, std::nullopt}), std::exception);
  EXPECT_FALSE(fs::exists(base / "file" / "run"));
  fs::remove_all(base);
}

}  // namespace
}  // namespace covsim
