#include "app/resources.hpp"

#include <gtest/gtest.h>

namespace covsim {
namespace {

const std::string kSmall = std::string(COVSIM_TEST_DIR) + "/scenes/small.yaml";

TEST(Resources, ParsesSizesPeopleWrite) {
  EXPECT_EQ(parse_size("1000"), 1000u);
  EXPECT_EQ(parse_size("4G"), 4ull << 30);
  EXPECT_EQ(parse_size("512M"), 512ull << 20);
  EXPECT_EQ(parse_size("2.5GiB"), 5ull << 29);
  EXPECT_EQ(parse_size("8kb"), 8192u);
  for (const char* bad : {"", "G", "lots", "-1G", "0", "0.1", "4X", "1e400", "nan", "inf"}) {
    EXPECT_FALSE(parse_size(bad)) << bad;
  }
}

TEST(Resources, FormatsBytesAsPeopleWriteThem) {
  EXPECT_EQ(format_bytes(512), "512 B");
  EXPECT_EQ(format_bytes(3.2e9), "3.2 GB");
  EXPECT_EQ(format_bytes(801e6), "801 MB");
}

TEST(Resources, MapsScaleWithRobotsAndCells) {
  const Scene s = load_scene(kSmall);
  const Scene fine = load_scene(kSmall, {{"grid.resolution", "0.05"}});
  const MemoryEstimate a = estimate_memory(s, false);
  const MemoryEstimate b = estimate_memory(fine, false);
  // Four times the cells; two robots and the global map at 4 bytes a cell at least.
  EXPECT_NEAR(b.maps / a.maps, 4.0, 1e-9);
  EXPECT_GE(a.maps, 100.0 * 100.0 * 4.0 * 3.0);
  EXPECT_EQ(a.frames, 0.0);
  EXPECT_GT(estimate_memory(s, true).frames, 0.0);
}

TEST(Resources, CheckNamesTheFieldsTheEstimateAndTheLimit) {
  const Scene s = load_scene(kSmall);
  EXPECT_NO_THROW(check_memory(s, true, default_memory_limit(), "half of physical memory"));
  try {
    check_memory(s, true, 1000, "--max-memory");
    FAIL() << "expected a SceneError";
  } catch (const SceneError& e) {
    const std::string msg = e.what();
    for (const char* part :
         {"small.yaml", "would need about", "grid.resolution", "1.0 kB (--max-memory)"}) {
      EXPECT_NE(msg.find(part), std::string::npos) << part << " in " << msg;
    }
  }
}

}  // namespace
}  // namespace covsim
