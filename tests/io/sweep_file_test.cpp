// Sweep files: what a good file reads as (axes in order, ranges up and down, zip, set, Slurm
// resources), the order of the runs plan_sweep expands them to, and one test per kind of bad
// input, each checking that the message is `file:line: field: reason`.
#include "covsim/io/sweep_file.hpp"

#include <gtest/gtest.h>
#include <signal.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <new>
#include <string>
#include <vector>

#include "covsim/app/sweep_plan.hpp"
#include "support/files.hpp"

namespace covsim {
namespace {

namespace fs = std::filesystem;

const fs::path kSmall = fs::path(COVSIM_TEST_DIR) / "scenes" / "small.yaml";

// A fresh folder per test holding base.yaml (the small test scene), removed afterwards.
class SweepFileTest : public ::testing::Test {
 protected:
  void SetUp() override { fs::copy_file(kSmall, root_ / "base.yaml"); }

  fs::path write(const std::string& text, const std::string& name = "sweep.yaml") const {
    const fs::path p = root_ / name;
    fs::create_directories(p.parent_path());
    std::ofstream(p, std::ios::binary) << text;
    return p;
  }
  SweepSpec load(const std::string& text) const { return load_sweep(write(text)); }

  // The message of the SceneError that `text` must raise, or a test failure.
  std::string error_of(const std::string& text) const {
    try {
      load(text);
    } catch (const SceneError& e) {
      return e.what();
    }
    ADD_FAILURE() << "no error for\n" << text;
    return {};
  }
  // The message must be `<file>:<line>: <field>: ...<reason>...`.
  void expect_error(const std::string& text, int line, const std::string& field,
                    const std::string& reason) const {
    const std::string msg = error_of(text);
    const std::string head =
        (root_ / "sweep.yaml").string() + ":" + std::to_string(line) + ": " + field + ": ";
    EXPECT_EQ(msg.rfind(head, 0), 0u) << "expected it to start with '" << head << "':\n" << msg;
    EXPECT_NE(msg.find(reason), std::string::npos) << "expected '" << reason << "' in:\n" << msg;
  }

  const TempDir temp_{"sweep_file_" + test_name()};
  const fs::path root_ = temp_.path();
};

std::vector<std::string> names_of(const SweepPlan& plan) {
  std::vector<std::string> names;
  for (const SweepRun& r : plan.runs) names.push_back(r.name);
  return names;
}

// ---- good files --------------------------------------------------------------------------

TEST_F(SweepFileTest, ReadsEverySectionWithAxesInTheFilesOrder) {
  const SweepSpec s = load(R"(name: my.sweep-1
base: base.yaml
out: some/where
combine: product
set:
  time.duration: 2
  render.enabled: false
axes:
  seed: [3, 1, 2]
  mode: [safe, paper]
  coverage.k_u: ["0.25", 0.5]
slurm:
  time: "2-12:30:00"
  cpus_per_task: 4
  mem: 512M
  partition: short-q.1
  sbatch: [--qos=low, --account=proj]
  setup:
    - module load gcc/12
    - source "$HOME/venvs/covsim/bin/activate"
    - export OMP_NUM_THREADS=1
)");
  EXPECT_EQ(s.name, "my.sweep-1");
  EXPECT_TRUE(fs::equivalent(s.base, root_ / "base.yaml"));
  ASSERT_TRUE(s.out.has_value());
  EXPECT_EQ(*s.out, fs::path("some/where"));
  EXPECT_EQ(s.combine, SweepCombine::product);
  ASSERT_EQ(s.set.size(), 2u);
  EXPECT_EQ(s.set[0].path, "time.duration");
  EXPECT_EQ(s.set[0].value, "2");
  EXPECT_EQ(s.set[1].path, "render.enabled");
  EXPECT_EQ(s.set[1].value, "false");
  ASSERT_EQ(s.axes.size(), 3u);
  EXPECT_EQ(s.axes[0].key, "seed");
  EXPECT_EQ(s.axes[0].values, (std::vector<std::string>{"3", "1", "2"}));  // not sorted
  EXPECT_EQ(s.axes[1].key, "mode");
  EXPECT_EQ(s.axes[1].values, (std::vector<std::string>{"safe", "paper"}));
  EXPECT_EQ(s.axes[2].key, "coverage.k_u");
  EXPECT_EQ(s.axes[2].values, (std::vector<std::string>{"0.25", "0.5"}));
  EXPECT_EQ(s.slurm.time, "2-12:30:00");
  EXPECT_EQ(s.slurm.cpus_per_task, 4);
  EXPECT_EQ(s.slurm.mem, "512M");
  ASSERT_TRUE(s.slurm.partition.has_value());
  EXPECT_EQ(*s.slurm.partition, "short-q.1");
  EXPECT_EQ(s.slurm.sbatch, (std::vector<std::string>{"--qos=low", "--account=proj"}));
  EXPECT_EQ(s.slurm.setup, (std::vector<std::string>{"module load gcc/12",
                                                     "source \"$HOME/venvs/covsim/bin/activate\"",
                                                     "export OMP_NUM_THREADS=1"}));
}

TEST_F(SweepFileTest, DefaultsNameFromTheFileAndBaseFromTheSweepFilesFolder) {
  // The base is found next to the sweep file, whatever the current folder.
  const fs::path file = write("base: ../base.yaml\naxes: {seed: [1]}\n", "sub/seeds_v2.yaml");
  const SweepSpec s = load_sweep(file);
  EXPECT_EQ(s.name, "seeds_v2");
  EXPECT_TRUE(fs::equivalent(s.base, root_ / "base.yaml"));
  EXPECT_FALSE(s.out.has_value());
  EXPECT_EQ(s.combine, SweepCombine::product);
  EXPECT_TRUE(s.set.empty());
  EXPECT_EQ(s.slurm.time, "01:00:00");
  EXPECT_EQ(s.slurm.cpus_per_task, 1);
  EXPECT_EQ(s.slurm.mem, "2G");
  EXPECT_FALSE(s.slurm.partition.has_value());
  EXPECT_TRUE(s.slurm.sbatch.empty());
  EXPECT_TRUE(s.slurm.setup.empty());
}

TEST_F(SweepFileTest, RangesCountUpAndDownByTheirStep) {
  const SweepSpec s = load(R"(base: base.yaml
axes:
  a: {from: 1, to: 6, step: 2}
  b: {from: 5, to: 1, step: -2}
  c: {from: 3, to: 1, step: -1}
  d: {from: -2, to: 2, step: 2}
  e: {from: 7, to: 7}
  f: {from: 1, to: 9, step: 4}
  g: {from: 10, to: 1, step: -4}
)");
  ASSERT_EQ(s.axes.size(), 7u);
  using V = std::vector<std::string>;
  EXPECT_EQ(s.axes[0].values, (V{"1", "3", "5"}));  // 6 is not on the step
  EXPECT_EQ(s.axes[1].values, (V{"5", "3", "1"}));
  EXPECT_EQ(s.axes[2].values, (V{"3", "2", "1"}));
  EXPECT_EQ(s.axes[3].values, (V{"-2", "0", "2"}));
  EXPECT_EQ(s.axes[4].values, (V{"7"}));
  EXPECT_EQ(s.axes[5].values, (V{"1", "5", "9"}));
  EXPECT_EQ(s.axes[6].values, (V{"10", "6", "2"}));
}

TEST_F(SweepFileTest, ExactlyTheLimitOfRunsIsAccepted) {
  const SweepSpec s = load(R"(base: base.yaml
axes:
  a: {from: 1, to: 100}
  b: {from: 1, to: 100}
)");
  EXPECT_EQ(s.axes[0].values.size() * s.axes[1].values.size(), kMaxSweepRuns);
  const SweepSpec one = load("base: base.yaml\naxes:\n  a: {from: 1, to: 10000}\n");
  EXPECT_EQ(one.axes[0].values.size(), kMaxSweepRuns);
  EXPECT_EQ(one.axes[0].values.back(), "10000");
}

TEST_F(SweepFileTest, ProductRunsInOrderWithTheFirstAxisSlowest) {
  const fs::path file = write(R"(base: base.yaml
set: {time.duration: 1}
axes:
  seed: [2, 1]
  mode: [paper, safe]
  world: [kinematic, bullet]
)");
  const SweepPlan plan = plan_sweep(file, root_ / "out");
  EXPECT_EQ(names_of(plan), (std::vector<std::string>{
                                "seed-2_mode-paper_world-kinematic",
                                "seed-2_mode-paper_world-bullet",
                                "seed-2_mode-safe_world-kinematic",
                                "seed-2_mode-safe_world-bullet",
                                "seed-1_mode-paper_world-kinematic",
                                "seed-1_mode-paper_world-bullet",
                                "seed-1_mode-safe_world-kinematic",
                                "seed-1_mode-safe_world-bullet",
                            }));
  // Each run's overrides: the set first, then its axis values in axis order, then no replay
  // page (the sweep does not ask for one).
  const SweepRun& r = plan.runs[5];
  ASSERT_EQ(r.overrides.size(), 5u);
  EXPECT_EQ(r.overrides[0].path, "time.duration");
  EXPECT_EQ(r.overrides[1].path, "seed");
  EXPECT_EQ(r.overrides[1].value, "1");
  EXPECT_EQ(r.overrides[2].path, "mode");
  EXPECT_EQ(r.overrides[2].value, "paper");
  EXPECT_EQ(r.overrides[3].path, "world");
  EXPECT_EQ(r.overrides[3].value, "bullet");
  EXPECT_EQ(r.overrides[4].path, "outputs.replay");
  EXPECT_EQ(r.overrides[4].value, "false");
  EXPECT_EQ(r.folder, (root_ / "out" / r.name));
  // Every run is a different scene.
  for (std::size_t i = 0; i < plan.runs.size(); ++i) {
    EXPECT_EQ(plan.runs[i].scene_hash.size(), plan.runs[0].scene_hash.size());
    for (std::size_t j = 0; j < i; ++j)
      EXPECT_NE(plan.runs[i].scene_hash, plan.runs[j].scene_hash) << i << " " << j;
  }
}

TEST_F(SweepFileTest, ZipPairsTheAxesValueByValue) {
  const fs::path file = write(R"(base: base.yaml
combine: zip
axes:
  seed: {from: 3, to: 1, step: -1}
  coverage.k_u: [0.1, 0.2, 0.3]
)");
  const SweepPlan plan = plan_sweep(file, root_ / "out");
  EXPECT_EQ(plan.spec.combine, SweepCombine::zip);
  EXPECT_EQ(names_of(plan),
            (std::vector<std::string>{"seed-3_coverage.k_u-0.1", "seed-2_coverage.k_u-0.2",
                                      "seed-1_coverage.k_u-0.3"}));
  EXPECT_EQ(plan.runs[2].overrides[0].value, "1");
  EXPECT_EQ(plan.runs[2].overrides[1].value, "0.3");
}

// ---- bad input: one test per kind, each naming file, line, field and reason --------------

TEST_F(SweepFileTest, EmptyAxis) {
  expect_error("base: base.yaml\naxes:\n  seed: []\n", 3, "axes.seed", "the axis has no values");
  expect_error("base: base.yaml\naxes: {}\n", 2, "axes", "at least one axis");
  expect_error("base: base.yaml\naxes:\n  seed: 3\n", 3, "axes.seed",
               "expected a list of values or a range");
}

TEST_F(SweepFileTest, MissingAxes) {
  expect_error("base: base.yaml\nname: x\n", 1, "axes", "missing: a sweep needs at least one axis");
}

TEST_F(SweepFileTest, DuplicateAxis) {
  expect_error("base: base.yaml\naxes:\n  seed: [1, 2]\n  mode: [paper]\n  seed: [3]\n", 5,
               "axes.seed", "duplicate axis 'seed'");
}

TEST_F(SweepFileTest, ZipOfUnequalLength) {
  expect_error("base: base.yaml\ncombine: zip\naxes:\n  seed: [1, 2, 3]\n  mode: [paper, safe]\n",
               4, "axes",
               "combine: zip needs axes of equal length, but seed has 3 values and mode has 2");
  expect_error("base: base.yaml\ncombine: zipped\naxes: {seed: [1]}\n", 2, "combine",
               "must be one of product | zip, got 'zipped'");
}

TEST_F(SweepFileTest, MissingBase) {
  expect_error("name: x\naxes: {seed: [1]}\n", 1, "base", "missing: the scene file");
}

TEST_F(SweepFileTest, BaseNotFound) {
  expect_error("axes: {seed: [1]}\nbase: nowhere.yaml\n", 2, "base",
               "no scene file at '" + (root_ / "nowhere.yaml").string() + "'");
}

// A base that exists but is no scene file is named for what it is.
TEST_F(SweepFileTest, BaseThatIsAFolderADeviceOrTheSweepFileItself) {
  fs::create_directories(root_ / "a_folder");
  expect_error("axes: {seed: [1]}\nbase: a_folder\n", 2, "base",
               "'" + (root_ / "a_folder").string() + "' is a folder; base names the scene file");
  expect_error("axes: {seed: [1]}\nbase: /dev/zero\n", 2, "base",
               "'/dev/zero' is not a regular file");
  expect_error("base: sweep.yaml\naxes: {seed: [1]}\n", 1, "base",
               "is this sweep file itself; base names the scene file the sweep varies");
  expect_error("axes: {seed: [1]}\nbase: ./sweep.yaml\n", 2, "base", "is this sweep file itself");
  fs::create_symlink("sweep.yaml", root_ / "link.yaml");
  expect_error("axes: {seed: [1]}\nbase: link.yaml\n", 2, "base", "is this sweep file itself");
  // Without any set: the message says nothing of one.
  const std::string msg = error_of("base: sweep.yaml\naxes: {seed: [1]}\n");
  EXPECT_EQ(msg.find("set"), std::string::npos) << msg;
}

// What the base scene refuses is named with its line in the sweep file: the value, the set
// entry, the axes for a combination, the base for a scene that does not load.
TEST_F(SweepFileTest, WhatTheBaseSceneRefusesIsNamedWithItsLine) {
  const std::string file = (root_ / "sweep.yaml").string();
  const auto refused = [&](const std::string& text, const std::string& head,
                           const std::string& reason) {
    const fs::path f = write(text);
    try {
      (void)plan_sweep(f, root_ / "out");
      ADD_FAILURE() << "no error for\n" << text;
    } catch (const SceneError& e) {
      const std::string msg = e.what();
      EXPECT_EQ(msg.rfind(file + head, 0), 0u) << msg;
      EXPECT_NE(msg.find(reason), std::string::npos) << msg;
    }
  };
  refused("base: base.yaml\naxes:\n  seed: [1, 2]\n  sensing.range:\n    - 3\n    - -1\n",
          ":6: axes.sensing.range: the value '-1' is rejected by the base scene: ",
          "sensing.range: must be > 0");
  refused("base: base.yaml\naxes:\n  seed: [1]\n  robots.rear_rays: {from: 1, to: 3}\n",
          ":4: axes.robots.rear_rays: the value '1' is rejected", "[2, 1024]");
  refused(
      "base: base.yaml\nset:\n  render.enabled: false\n  sensing.range: -1\naxes:\n  seed: [1]\n",
      ":4: set.sensing.range: the value '-1' is rejected by the base scene: ",
      "sensing.range: must be > 0");
  // Each value alone is fine; together they are not.
  refused("base: base.yaml\naxes:\n  avoidance.r: [2.9]\n  avoidance.detection_radius: [2.5]\n",
          ":3: axes: the run avoidance.r = 2.9, avoidance.detection_radius = 2.5 is rejected",
          "must exceed avoidance.r");
  write("domain: {min: [0, 0], max: [10, 10]}\n", "bad_base.yaml");
  refused("axes:\n  seed: [1]\nbase: bad_base.yaml\n",
          ":3: base: the scene '" + (root_ / "bad_base.yaml").string() + "' is rejected: ",
          "grid: missing required field");
}

TEST_F(SweepFileTest, ValueNotScalar) {
  expect_error("base: base.yaml\naxes:\n  seed: [1, [2, 3]]\n", 3, "axes.seed[1]",
               "a value must be a single YAML scalar, got a list");
  expect_error("base: base.yaml\naxes:\n  seed:\n    - 1\n    - {a: 2}\n", 5, "axes.seed[1]",
               "got a map");
  expect_error("base: base.yaml\naxes:\n  seed: [1, ~]\n", 3, "axes.seed[1]", "got no value");
  expect_error("base: base.yaml\nset:\n  seed: [1]\naxes: {mode: [paper]}\n", 3, "set.seed",
               "a value must be a single YAML scalar, got a list");
}

TEST_F(SweepFileTest, DuplicateValue) {
  expect_error("base: base.yaml\naxes:\n  seed: [1, 2, 1]\n", 3, "axes.seed",
               "the value '1' is listed twice");
}

TEST_F(SweepFileTest, TooManyRuns) {
  expect_error("base: base.yaml\naxes:\n  a: {from: 1, to: 101}\n  b: {from: 1, to: 100}\n", 3,
               "axes", "the product of the axes has more than 10000 runs");
  expect_error("base: base.yaml\naxes:\n  seed: {from: 1, to: 10001}\n", 3, "axes.seed",
               "the range has 10001 values, more than the 10000 runs");
  expect_error("base: base.yaml\naxes:\n  seed: {from: 0, to: -20000, step: -2}\n", 3, "axes.seed",
               "the range has 10001 values");
}

// A range whose length does not fit in a long long must be refused like any long range. It
// is read in a child process with 1 GiB of address space (not under ASan) and 20 s: when the
// count wraps around, reading it runs on, filling memory, so the child reports how it ended.
TEST_F(SweepFileTest, RangeLongerThanALongLongIsRefused) {
  const fs::path file =
      write("base: base.yaml\naxes:\n  seed: {from: 0, to: 9223372036854775807}\n");
  const fs::path result = root_ / "result.txt";
  const pid_t child = ::fork();
  if (child == 0) {
#if !defined(__SANITIZE_ADDRESS__)  // ASan reserves terabytes of address space up front
    const rlimit limit{1ul << 30, 1ul << 30};
    ::setrlimit(RLIMIT_AS, &limit);
#endif
    std::string what;
    try {
      const SweepSpec s = load_sweep(file);
      what = "no error: " + std::to_string(s.axes[0].values.size()) + " values";
    } catch (const SceneError& e) {
      what = std::string("SceneError: ") + e.what();
    } catch (const std::bad_alloc&) {
      what = "std::bad_alloc: it filled 1 GiB of memory";
    }
    std::ofstream(result) << what;
    ::_exit(0);
  }
  int status = 0;
  for (int i = 0; i < 2000 && ::waitpid(child, &status, WNOHANG) == 0; ++i) ::usleep(10000);
  if (::waitpid(child, &status, WNOHANG) == 0) {
    ::kill(child, SIGKILL);
    ::waitpid(child, &status, 0);
  }
  std::string what = read_file(result);
  if (what.empty()) what = "nothing within 20 s";
  const std::string head = "SceneError: " + file.string() + ":3: axes.seed: ";
  EXPECT_EQ(what.rfind(head, 0), 0u) << what;
  EXPECT_NE(what.find("values, more than the 10000 runs"), std::string::npos) << what;
}

// The span of a range may exceed a long long while its values fit: they are still counted.
TEST_F(SweepFileTest, RangeWithAWideSpanCountsItsValues) {
  const SweepSpec s = load(
      "base: base.yaml\naxes:\n  seed: {from: -9223372036854775807, to: 9223372036854775807, "
      "step: 1000000000000000000}\n");
  ASSERT_EQ(s.axes[0].values.size(), 19u);
  EXPECT_EQ(s.axes[0].values.front(), "-9223372036854775807");
  EXPECT_EQ(s.axes[0].values.back(), "8776627963145224193");
}

// {from: 5, to: 1} is most likely a slip: counting down is asked for with a negative step.
TEST_F(SweepFileTest, ARangeThatCountsDownNeedsANegativeStep) {
  expect_error("base: base.yaml\naxes:\n  mode: [paper]\n  seed: {from: 5, to: 1}\n", 4,
               "axes.seed", "the range from 5 to 1 counts down; give a negative step (step: -1)");
  EXPECT_EQ(load("base: base.yaml\naxes:\n  seed: {from: 5, to: 1, step: -1}\n").axes[0].values,
            (std::vector<std::string>{"5", "4", "3", "2", "1"}));
}

TEST_F(SweepFileTest, BadRange) {
  expect_error("base: base.yaml\naxes:\n  seed: {from: 1, to: 5, step: 0}\n", 3, "axes.seed.step",
               "the step of a range may not be 0");
  expect_error("base: base.yaml\naxes:\n  seed: {from: 1, to: 5, step: -1}\n", 3, "axes.seed",
               "the range from 1 to 5 by step -1 is empty");
  expect_error("base: base.yaml\naxes:\n  seed: {from: 5, to: 1, step: 2}\n", 3, "axes.seed",
               "is empty");
  expect_error("base: base.yaml\naxes:\n  seed: {from: 1}\n", 3, "axes.seed",
               "a range needs 'from' and 'to'");
  expect_error("base: base.yaml\naxes:\n  seed: {from: 1, to: 2.5}\n", 3, "axes.seed.to",
               "expected an integer, got '2.5'");
  expect_error("base: base.yaml\naxes:\n  seed: {from: 1, to: 3, by: 1}\n", 3, "axes.seed.by",
               "unknown key 'by'");
}

TEST_F(SweepFileTest, BadSlurmTime) {
  for (const char* t : {"1:2", "0", "abc", "1-", "10:00:00; rm -rf ~", "-5", "1:00:00:00"}) {
    SCOPED_TRACE(t);
    expect_error(std::string("base: base.yaml\naxes: {seed: [1]}\nslurm:\n  time: \"") + t + "\"\n",
                 4, "slurm.time", "is not a Slurm time limit");
  }
  for (const char* t : {"30", "10:00", "01:00:00", "2-12", "2-12:30", "2-12:30:00"}) {
    SCOPED_TRACE(t);
    EXPECT_EQ(
        load(std::string("base: base.yaml\naxes: {seed: [1]}\nslurm: {time: \"") + t + "\"}\n")
            .slurm.time,
        t);
  }
}

TEST_F(SweepFileTest, BadSlurmMem) {
  for (const char* m : {"2GB", "0", "-1G", "1.5G", "G", "2g ", "2G;id"}) {
    SCOPED_TRACE(m);
    expect_error(std::string("base: base.yaml\naxes: {seed: [1]}\nslurm:\n  mem: \"") + m + "\"\n",
                 4, "slurm.mem", "is not a Slurm memory size");
  }
  EXPECT_EQ(load("base: base.yaml\naxes: {seed: [1]}\nslurm: {mem: 1024}\n").slurm.mem, "1024");
}

TEST_F(SweepFileTest, BadSbatchOption) {
  for (const char* o : {"--account=a;rm -rf ~", "-p debug", "--comment=$(id)", "--x=`id`",
                        "--qos=low && id", "--x=a|b", "qos=low", "--x='a'"}) {
    SCOPED_TRACE(o);
    std::string quoted;
    for (const char* c = o; *c; ++c) quoted += (*c == '"' ? "\\\"" : std::string(1, *c));
    expect_error(
        "base: base.yaml\naxes: {seed: [1]}\nslurm:\n  sbatch:\n    - --qos=low\n    - \"" +
            quoted + "\"\n",
        6, "slurm.sbatch[1]", "is not one sbatch option");
  }
  // A line break would start a shell line in the script.
  expect_error("base: base.yaml\naxes: {seed: [1]}\nslurm:\n  sbatch: [\"--qos=low\\nrm -rf ~\"]\n",
               4, "slurm.sbatch[0]", "is not one sbatch option");
}

// slurm.setup is written into the script line by line: a list of one-line strings only.
TEST_F(SweepFileTest, BadSlurmSetup) {
  const std::string head = "base: base.yaml\naxes: {seed: [1]}\nslurm:\n";
  expect_error(head + "  setup: module load gcc\n", 4, "slurm.setup",
               "expected a list of shell lines");
  expect_error(head + "  setup: {module: gcc}\n", 4, "slurm.setup",
               "expected a list of shell lines");
  expect_error(head + "  setup:\n    - module load gcc\n    - {export: X=1}\n", 6, "slurm.setup[1]",
               "expected a shell line (a string)");
  expect_error(head + "  setup:\n    - [module, load]\n", 5, "slurm.setup[0]",
               "expected a shell line (a string)");
  expect_error(head + "  setup:\n    - ~\n", 5, "slurm.setup[0]", "expected a shell line");
  expect_error(head + "  setup: [\"module load gcc\\nrm -rf ~\"]\n", 4, "slurm.setup[0]",
               "holds a line break");
  expect_error(head + "  setup:\n    - |\n      module load gcc\n      id\n", 5, "slurm.setup[0]",
               "holds a line break");
  expect_error(head + "  setup: [\"cd /scratch\\r\"]\n", 4, "slurm.setup[0]", "holds a line break");
  EXPECT_EQ(load(head + "  setup: []\n").slurm.setup, std::vector<std::string>{});
}

TEST_F(SweepFileTest, BadSlurmCpusPartitionOrKey) {
  expect_error("base: base.yaml\naxes: {seed: [1]}\nslurm:\n  cpus_per_task: 0\n", 4,
               "slurm.cpus_per_task", "must be an integer in [1, 256]");
  expect_error("base: base.yaml\naxes: {seed: [1]}\nslurm:\n  cpus_per_task: 257\n", 4,
               "slurm.cpus_per_task", "[1, 256]");
  expect_error("base: base.yaml\naxes: {seed: [1]}\nslurm:\n  partition: \"a b\"\n", 4,
               "slurm.partition", "is not a partition name");
  expect_error("base: base.yaml\naxes: {seed: [1]}\nslurm:\n  gpus: 1\n", 4, "slurm.gpus",
               "unknown key 'gpus'");
}

TEST_F(SweepFileTest, AxisAlsoInSet) {
  expect_error("base: base.yaml\nset:\n  seed: 3\naxes:\n  mode: [paper]\n  seed: [1, 2]\n", 5,
               "axes.seed", "'seed' is both swept and fixed in set: keep one");
}

TEST_F(SweepFileTest, BadName) {
  for (const char* n : {"a b", ".hidden", "../up", "a/b", "a;b", "\"\""}) {
    SCOPED_TRACE(n);
    expect_error(std::string("axes: {seed: [1]}\nname: ") + n + "\nbase: base.yaml\n", 2, "name",
                 "may not name a folder and a job");
  }
}

TEST_F(SweepFileTest, BadKeys) {
  expect_error("base: base.yaml\naxis: {seed: [1]}\n", 2, "axis", "unknown key 'axis'");
  expect_error("base: base.yaml\naxes:\n  \"seed; rm\": [1]\n", 3, "axes.seed; rm",
               "is not a scene key path");
  expect_error("base: base.yaml\nset:\n  \"a b\": 1\naxes: {seed: [1]}\n", 3, "set.a b",
               "is not a scene key path");
  expect_error("base: base.yaml\nout: \"\"\naxes: {seed: [1]}\n", 2, "out",
               "the folder name is empty");
}

TEST_F(SweepFileTest, UnreadableOrMalformedFile) {
  const fs::path missing = root_ / "missing.yaml";
  try {
    load_sweep(missing);
    ADD_FAILURE() << "no error";
  } catch (const SceneError& e) {
    EXPECT_EQ(std::string(e.what()),
              missing.string() + ": cannot open sweep file: " + std::string(std::strerror(ENOENT)));
  }
  EXPECT_THROW(load_sweep(root_), SceneError);  // a folder
  const std::string syntax = error_of("base: base.yaml\naxes: {seed: [1, 2}\n");
  EXPECT_EQ(syntax.rfind((root_ / "sweep.yaml").string() + ":2:", 0), 0u) << syntax;
  EXPECT_NE(syntax.find("YAML syntax error"), std::string::npos) << syntax;
  // Nesting deeper than any sweep needs: refused at the bracket, before yaml-cpp recurses.
  const std::string deep = error_of("base: base.yaml\naxes:\n  seed: " + std::string(100000, '['));
  EXPECT_EQ(deep.rfind((root_ / "sweep.yaml").string() + ":3:73: ", 0), 0u) << deep;
  EXPECT_NE(deep.find("nested deeper than 64 levels"), std::string::npos) << deep;
  const std::string list = error_of("- base.yaml\n- seed\n");
  EXPECT_EQ(list.rfind((root_ / "sweep.yaml").string() + ": a sweep file is a map", 0), 0u) << list;
}

}  // namespace
}  // namespace covsim
