// Local runs (--jobs): every run runs, a re-run skips the complete ones, a failed run is
// reported while the others complete, and on SIGINT (or the sweep's own death) the runs stop
// and save marked interrupted, and complete on the next invocation.
#include "covsim/app/sweep_runner.hpp"

#include <gtest/gtest.h>
#include <signal.h>
#include <sys/stat.h>

#include <chrono>
#include <cstdint>
#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "app/sweep_fixture.hpp"
#include "covsim/app/sweep_plan.hpp"

namespace covsim {
namespace {

using namespace sweep_test;
using Json = nlohmann::json;
using Clock = std::chrono::steady_clock;

TEST_F(SweepTest, LocalJobsRunEveryRunThenARerunSkipsThemAll) {
  const fs::path file = small_sweep("four", "  seed: [1, 2]\n  mode: [paper, safe]\n");
  const fs::path out = root_ / "out";
  ASSERT_EQ(exit_code(covsim({"sweep", file.string(), "--out", out.string(), "--jobs", "2"})), 0)
      << log();
  EXPECT_NE(log().find("4 runs: 4 complete (0 skipped as complete before), 0 failed, 0 "
                       "interrupted, 0 not started"),
            std::string::npos)
      << log();
  const SweepPlan plan = plan_sweep(file, out);
  ASSERT_EQ(plan.runs.size(), 4u);
  for (const SweepRun& r : plan.runs) {
    const std::optional<RunMarker> m = read_run_marker(r.folder);
    ASSERT_TRUE(m.has_value()) << r.name;
    EXPECT_EQ(m->status, RunStatus::complete) << r.name;
    EXPECT_EQ(m->scene_hash, r.scene_hash) << r.name;
    const Json s = Json::parse(read_file(r.folder / "summary.json"));
    EXPECT_NEAR(s["sim_time"].get<double>(), 2.0, 1e-9) << r.name;
    EXPECT_TRUE(fs::is_regular_file(out / "logs" / (r.name + ".log"))) << r.name;
    EXPECT_TRUE(staging_of(r.folder).empty()) << r.name;
  }
  // The last run is seed 2 in safe mode, and says how it was run.
  const Json last = Json::parse(read_file(plan.runs[3].folder / "summary.json"));
  EXPECT_EQ(last["seed"], 2);
  EXPECT_EQ(last["overrides"]["mode"], "safe");
  EXPECT_EQ(last["overrides"]["time.duration"], "2");
  EXPECT_NE(read_file(plan.runs[3].folder / "scene.yaml").find("mode: safe"), std::string::npos);
  EXPECT_EQ(last["command_line"][1], "run");

  std::map<std::string, std::int64_t> before;
  for (const SweepRun& r : plan.runs) {
    const auto m = mtimes(r.folder);
    before.insert(m.begin(), m.end());
    struct stat st {};
    ::stat(r.folder.c_str(), &st);
    before[r.folder.string()] = st.st_mtim.tv_sec * 1000000000LL + st.st_mtim.tv_nsec;
  }
  const auto t0 = Clock::now();
  ASSERT_EQ(exit_code(covsim({"sweep", file.string(), "--out", out.string(), "--jobs", "2"},
                             "again.log")),
            0)
      << log("again.log");
  EXPECT_LT(std::chrono::duration<double>(Clock::now() - t0).count(), 5.0);
  EXPECT_NE(log("again.log").find("4 runs: 4 complete (4 skipped as complete before), 0 failed"),
            std::string::npos)
      << log("again.log");
  std::map<std::string, std::int64_t> after;
  for (const SweepRun& r : plan.runs) {
    const auto m = mtimes(r.folder);
    after.insert(m.begin(), m.end());
    struct stat st {};
    ::stat(r.folder.c_str(), &st);
    after[r.folder.string()] = st.st_mtim.tv_sec * 1000000000LL + st.st_mtim.tv_nsec;
  }
  EXPECT_EQ(after, before);
}

TEST_F(SweepTest, AFailedRunIsReportedWhileTheOthersComplete) {
  const fs::path file = small_sweep("fail", "  seed: [1, 2, 3]\n");
  const fs::path out = root_ / "out";
  // Make the sweep's folder, then put a complete run of another scene where seed-2 goes: its
  // `covsim run --skip-complete` refuses it.
  ASSERT_EQ(exit_code(covsim({"sweep", file.string(), "--out", out.string(), "--emit", "parallel",
                              (root_ / "jobs.txt").string()})),
            0)
      << log();
  const fs::path taken = out / "seed-2";
  ASSERT_EQ(exit_code(covsim({"run", kSmall, "--out", taken.string(), "--duration", "0.3", "--seed",
                              "99", "--set", "outputs.plots=false", "--quiet"})),
            0)
      << log();
  const auto before = mtimes(taken);
  ASSERT_EQ(exit_code(covsim({"sweep", file.string(), "--out", out.string(), "--jobs", "2"})), 1)
      << log();
  const std::string text = log();
  EXPECT_NE(text.find("3 runs: 2 complete (0 skipped as complete before), 1 failed, 0 "
                      "interrupted, 0 not started"),
            std::string::npos)
      << text;
  EXPECT_NE(text.find("  failed: seed-2 (log " + (out / "logs" / "seed-2.log").string() + ")"),
            std::string::npos)
      << text;
  EXPECT_NE(text.find("run seed-2 failed (exit 2)"), std::string::npos) << text;
  EXPECT_NE(read_file(out / "logs" / "seed-2.log").find(taken.string()), std::string::npos)
      << read_file(out / "logs" / "seed-2.log");
  EXPECT_EQ(mtimes(taken), before);  // the other scene's run is untouched
  EXPECT_EQ(Json::parse(read_file(taken / "summary.json"))["seed"], 99);
  EXPECT_EQ(status_of(out / "seed-1"), RunStatus::complete);
  EXPECT_EQ(status_of(out / "seed-3"), RunStatus::complete);
}

// Interrupting the sweep stops the runs it started, which save marked interrupted; the
// runs not started stay so; the next invocation replaces the interrupted ones and completes.
TEST_F(SweepTest, SigintStopsTheStartedRunsAndARerunCompletesThem) {
  const fs::path file =
      write("long.yaml", "name: long\nbase: " + kPaper +
                             "\nset:\n  time.duration: 60\n  render.enabled: false\n"
                             "  outputs.plots: false\n  outputs.robot_heatmaps: false\n"
                             "axes:\n  seed: [1, 2, 3]\n");
  const fs::path out = root_ / "out";
  Child sweep({COVSIM_BINARY, "sweep", file.string(), "--out", out.string(), "--jobs", "2"},
              root_ / "sweep.log", root_);
  ASSERT_TRUE(poll_until([&] { return stepping(out / "seed-1") && stepping(out / "seed-2"); }, 30))
      << read_file(root_ / "sweep.log");
  ASSERT_EQ(::kill(sweep.pid(), SIGINT), 0);
  const std::optional<int> status = sweep.wait(30);
  ASSERT_TRUE(status.has_value()) << read_file(root_ / "sweep.log");
  EXPECT_EQ(exit_code(*status), 130) << read_file(root_ / "sweep.log");
  const std::string text = read_file(root_ / "sweep.log");
  EXPECT_NE(text.find("3 runs: 0 complete (0 skipped as complete before), 0 failed, 2 "
                      "interrupted, 1 not started"),
            std::string::npos)
      << text;
  for (const char* run : {"seed-1", "seed-2"}) {
    EXPECT_EQ(status_of(out / run), RunStatus::interrupted) << run;
    const Json s = Json::parse(read_file(out / run / "summary.json"));
    EXPECT_EQ(s["interrupted_by"], "SIGINT") << run;
    EXPECT_LT(s["sim_time"].get<double>(), 60.0) << run;
    EXPECT_TRUE(staging_of(out / run).empty()) << run;
  }
  EXPECT_FALSE(fs::exists(out / "seed-3"));
  EXPECT_TRUE(staging_of(out / "seed-3").empty());

  ASSERT_EQ(exit_code(covsim({"sweep", file.string(), "--out", out.string(), "--jobs", "2"},
                             "again.log", 90)),
            0)
      << log("again.log");
  EXPECT_NE(log("again.log").find("3 runs: 3 complete (0 skipped as complete before)"),
            std::string::npos)
      << log("again.log");
  for (const char* run : {"seed-1", "seed-2", "seed-3"}) {
    EXPECT_EQ(status_of(out / run), RunStatus::complete) << run;
    EXPECT_TRUE(Json::parse(read_file(out / run / "summary.json"))["interrupted_by"].is_null())
        << run;
  }
}

// A sweep killed outright (SIGKILL, an OOM kill) cannot forward anything: its runs still get
// SIGTERM from the kernel and save marked interrupted.
TEST_F(SweepTest, RunsOfASweepKilledOutrightStopAndSave) {
  const fs::path file = small_sweep("orphans", "  seed: [1, 2]\n", "2000");
  const fs::path out = root_ / "out";
  Child sweep({COVSIM_BINARY, "sweep", file.string(), "--out", out.string(), "--jobs", "2"},
              root_ / "sweep.log", root_);
  ASSERT_TRUE(poll_until([&] { return stepping(out / "seed-1") && stepping(out / "seed-2"); }, 30))
      << read_file(root_ / "sweep.log");
  // The runs' pids, from their staging folders `.<run>.partial-<host>-<pid>-<n>`: if they
  // outlive this test, they are killed at its end.
  std::vector<pid_t> runs;
  for (const char* run : {"seed-1", "seed-2"}) {
    for (const fs::path& st : staging_of(out / run)) {
      const std::string n = st.filename().string();
      const std::size_t last = n.rfind('-'), before = n.rfind('-', last - 1);
      runs.push_back(static_cast<pid_t>(std::stol(n.substr(before + 1, last - before - 1))));
    }
  }
  ASSERT_EQ(runs.size(), 2u);
  struct KillAtEnd {
    std::vector<pid_t> pids;
    std::string out;
    ~KillAtEnd() {
      for (pid_t p : pids) {
        // Only if that pid is still one of these runs, not a process that reused it.
        if (read_file("/proc/" + std::to_string(p) + "/cmdline").find(out) != std::string::npos)
          ::kill(p, SIGKILL);
      }
    }
  } kill_at_end{runs, out.string()};
  ASSERT_EQ(::kill(sweep.pid(), SIGKILL), 0);
  ASSERT_TRUE(sweep.wait(10).has_value());
  ASSERT_TRUE(
      poll_until([&] { return fs::exists(out / "seed-1") && fs::exists(out / "seed-2"); }, 20))
      << "the runs went on without their sweep";
  for (const char* run : {"seed-1", "seed-2"}) {
    // The marker is written last but one (before the rename): the folder is complete now.
    EXPECT_EQ(status_of(out / run), RunStatus::interrupted) << run;
    EXPECT_EQ(Json::parse(read_file(out / run / "summary.json"))["interrupted_by"], "SIGTERM")
        << run;
  }
}

}  // namespace
}  // namespace covsim
