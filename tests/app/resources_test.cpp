#include "covsim/app/resources.hpp"

#include <gtest/gtest.h>

#include <string>
#include <utility>

#include "covsim/app/command_line.hpp"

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

// One rule for --max-memory and COVSIM_MAX_MEMORY: a size, the default only when none is given.
TEST(Resources, AMemoryLimitIsASizeOrNothingAndABadOneIsNamed) {
  const MemoryLimit given = memory_limit("4G", "--max-memory");
  EXPECT_EQ(given.bytes, 4ull << 30);
  EXPECT_EQ(given.source, "--max-memory");
  const MemoryLimit none = memory_limit("", kMaxMemoryEnv);
  EXPECT_EQ(none.bytes, default_memory_limit());
  EXPECT_EQ(none.source, "half of physical memory");
  for (const auto& [source, says] :
       {std::pair<std::string, std::string>{"--max-memory", "option --max-memory: 'abc'"},
        std::pair<std::string, std::string>{kMaxMemoryEnv, "COVSIM_MAX_MEMORY: 'abc'"}}) {
    try {
      (void)memory_limit("abc", source);
      ADD_FAILURE() << "took 'abc' from " << source;
    } catch (const UsageError& e) {
      EXPECT_EQ(std::string(e.what()).rfind(says, 0), 0u) << e.what();
    }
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
  // Four times the cells; two robots and the global map at 4 bytes a cell at least (in 5 s at
  // the jackal's 2 m/s a footprint may reach all of this small D, at either grid). The own
  // maps' 32 bytes a row grow only twice: 3.94 times in all.
  EXPECT_NEAR(b.maps / a.maps, 4.0, 0.1);
  EXPECT_GE(a.maps, 100.0 * 100.0 * 4.0 * 3.0);
  EXPECT_EQ(a.frames, 0.0);
  EXPECT_GT(estimate_memory(s, true).frames, 0.0);
}

TEST(Resources, OwnMapsAreChargedForWhatARobotCanReach) {
  // 250 x 250 m at grid 0.05: a dense Q_i would take 100 MB a robot.
  const std::vector<Override> big = {{"domain.max", "[250, 250]"}, {"grid.resolution", "0.05"}};
  const Scene slow = load_scene(kSmall, big);
  const double cells = 5000.0 * 5000.0;
  const double shared = cells * 14.0;  // Q, mask, marks, supervisor labels and queue
  const double per_robot = (estimate_memory(slow, false).maps - shared) / 2.0;
  // 5 s at 2 m/s (10 m) and R = 3: 16 m, 321 rows, of at most 321 cells and two blocks of 64
  // each; and 32 bytes for each of D's 5000 rows.
  EXPECT_NEAR(per_robot, 321.0 * 449.0 * 4.0 + 5000.0 * 32.0, 1.0);
  EXPECT_LT(per_robot, cells * 4.0 / 100.0);
  // Longer runs reach more, up to all of D; a robot without a top speed may reach all of it.
  auto with = [&](std::vector<Override> more) {
    more.insert(more.end(), big.begin(), big.end());
    return (estimate_memory(load_scene(kSmall, more), false).maps - shared) / 2.0;
  };
  EXPECT_GT(with({{"time.duration", "50"}}), 4.0 * per_robot);
  const double all = cells * 4.0 + 5000.0 * 32.0;
  EXPECT_NEAR(with({{"time.duration", "100000"}}), all, 1.0);
  EXPECT_NEAR(with({{"robots.profile", "ideal"}}), all, 1.0);
  EXPECT_NEAR(with({{"robots.profile", "ideal"}, {"limits.u_max", "2.0"}}), per_robot,
              0.01 * per_robot);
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
