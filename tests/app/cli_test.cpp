#include "app/cli.hpp"

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace covsim {
namespace {

namespace fs = std::filesystem;

struct Result {
  int code;
  std::string out, err;
};

Result run(const std::vector<std::string>& args) {
  std::ostringstream out, err;
  const int code = cli_main(args, out, err);
  return {code, out.str(), err.str()};
}

fs::path temp_dir(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("covsim_cli_test_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(d);
  return d;
}

const std::string kSmall = std::string(COVSIM_TEST_DIR) + "/scenes/small.yaml";

TEST(Cli, HelpAndUsageErrors) {
  const Result help = run({"--help"});
  EXPECT_EQ(help.code, 0);
  EXPECT_NE(help.out.find("usage: covsim run SCENE"), std::string::npos);
  EXPECT_EQ(run({}).code, 2);
  const Result bad = run({"run", kSmall, "--bogus"});
  EXPECT_EQ(bad.code, 2);
  EXPECT_NE(bad.err.find("unknown option '--bogus'"), std::string::npos);
  EXPECT_EQ(run({"run"}).code, 2);
  EXPECT_EQ(run({"run", kSmall, "--threads", "0"}).code, 2);
  EXPECT_EQ(run({"fly"}).code, 2);
}

TEST(Cli, BadSceneExitsTwoAndWritesNothing) {
  const fs::path out = temp_dir("bad_scene");
  const Result r = run({"run", kSmall, "--out", out.string(), "--set", "sensing.range=-1", "--quiet"});
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("sensing.range"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(out));
  const Result missing = run({"run", "/nonexistent/scene.yaml", "--out", out.string()});
  EXPECT_EQ(missing.code, 2);
  EXPECT_NE(missing.err.find("/nonexistent/scene.yaml"), std::string::npos);
  EXPECT_FALSE(fs::exists(out));
}

TEST(Cli, UnwritableOutputFailsCleanly) {
  const fs::path base = temp_dir("unwritable");
  fs::create_directories(base);
  std::ofstream(base / "a_file") << "x";
  const fs::path out = base / "a_file" / "run";
  const Result r = run({"run", kSmall, "--out", out.string(), "--quiet"});
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("a_file"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(out));
  fs::remove_all(base);
}

// Through the real binary: the outputs appear complete under their final name.
TEST(Cli, BinaryWritesACompleteRunFolder) {
  const fs::path out = temp_dir("binary");
  const std::string cmd = std::string(COVSIM_BINARY) + " run " + kSmall + " --out " + out.string() +
                          " --duration 2 --seed 3 --quiet --set outputs.plots=false > /dev/null";
  ASSERT_EQ(std::system(cmd.c_str()), 0);
  for (const char* f : {"scene.yaml", "timeseries.csv", "global.csv", "events.csv", "summary.json",
                        "heatmap_final.png", "heatmap_t0001.png", "robot_0_final.png", "robot_1_final.png"}) {
    EXPECT_TRUE(fs::exists(out / f)) << f;
  }
  std::ifstream in(out / "summary.json");
  std::stringstream s;
  s << in.rdbuf();
  for (const char* key : {"\"scene\"", "\"seed\": 3", "\"sim_time\": 2", "\"real_time_factor\"",
                          "\"final_uncovered_fraction\"", "\"time_to_covered\"", "\"violations\""}) {
    EXPECT_NE(s.str().find(key), std::string::npos) << key << " in\n" << s.str();
  }
  // No staging folder is left beside it.
  for (const auto& e : fs::directory_iterator(out.parent_path())) {
    EXPECT_EQ(e.path().filename().string().find(".partial"), std::string::npos) << e.path();
  }
  fs::remove_all(out);
}

}  // namespace
}  // namespace covsim
