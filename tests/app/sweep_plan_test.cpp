// The plan of a sweep: its runs are named by their values in axis order, and a value (or a
// `set` entry) that the base scene rejects is refused, with the sweep file's line, before
// anything is written.
#include "covsim/app/sweep_plan.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "app/sweep_fixture.hpp"

namespace covsim {
namespace {

using namespace sweep_test;

TEST_F(SweepTest, PlanNamesRunsByTheirValuesInAxisOrder) {
  const fs::path file =
      small_sweep("names", "  seed: {from: 2, to: 1, step: -1}\n  coverage.k_u: [0.2, 0.4]\n");
  const SweepPlan plan = plan_sweep(file, root_ / "out");
  std::vector<std::string> names;
  for (const SweepRun& r : plan.runs) names.push_back(r.name);
  EXPECT_EQ(names,
            (std::vector<std::string>{"seed-2_coverage.k_u-0.2", "seed-2_coverage.k_u-0.4",
                                      "seed-1_coverage.k_u-0.2", "seed-1_coverage.k_u-0.4"}));
  EXPECT_EQ(plan.out, root_ / "out");
  EXPECT_TRUE(plan.out.is_absolute());
  for (const SweepRun& r : plan.runs) {
    EXPECT_EQ(r.folder, plan.out / r.name);
    EXPECT_EQ(r.scene_hash.size(), 16u) << r.scene_hash;
  }
  EXPECT_EQ(plan.spec.base, fs::path(kSmall).lexically_normal());
  // The file's `out`, else output/sweeps/<name>, relative to the current folder.
  const fs::path cwd = fs::current_path();
  EXPECT_EQ(plan_sweep(file, std::nullopt).out, cwd / "output" / "sweeps" / "names");
  const fs::path with_out = write("with_out.yaml", read_file(file) + "out: elsewhere/x\n");
  EXPECT_EQ(plan_sweep(with_out, std::nullopt).out, cwd / "elsewhere" / "x");
  EXPECT_EQ(plan_sweep(with_out, root_ / "y").out, root_ / "y");
  // A value's characters that are not safe in a folder name become '_'.
  const fs::path odd = small_sweep("odd", "  coverage.k_u: [\"+0.3\", 2e-1]\n");
  const SweepPlan p = plan_sweep(odd, root_ / "odd");
  ASSERT_EQ(p.runs.size(), 2u);
  EXPECT_EQ(p.runs[0].name, "coverage.k_u-+0.3");
  EXPECT_EQ(p.runs[1].name, "coverage.k_u-2e-1");
}

TEST_F(SweepTest, RunsWriteNoReplayPageUnlessTheSweepAsks) {
  auto replay_values = [](const SweepPlan& plan) {
    std::vector<std::string> out;
    for (const SweepRun& r : plan.runs)
      for (const Override& o : r.overrides)
        if (o.path == "outputs.replay") out.push_back(o.value);
    return out;
  };
  const SweepPlan quiet = plan_sweep(small_sweep("quiet", "  seed: [1, 2]\n"), root_ / "q");
  EXPECT_EQ(replay_values(quiet), (std::vector<std::string>{"false", "false"}));
  const SweepPlan asked = plan_sweep(write("asked.yaml", "name: asked\nbase: " + kSmall +
                                                             "\nset: {outputs.replay: true}\n"
                                                             "axes:\n  seed: [1, 2]\n"),
                                     root_ / "a");
  EXPECT_EQ(replay_values(asked), (std::vector<std::string>{"true", "true"}));
  const SweepPlan axis =
      plan_sweep(small_sweep("axis", "  outputs.replay: [true, false]\n"), root_ / "x");
  EXPECT_EQ(replay_values(axis), (std::vector<std::string>{"true", "false"}));
}

// The message names the sweep file and the value's line, the axis, the value and the scene's
// reason, and the sweep writes nothing (its folder does not appear).
void expect_refused(const fs::path& file, int line, const std::string& axis,
                    const std::string& value, const std::string& reason) {
  try {
    (void)plan_sweep(file, std::nullopt);
    ADD_FAILURE() << "no error";
  } catch (const SceneError& e) {
    const std::string msg = e.what();
    EXPECT_EQ(msg.rfind(file.string() + ":" + std::to_string(line) + ": " + axis + ": ", 0), 0u)
        << msg;
    EXPECT_NE(msg.find(axis), std::string::npos) << msg;
    EXPECT_NE(msg.find("the value '" + value + "'"), std::string::npos) << msg;
    EXPECT_NE(msg.find(reason), std::string::npos) << msg;
  }
}

TEST_F(SweepTest, AValueTheSceneRejectsIsRefusedBeforeAnythingIsWritten) {
  const fs::path unknown = small_sweep("unknown", "  seed: [1, 2]\n  coverage.k_uu: [0.2]\n");
  expect_refused(unknown, 9, "axes.coverage.k_uu", "0.2", "k_uu");
  const fs::path bad = small_sweep("bad", "  seed: [1, 2]\n  sensing.range: [3, -1, 2]\n");
  expect_refused(bad, 9, "axes.sensing.range", "-1", "sensing.range");
  const fs::path word = small_sweep("word", "  mode:\n    - paper\n    - fast\n");
  expect_refused(word, 10, "axes.mode", "fast", "paper");
  // Through the binary: exit 2, the message on stderr, no sweep folder, no run started.
  for (const fs::path& f : {unknown, bad, word}) {
    const fs::path out = root_ / ("out_" + f.stem().string());
    EXPECT_EQ(exit_code(covsim({"sweep", f.string(), "--out", out.string(), "--jobs", "2"})), 2)
        << log();
    EXPECT_NE(log().find("covsim sweep: " + f.string() + ":"), std::string::npos) << log();
    EXPECT_NE(log().find(": axes."), std::string::npos) << log();
    EXPECT_FALSE(fs::exists(out));
  }
  // A range that counts down without a negative step, the same way.
  const fs::path down = small_sweep("down", "  seed: {from: 5, to: 1}\n");
  EXPECT_EQ(exit_code(covsim({"sweep", down.string(), "--out", (root_ / "d").string()})), 2)
      << log();
  EXPECT_NE(log().find(down.string() + ":8: axes.seed: the range from 5 to 1 counts down"),
            std::string::npos)
      << log();
  EXPECT_FALSE(fs::exists(root_ / "d"));
  // A bad sweep file itself: exit 2 too, naming file and line.
  const fs::path broken = write("broken.yaml", "base: " + kSmall + "\naxes:\n  seed: []\n");
  EXPECT_EQ(exit_code(covsim({"sweep", broken.string(), "--out", (root_ / "o").string()})), 2);
  EXPECT_NE(log().find(broken.string() + ":3: axes.seed: the axis has no values"),
            std::string::npos)
      << log();
  EXPECT_FALSE(fs::exists(root_ / "o"));
}

// A bad value in `set` is the set's fault: the message must say so rather than blame the
// first value of the first axis, which is fine.
TEST_F(SweepTest, ABadSetValueIsNamedAsTheSets) {
  const fs::path file =
      write("set.yaml", "base: " + kSmall + "\nset:\n  sensing.range: -1\naxes:\n  seed: [1, 2]\n");
  try {
    (void)plan_sweep(file, root_ / "out");
    ADD_FAILURE() << "no error";
  } catch (const SceneError& e) {
    const std::string msg = e.what();
    EXPECT_EQ(msg.rfind(file.string() + ":3: set.sensing.range: the value '-1' is rejected", 0), 0u)
        << msg;
    EXPECT_NE(msg.find("sensing.range: must be > 0"), std::string::npos) << msg;
    EXPECT_EQ(msg.find("the value '1' is rejected"), std::string::npos)
        << "blames the axis value seed = 1: " << msg;
  }
}

// Two values with different text but one meaning (0.3 and 0.30) make two runs of the same
// scene: twice the work, and the same run counted twice by `covsim report`.
TEST_F(SweepTest, TwoValuesThatMakeTheSameSceneAreRefused) {
  const fs::path file = small_sweep("same", "  coverage.k_u: [0.3, 0.30]\n");
  try {
    const SweepPlan plan = plan_sweep(file, root_ / "out");
    ASSERT_EQ(plan.runs.size(), 2u);
    ADD_FAILURE() << "two runs with one scene hash " << plan.runs[0].scene_hash << ": "
                  << plan.runs[0].name << " and " << plan.runs[1].name
                  << (plan.runs[0].scene_hash == plan.runs[1].scene_hash ? " (equal)" : "");
  } catch (const SceneError& e) {
    EXPECT_NE(std::string(e.what()).find("coverage.k_u"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace covsim
