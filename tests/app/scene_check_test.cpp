#include "covsim/app/scene_check.hpp"

#include <gtest/gtest.h>

#include <string>
#include <vector>

namespace covsim {
namespace {

const std::string kPaper = std::string(COVSIM_SOURCE_DIR) + "/scenes/panagou2015.yaml";
const std::string kSmall = std::string(COVSIM_TEST_DIR) + "/scenes/small.yaml";

bool mentions(const std::vector<std::string>& warnings, const std::string& what) {
  for (const std::string& w : warnings) {
    if (w.find(what) != std::string::npos) return true;
  }
  return false;
}

// The jackal backs away at 2 m/s, a tenth of the paper rule's k_i on the paper scene: the
// warning gives k_i to three digits and the ways out, of which the tight rule is one only
// where its k_i fits the drive.
TEST(SceneCheck, SlowDriveWarningIsShortAndSaysTheWaysOut) {
  const std::vector<std::string> w = validate(load_scene(kPaper), {});
  ASSERT_TRUE(mentions(w, "avoidance.k_i = 10.6 m/s")) << (w.empty() ? "" : w[0]);
  for (const std::string& line : w) {
    if (line.find("avoidance.k_i =") == std::string::npos) continue;
    EXPECT_EQ(line.find("10.558"), std::string::npos) << line;
    EXPECT_NE(line.find("--set robots.profile=ideal"), std::string::npos) << line;
    EXPECT_NE(line.find("--set mode=safe"), std::string::npos) << line;
    EXPECT_NE(line.find("--set avoidance.k_i=tight ("), std::string::npos) << line;
    EXPECT_LT(line.size(), 250u) << line;
  }
  const std::vector<std::string> slow =
      validate(load_scene(kPaper, {{"robots.profile", "turtlebot3_burger"}}), {});
  for (const std::string& line : slow) EXPECT_EQ(line.find("k_i=tight"), std::string::npos) << line;
}

// In safe mode the safety layer guards: k_i promises nothing there, so nothing is warned,
// unless the paper's strategy is asked to run under the layer.
TEST(SceneCheck, SafeModeIsNotWarnedOfTheBackingSpeed) {
  EXPECT_FALSE(mentions(validate(load_scene(kPaper, {{"mode", "safe"}}), {}), "avoidance.k_i"));
  EXPECT_TRUE(mentions(
      validate(load_scene(kPaper, {{"mode", "safe"}, {"avoidance.safe_guard", "strategy"}}), {}),
      "avoidance.k_i"));
  EXPECT_FALSE(
      mentions(validate(load_scene(kPaper, {{"robots.profile", "ideal"}}), {}), "robots.profile"));
}

TEST(SceneCheck, HeatmapsAfterTheEndAreNamed) {
  const std::vector<std::string> w = validate(
      load_scene(kSmall, {{"time.duration", "3"}, {"outputs.heatmap_times", "[1, 4.5, 10]"}}), {});
  EXPECT_TRUE(mentions(w, "outputs.heatmap_times: 4.5 s, 10 s are after the end of the run (3 s)"));
}

// The memory check is one of validate's: a limit of a kilobyte refuses any scene, naming the
// limit's source; no limit, no check.
TEST(SceneCheck, MemoryIsCheckedAgainstTheGivenLimit) {
  const Scene s = load_scene(kSmall);
  try {
    validate(s, {false, MemoryLimit{1000, "--max-memory"}});
    FAIL() << "a 1 kB limit was met";
  } catch (const SceneError& e) {
    EXPECT_NE(std::string(e.what()).find("(--max-memory)"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find(kSmall), std::string::npos) << e.what();
  }
  EXPECT_NO_THROW(validate(s, {false, std::nullopt}));
}

TEST(SceneCheck, CameraPerceptionWithoutRenderingIsRefused) {
  const Scene s = load_scene(kSmall, {{"avoidance.perception", "camera"}});
  try {
    validate(s, {false, std::nullopt});
    FAIL() << "camera perception ran without rendering";
  } catch (const SceneError& e) {
    EXPECT_NE(std::string(e.what()).find("avoidance.perception"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("--no-render"), std::string::npos);
  }
}

}  // namespace
}  // namespace covsim
