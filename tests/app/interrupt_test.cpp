// `covsim run` through the binary, stopped by SIGINT or SIGTERM while it steps: it writes every
// output marked interrupted and exits 128 + signal; a second signal ends it at once, leaving
// only the staging folder, which the next run into the same parent removes. Also the run's
// identity in summary.json (schema 2), the fields a report reads from it, and --skip-complete
// on complete, interrupted, failed and foreign runs.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/stat.h>
#include <sys/wait.h>

#include <algorithm>
#include <csignal>
#include <cstdlib>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <optional>
#include <regex>
#include <string>
#include <vector>

#include "covsim/io/run_results.hpp"
#include "covsim/io/summary_fields.hpp"
#include "covsim/io/video.hpp"
#include "support/child_process.hpp"
#include "support/files.hpp"

namespace covsim {
namespace {

namespace fs = std::filesystem;
using Json = nlohmann::ordered_json;

const std::string kSmall = std::string(COVSIM_TEST_DIR) + "/scenes/small.yaml";

Json summary_of(const fs::path& run) { return Json::parse(read_file(run / "summary.json")); }

// A fresh folder per test, removed afterwards.
class RunBinaryTest : public ::testing::Test {
 protected:
  // `covsim run SCENE --out OUT args...` to completion: the wait status.
  int run(const std::vector<std::string>& args, const std::string& log_name = "run.log") const {
    std::vector<std::string> argv{COVSIM_BINARY};
    argv.insert(argv.end(), args.begin(), args.end());
    return run_to_end(argv, root_ / log_name);
  }
  std::string log(const std::string& log_name = "run.log") const {
    return read_file(root_ / log_name);
  }

  const TempDir temp_{"interrupt_test_" + test_name()};
  const fs::path root_ = temp_.path();
};

// A run long enough to be stopped while it steps; plots on so that writing the outputs takes
// a while after the stop.
std::vector<std::string> long_run(const fs::path& out) {
  return {COVSIM_BINARY, "run",  kSmall,        "--out", out.string(),
          "--duration",  "2000", "--no-render", "--set", "outputs.plots=true"};
}

// ---- one signal: stop after the step, write everything, marked interrupted ---------------

class InterruptTest : public RunBinaryTest, public ::testing::WithParamInterface<int> {};

TEST_P(InterruptTest, OneSignalStopsAfterTheStepAndSavesEverythingMarkedInterrupted) {
  const int sig = GetParam();
  const std::string name = sig == SIGINT ? "SIGINT" : "SIGTERM";
  const fs::path out = root_ / "run";
  Child child(long_run(out), root_ / "run.log");
  ASSERT_TRUE(poll_until([&] { return stepping(out); }, 20)) << log();
  ASSERT_EQ(::kill(child.pid(), sig), 0);
  const std::optional<int> status = child.wait(20);
  ASSERT_TRUE(status.has_value()) << "the run did not stop on " << name << ":\n" << log();
  ASSERT_TRUE(WIFEXITED(*status)) << "killed by signal " << WTERMSIG(*status) << "\n" << log();
  EXPECT_EQ(WEXITSTATUS(*status), 128 + sig) << log();

  // The folder is in place under its name, nothing staged beside it.
  ASSERT_TRUE(fs::is_directory(out)) << log();
  EXPECT_TRUE(staging_of(out).empty());
  for (const char* f : {"scene.yaml", "timeseries.csv", "global.csv", "events.csv", "modes.csv",
                        "summary.json", "heatmap_final.png", "heatmap_t0001.png"}) {
    EXPECT_TRUE(fs::is_regular_file(out / f)) << f;
    EXPECT_GT(fs::file_size(out / f), 0u) << f;
  }
  const Json s = summary_of(out);
  EXPECT_EQ(s["schema_version"], 2);
  EXPECT_EQ(s["status"], "interrupted");
  EXPECT_EQ(s["interrupted_by"], name);
  EXPECT_TRUE(s["failure"].is_null());
  const double sim_time = s["sim_time"].get<double>();
  EXPECT_GT(sim_time, 1.0);  // it was stepping
  EXPECT_LT(sim_time, 2000.0);
  // The last row of global.csv is where the run stopped.
  std::ifstream global(out / "global.csv");
  std::string line, last;
  while (std::getline(global, line)) last = line;
  EXPECT_NEAR(std::stod(last.substr(0, last.find(','))), sim_time, 1e-9) << last;

  const std::string marker = read_file(out / ".covsim-run");
  EXPECT_EQ(marker.rfind("covsim run\nstatus: interrupted\n", 0), 0u) << marker;
  EXPECT_NE(marker.find("scene_hash: " + s["scene_hash"].get<std::string>() + "\n"),
            std::string::npos)
      << marker;
  const std::string text = log();
  EXPECT_NE(text.find("stopping after this step"), std::string::npos) << text;
  EXPECT_NE(text.find("interrupted by " + name), std::string::npos) << text;

  // --skip-complete replaces an interrupted run, of this scene or another.
  const int again = run({"run", kSmall, "--out", out.string(), "--duration", "0.3", "--no-render",
                         "--quiet", "--skip-complete", "--set", "outputs.plots=false"},
                        "again.log");
  EXPECT_EQ(exit_code(again), 0) << log("again.log");
  EXPECT_EQ(summary_of(out)["status"], "complete");
  EXPECT_EQ(read_file(out / ".covsim-run").rfind("covsim run\nstatus: complete\n", 0), 0u);
}

INSTANTIATE_TEST_SUITE_P(Signals, InterruptTest, ::testing::Values(SIGINT, SIGTERM),
                         [](const ::testing::TestParamInfo<int>& i) {
                           return std::string(i.param == SIGINT ? "SIGINT" : "SIGTERM");
                         });

// ---- a second signal: at once, leaving only the staging folder ---------------------------

class SecondSignalTest : public RunBinaryTest, public ::testing::WithParamInterface<int> {};

TEST_P(SecondSignalTest, ASecondSignalKillsAtOnceLeavingOnlyTheStagingFolder) {
  const int sig = GetParam();
  const fs::path out = root_ / "run";
  Child child(long_run(out), root_ / "run.log");
  const pid_t pid = child.pid();
  ASSERT_TRUE(poll_until([&] { return stepping(out); }, 20)) << log();
  ASSERT_EQ(::kill(pid, sig), 0);
  // Once the run says it is stopping (it is writing its outputs), the second one.
  ASSERT_TRUE(
      poll_until([&] { return log().find("stopping after this step") != std::string::npos; }, 20))
      << log();
  ASSERT_EQ(::kill(pid, sig), 0);
  const std::optional<int> status = child.wait(20);
  ASSERT_TRUE(status.has_value()) << log();
  ASSERT_TRUE(WIFSIGNALED(*status)) << "exit " << exit_code(*status) << "\n" << log();
  EXPECT_EQ(WTERMSIG(*status), sig);

  EXPECT_FALSE(fs::exists(out)) << log();
  const std::vector<fs::path> left = staging_of(out);
  ASSERT_EQ(left.size(), 1u);
  const std::string tag = "-" + std::to_string(pid) + "-";
  EXPECT_NE(left[0].filename().string().find(tag), std::string::npos) << left[0];
  // Nothing else in the parent.
  EXPECT_EQ(std::distance(fs::directory_iterator(root_), fs::directory_iterator()), 2)
      << "the staging folder and run.log only";

  // The next run into the same parent removes it.
  const fs::path next = root_ / "next";
  const int again = run({"run", kSmall, "--out", next.string(), "--duration", "0.2", "--no-render",
                         "--quiet", "--set", "outputs.plots=false"},
                        "next.log");
  EXPECT_EQ(exit_code(again), 0) << log("next.log");
  EXPECT_FALSE(fs::exists(left[0]));
  EXPECT_TRUE(fs::is_directory(next));
}

INSTANTIATE_TEST_SUITE_P(Signals, SecondSignalTest, ::testing::Values(SIGINT, SIGTERM),
                         [](const ::testing::TestParamInfo<int>& i) {
                           return std::string(i.param == SIGINT ? "SIGINT" : "SIGTERM");
                         });

// ---- with rendering: the videos of an interrupted run are closed and readable ------------

TEST_F(RunBinaryTest, InterruptedRenderingRunLeavesReadableVideos) {
  const fs::path out = root_ / "run";
  Child child({COVSIM_BINARY,
               "run",
               kSmall,
               "--out",
               out.string(),
               "--duration",
               "2000",
               "--set",
               "render.enabled=true",
               "--set",
               "render.rate=10",
               "--set",
               "render.camera.width=64",
               "--set",
               "render.camera.height=48",
               "--set",
               "render.overview_size.width=96",
               "--set",
               "render.overview_size.height=96",
               "--set",
               "outputs.plots=false"},
              root_ / "run.log");
  // Until it steps, or ends: without EGL it fails at once naming --no-render.
  std::optional<int> ended;
  ASSERT_TRUE(poll_until(
      [&] {
        if (const std::optional<int> st = child.ended()) ended = st;
        return ended.has_value() || stepping(out);
      },
      30))
      << log();
  if (ended) {
    const std::string text = log();
    if (exit_code(*ended) == 1 &&
        (text.find("EGL") != std::string::npos || text.find("--no-render") != std::string::npos))
      GTEST_SKIP() << "EGL rendering is unavailable here:\n" << text;
    FAIL() << "the run ended before it stepped:\n" << text;
  }
  // Frames need some simulated time: at 10 frames/s, 2 s give 20 of each.
  ASSERT_TRUE(poll_until(
      [&] {
        for (const fs::path& s : staging_of(out)) {
          std::error_code ec;
          if (fs::file_size(s / "timeseries.csv", ec) > 40000 && !ec) return true;
        }
        return false;
      },
      20));
  ASSERT_EQ(::kill(child.pid(), SIGINT), 0);
  const std::optional<int> status = child.wait(30);
  ASSERT_TRUE(status.has_value()) << log();
  EXPECT_EQ(exit_code(*status), 130) << log();
  ASSERT_TRUE(fs::is_directory(out)) << log();
  EXPECT_EQ(summary_of(out)["status"], "interrupted");
  for (const char* v : {"overview.mp4", "robots.mp4"}) {
    const fs::path video = out / "video" / v;
    ASSERT_TRUE(fs::is_regular_file(video)) << v;
    EXPECT_GT(fs::file_size(video), 0u) << v;
    EXPECT_GT(count_video_frames(video), 1) << v;
  }
}

// ---- summary.json schema 2: who ran it, how and when --------------------------------------

std::string utc_now() {
  const std::time_t now = std::time(nullptr);
  std::tm tm{};
  gmtime_r(&now, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return buf;
}

TEST_F(RunBinaryTest, SummaryRecordsCommandLineOverridesHostAndTimes) {
  const fs::path out = root_ / "run";
  const std::vector<std::string> args = {"run",
                                         kSmall,
                                         "--out=" + out.string(),
                                         "--duration",
                                         "0.3",
                                         "--set",
                                         "coverage.k_u=0.25",
                                         "--seed",
                                         "4",
                                         "--no-render",
                                         "--quiet",
                                         "--set=outputs.plots=false",
                                         "--set",
                                         "time.duration=0.5"};
  const std::string before = utc_now();
  ASSERT_EQ(exit_code(run(args)), 0) << log();
  const std::string after = utc_now();
  const Json s = summary_of(out);
  EXPECT_EQ(s["schema_version"], 2);
  EXPECT_EQ(s["status"], "complete");
  EXPECT_TRUE(s["interrupted_by"].is_null());
  EXPECT_TRUE(s["failure"].is_null());
  // The command line as given (the program named covsim), every word, in order.
  std::vector<std::string> expected{"covsim"};
  expected.insert(expected.end(), args.begin(), args.end());
  EXPECT_EQ(s["command_line"].get<std::vector<std::string>>(), expected);
  // The overrides as given, as text, in order; a key given twice holds what was applied.
  const Json& o = s["overrides"];
  ASSERT_TRUE(o.is_object()) << o.dump();
  std::vector<std::string> keys;
  for (auto it = o.begin(); it != o.end(); ++it) keys.push_back(it.key());
  EXPECT_EQ(keys,
            (std::vector<std::string>{"time.duration", "coverage.k_u", "seed", "outputs.plots"}));
  EXPECT_EQ(o["time.duration"], "0.5");
  EXPECT_EQ(o["coverage.k_u"], "0.25");
  EXPECT_EQ(o["seed"], "4");
  EXPECT_EQ(o["outputs.plots"], "false");
  EXPECT_EQ(s["seed"], 4);
  EXPECT_NEAR(s["sim_time"].get<double>(), 0.5, 1e-9);
  char host[256] = {};
  ::gethostname(host, sizeof host - 1);
  EXPECT_EQ(s["host"], std::string(host));
  const std::regex iso(R"(\d{4}-\d{2}-\d{2}T\d{2}:\d{2}:\d{2}Z)");
  const std::string started = s["started_at"].get<std::string>();
  const std::string ended = s["ended_at"].get<std::string>();
  EXPECT_TRUE(std::regex_match(started, iso)) << started;
  EXPECT_TRUE(std::regex_match(ended, iso)) << ended;
  // Fixed-width UTC: text order is time order.
  EXPECT_LE(before, started);
  EXPECT_LE(started, ended);
  EXPECT_LE(ended, after);
  // The marker carries the same scene hash.
  EXPECT_NE(
      read_file(out / ".covsim-run").find("scene_hash: " + s["scene_hash"].get<std::string>()),
      std::string::npos);
}

// The writer spells every path of the report's field table as the table does: each is in a
// real run's summary.json, a count as an integer, the others as a number or null.
TEST_F(RunBinaryTest, SummaryHoldsEveryFieldTheReportReads) {
  const fs::path out = root_ / "run";
  ASSERT_EQ(exit_code(run({"run", kSmall, "--out", out.string(), "--duration", "0.3", "--no-render",
                           "--quiet", "--set", "outputs.plots=false"})),
            0)
      << log();
  const Json s = summary_of(out);
  for (const std::vector<SummaryField>* table : {&summary_metrics(), &summary_settings()}) {
    for (const SummaryField& f : *table) {
      const Json* j = &s;
      for (const std::string& key : f.path) {
        ASSERT_TRUE(j->is_object() && j->contains(key)) << dotted(f) << " is missing";
        j = &(*j)[key];
      }
      if (f.kind == SummaryKind::count)
        EXPECT_TRUE(j->is_number_integer()) << dotted(f) << ": " << j->dump();
      else
        EXPECT_TRUE(j->is_number() || j->is_null()) << dotted(f) << ": " << j->dump();
    }
  }
  EXPECT_NEAR(read_run_result(out).sim_time.value_or(0.0), 0.3, 1e-9);
}

// ---- --skip-complete -----------------------------------------------------------------------

// Every path below `dir` with its size, mtime and contents: to show that nothing changed.
std::string snapshot(const fs::path& dir) {
  std::string out;
  for (const auto& e : fs::recursive_directory_iterator(dir)) {
    struct stat st {};
    ::lstat(e.path().c_str(), &st);
    out += e.path().string() + " " + std::to_string(st.st_mtim.tv_sec) + "." +
           std::to_string(st.st_mtim.tv_nsec) + "\n";
    if (e.is_regular_file()) out += read_file(e.path()) + "\n";
  }
  return out;
}

std::vector<std::string> quick(const fs::path& out, const std::string& seed) {
  return {"run",
          kSmall,
          "--out",
          out.string(),
          "--duration",
          "0.3",
          "--no-render",
          "--seed",
          seed,
          "--set",
          "outputs.plots=false",
          "--quiet",
          "--skip-complete"};
}

TEST_F(RunBinaryTest, SkipCompleteLeavesACompleteRunOfThisSceneUntouched) {
  const fs::path out = root_ / "run";
  ASSERT_EQ(exit_code(run(quick(out, "3"))), 0) << log();
  const std::string before = snapshot(out);
  std::vector<std::string> args = quick(out, "3");
  args.erase(std::find(args.begin(), args.end(), "--quiet"));
  ASSERT_EQ(exit_code(run(args)), 0) << log();
  EXPECT_NE(log().find("already holds this run: skipped"), std::string::npos) << log();
  EXPECT_EQ(snapshot(out), before);
}

TEST_F(RunBinaryTest, SkipCompleteReplacesAnInterruptedOrFailedRun) {
  const fs::path out = root_ / "run";
  for (const char* status : {"interrupted", "failed"}) {
    SCOPED_TRACE(status);
    ASSERT_EQ(exit_code(run(quick(out, "3"))), 0) << log();
    const std::string marker = read_file(out / ".covsim-run");
    std::string earlier = marker;
    earlier.replace(earlier.find("status: complete"), 16, std::string("status: ") + status);
    std::ofstream(out / ".covsim-run") << earlier;
    // The user's file beside the marker: the folder is the user's too now, never replaced.
    std::ofstream(out / "thesis.tex") << "x";
    const std::string with_thesis = snapshot(out);
    EXPECT_EQ(exit_code(run(quick(out, "3"))), 2) << log();
    EXPECT_NE(log().find("'thesis.tex' (a file), which covsim did not write"), std::string::npos)
        << log();
    EXPECT_EQ(snapshot(out), with_thesis);
    fs::remove(out / "thesis.tex");
    ASSERT_EQ(exit_code(run(quick(out, "3"))), 0) << log();
    const std::string head = marker.substr(0, marker.find("files: "));
    EXPECT_EQ(read_file(out / ".covsim-run").substr(0, head.size()), head);
    EXPECT_EQ(summary_of(out)["status"], "complete");
    EXPECT_TRUE(staging_of(out).empty());
  }
}

TEST_F(RunBinaryTest, SkipCompleteRefusesACompleteRunOfAnotherScene) {
  const fs::path out = root_ / "run";
  ASSERT_EQ(exit_code(run(quick(out, "3"))), 0) << log();
  const std::string before = snapshot(out);
  ASSERT_EQ(exit_code(run(quick(out, "4"))), 2) << log();
  EXPECT_NE(log().find(out.string()), std::string::npos) << log();
  EXPECT_EQ(snapshot(out), before);
  EXPECT_TRUE(staging_of(out).empty());
  // Nor is a folder that is not a covsim run touched.
  const fs::path mine = root_ / "mine";
  fs::create_directories(mine);
  std::ofstream(mine / "notes.txt") << "keep";
  const std::string mine_before = snapshot(mine);
  EXPECT_EQ(exit_code(run(quick(mine, "3"))), 2) << log();
  EXPECT_EQ(snapshot(mine), mine_before);
}

// ---- one writer per target, and --overwrite never takes a user's file ---------------------

TEST_F(RunBinaryTest, ASecondRunIntoTheSameFolderIsRefusedAtItsStart) {
  const fs::path out = root_ / "run";
  // About 3 s of work at this scene's 90x real time: the second starts well before it ends.
  std::vector<std::string> first{COVSIM_BINARY, "run", kSmall,        "--out",  out.string(),
                                 "--duration",  "300", "--no-render", "--quiet"};
  Child a(first, root_ / "first.log");
  ASSERT_TRUE(poll_until([&] { return !staging_of(out).empty(); }, 20)) << log("first.log");
  ASSERT_FALSE(fs::exists(out)) << "the first run ended before the second could start";
  std::vector<std::string> second(first.begin() + 1, first.end());
  second.push_back("--overwrite");
  const int status = run(second, "second.log");
  EXPECT_EQ(exit_code(status), 2) << log("second.log");
  // Refused at its start, not after waiting for the first to finish: the first is still
  // writing (no wall-clock bound, which a loaded machine would break).
  EXPECT_FALSE(fs::exists(out)) << "the second run waited for the first to end";
  EXPECT_FALSE(staging_of(out).empty());
  EXPECT_NE(log("second.log").find("another covsim process"), std::string::npos)
      << log("second.log");
  const std::optional<int> done = a.wait(120);
  ASSERT_TRUE(done.has_value());
  EXPECT_EQ(exit_code(*done), 0) << log("first.log");
  EXPECT_EQ(summary_of(out)["status"], "complete");
  EXPECT_FALSE(fs::exists(out.parent_path() / ".run.lock"));
}

TEST_F(RunBinaryTest, OverwriteRefusesAFolderHoldingTheUsersFiles) {
  // A forged marker beside a user's thesis, then a real run the user added notes to.
  const fs::path forged = root_ / "F";
  fs::create_directories(forged / "chapters");
  std::ofstream(forged / "thesis.tex") << "t";
  std::ofstream(forged / ".covsim-run") << "covsim run\nstatus: complete\n";
  const fs::path real = root_ / "real";
  ASSERT_EQ(exit_code(run(quick(real, "3"))), 0) << log();
  std::ofstream(real / "notes.md") << "mine";
  fs::create_directories(real / "analysis");
  std::ofstream(real / "analysis" / "fit.py") << "print(1)";
  fs::create_symlink(root_ / "F" / "thesis.tex", real / "link_to_thesis");
  for (const fs::path& out : {forged, real}) {
    SCOPED_TRACE(out);
    const std::string before = snapshot(forged) + snapshot(real);
    std::vector<std::string> args = quick(out, "4");
    args.push_back("--overwrite");
    EXPECT_EQ(exit_code(run(args)), 2) << log();
    EXPECT_NE(log().find("remove the folder yourself"), std::string::npos) << log();
    EXPECT_EQ(snapshot(forged) + snapshot(real), before);
  }
}

}  // namespace
}  // namespace covsim
