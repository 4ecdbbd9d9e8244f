// covsim replay through the binary: the page's data are the run's logs, and bad input is
// refused with exit 2 and nothing written.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "support/files.hpp"

namespace covsim {
namespace {

namespace fs = std::filesystem;

const std::string kScene = std::string(COVSIM_TEST_DIR) + "/scenes/small_obstacle.yaml";

int covsim(const std::string& args) {
  const int status =
      std::system((std::string(COVSIM_BINARY) + " " + args + " > /dev/null 2>&1").c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

// The JSON object the page embeds between "const DATA = " and the statement after it.
nlohmann::json page_data(const fs::path& page) {
  const std::string html = read_file(page);
  const std::string open = "const DATA = ";
  const std::size_t a = html.find(open);
  const std::size_t b = html.find(";\nwindow.addEventListener", a);
  if (a == std::string::npos || b == std::string::npos) return nullptr;
  return nlohmann::json::parse(html.substr(a + open.size(), b - a - open.size()));
}

std::vector<std::vector<std::string>> csv_rows(const fs::path& file) {
  std::istringstream in(read_file(file));
  std::vector<std::vector<std::string>> rows;
  std::string line;
  std::getline(in, line);
  while (std::getline(in, line)) {
    std::vector<std::string> row(1);
    for (char c : line) {
      if (c == ',')
        row.emplace_back();
      else
        row.back() += c;
    }
    rows.push_back(row);
  }
  return rows;
}

class Replay : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    run_ = new fs::path(fresh_temp_dir("replay_run"));
    ASSERT_EQ(covsim("run " + kScene + " --out " + run_->string() + " --duration 4 --quiet"), 0);
  }
  static void TearDownTestSuite() {
    fs::remove_all(*run_);
    delete run_;
  }
  static fs::path* run_;
  const TempDir temp_{"replay_" + test_name()};
};
fs::path* Replay::run_ = nullptr;

TEST_F(Replay, PageHoldsTheRunsLogs) {
  const fs::path page = temp_.path() / "page.html";
  ASSERT_EQ(covsim("replay " + run_->string() + " --out " + page.string()), 0);
  const nlohmann::json d = page_data(page);
  ASSERT_TRUE(d.is_object());
  const auto ts = csv_rows(*run_ / "timeseries.csv");
  ASSERT_EQ(d["robots"].size(), 3u);
  ASSERT_EQ(d["t"].size() * 3, ts.size());
  for (std::size_t i : {std::size_t(0), d["t"].size() / 2, d["t"].size() - 1}) {
    EXPECT_NEAR(d["t"][i].get<double>(), std::stod(ts[3 * i][0]), 1e-9);
    for (std::size_t r = 0; r < 3; ++r) {
      EXPECT_NEAR(d["robots"][r]["x"][i].get<double>(), std::stod(ts[3 * i + r][2]), 5e-4);
      EXPECT_NEAR(d["robots"][r]["y"][i].get<double>(), std::stod(ts[3 * i + r][3]), 5e-4);
    }
  }
  const auto global = csv_rows(*run_ / "global.csv");
  ASSERT_EQ(d["global"]["E"].size(), global.size());
  for (std::size_t i : {std::size_t(0), global.size() / 3, global.size() - 1}) {
    EXPECT_NEAR(d["global"]["t"][i].get<double>(), std::stod(global[i][0]), 1e-9);
    const double e = std::stod(global[i][1]);
    EXPECT_NEAR(d["global"]["E"][i].get<double>(), e, 1e-3 * e + 1e-12);
  }
  // A keyframe at every simulated second, the first at the start and the last at the end.
  const auto& kt = d["keyframes"]["t"];
  ASSERT_EQ(kt.size(), 5u);
  for (std::size_t k = 0; k < kt.size(); ++k)
    EXPECT_NEAR(kt[k].get<double>(), static_cast<double>(k), 1e-6);
  EXPECT_EQ(d["obstacles"].size(), 1u);
}

TEST_F(Replay, RunWritesThePageAndReplayWritesItAgainOnlyWithOverwrite) {
  const fs::path copy = temp_.path() / "run";
  fs::copy(*run_, copy, fs::copy_options::recursive);
  // The run wrote its page (outputs.replay), the same that covsim replay writes.
  const std::string by_run = read_file(copy / "replay.html");
  EXPECT_FALSE(by_run.empty());
  fs::remove(copy / "replay.html");
  ASSERT_EQ(covsim("replay " + copy.string()), 0);
  const std::string first = read_file(copy / "replay.html");
  EXPECT_EQ(first, by_run);
  EXPECT_EQ(covsim("replay " + copy.string()), 2);
  EXPECT_EQ(covsim("replay " + copy.string() + " --overwrite"), 0);
  EXPECT_EQ(read_file(copy / "replay.html"), first);
}

TEST_F(Replay, BadInputIsRefusedAndNothingIsWritten) {
  const fs::path page = temp_.path() / "page.html";
  EXPECT_EQ(covsim("replay " + temp_.path().string() + " --out " + page.string()), 2);
  EXPECT_EQ(covsim("replay " + (temp_.path() / "absent").string() + " --out " + page.string()), 2);
  for (const char* file : {"timeseries.csv", "global.csv", "scene.yaml", "coverage_keyframes.npy",
                           "coverage_keyframes.json"}) {
    const fs::path copy = temp_.path() / (std::string("run_") + file);
    fs::copy(*run_, copy, fs::copy_options::recursive);
    fs::remove(copy / file);
    EXPECT_EQ(covsim("replay " + copy.string() + " --out " + page.string()), 2) << file;
    std::ofstream(copy / file) << "t,E\n1,not a number\n";
    EXPECT_EQ(covsim("replay " + copy.string() + " --out " + page.string()), 2) << file;
  }
  EXPECT_FALSE(fs::exists(page));
  // A new file in a run folder would make covsim take the folder for not its own.
  const fs::path into = temp_.path() / "run_kept";
  fs::copy(*run_, into, fs::copy_options::recursive);
  EXPECT_EQ(covsim("replay " + run_->string() + " --out " + (into / "other.html").string()), 2);
  EXPECT_FALSE(fs::exists(into / "other.html"));
  for (const auto& e : fs::directory_iterator(temp_.path())) {
    EXPECT_EQ(e.path().string().find(".tmp"), std::string::npos) << e.path();
  }
}

}  // namespace
}  // namespace covsim
