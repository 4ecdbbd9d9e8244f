// `covsim sweep` end to end through the binary: the plan names its runs and refuses a value
// the scene rejects before anything is written; the GNU parallel list and the Slurm script
// hold one working command per run; local --jobs runs every run, skips complete ones on a
// re-run, reports a failed one, and on SIGINT (or its own death) stops its runs, which save
// marked interrupted and complete on the next invocation.
#include "app/sweep_plan.hpp"

#include <gtest/gtest.h>
#include <signal.h>
#include <sys/stat.h>
#include <sys/wait.h>

#include <algorithm>
#include <cctype>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "io/output_dir.hpp"
#include "support/child_process.hpp"
#include "support/files.hpp"

namespace covsim {
namespace {

namespace fs = std::filesystem;
using Json = nlohmann::json;
using Clock = std::chrono::steady_clock;

const std::string kSmall = std::string(COVSIM_TEST_DIR) + "/scenes/small.yaml";
const std::string kPaper = std::string(COVSIM_SOURCE_DIR) + "/scenes/panagou2015.yaml";

std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> lines;
  std::istringstream in(text);
  for (std::string l; std::getline(in, l);) lines.push_back(l);
  return lines;
}

std::optional<RunStatus> status_of(const fs::path& run) {
  const std::optional<RunMarker> m = read_run_marker(run);
  if (!m) return std::nullopt;
  return m->status;
}

// Each path below `dir` (logs aside) with its mtime: to show that a re-run touched nothing.
std::map<std::string, std::int64_t> mtimes(const fs::path& dir) {
  std::map<std::string, std::int64_t> out;
  for (const auto& e : fs::recursive_directory_iterator(dir)) {
    struct stat st {};
    ::lstat(e.path().c_str(), &st);
    out[e.path().string()] =
        static_cast<std::int64_t>(st.st_mtim.tv_sec) * 1000000000 + st.st_mtim.tv_nsec;
  }
  return out;
}

// A fresh folder per test, removed afterwards; sweeps run in it as their current folder.
class SweepTest : public ::testing::Test {
 protected:
  fs::path write(const std::string& name, const std::string& text) const {
    const fs::path p = root_ / name;
    std::ofstream(p, std::ios::binary) << text;
    return p;
  }
  // A sweep of the small scene, 2 s a run, over `axes` (YAML lines under `axes:`).
  fs::path small_sweep(const std::string& name, const std::string& axes,
                       const std::string& duration = "2") const {
    return write(name + ".yaml", "name: " + name + "\nbase: " + kSmall +
                                     "\nset:\n  time.duration: " + duration +
                                     "\n  outputs.plots: false\n  render.enabled: false\n"
                                     "axes:\n" +
                                     axes);
  }
  // `covsim args...` in root_ to its end: the wait status; its output goes to `log_name`.
  int covsim(const std::vector<std::string>& args, const std::string& log_name = "covsim.log",
             double timeout_s = 60) const {
    std::vector<std::string> argv{COVSIM_BINARY};
    argv.insert(argv.end(), args.begin(), args.end());
    return run_to_end(argv, root_ / log_name, root_, timeout_s);
  }
  std::string log(const std::string& log_name = "covsim.log") const {
    return read_file(root_ / log_name);
  }

  const TempDir temp_{"sweep_test_" + test_name()};
  const fs::path root_ = temp_.path();
};

// ---- the plan ------------------------------------------------------------------------------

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

TEST_F(SweepTest, DryRunListsTheRunsAndWritesNothing) {
  const fs::path file = small_sweep("dry", "  seed: [1, 2]\n");
  const fs::path out = root_ / "out";
  ASSERT_EQ(exit_code(covsim({"sweep", file.string(), "--out", out.string(), "--dry-run"})), 0)
      << log();
  const std::string text = log();
  EXPECT_NE(text.find("sweep dry: 2 runs into " + out.string()), std::string::npos) << text;
  EXPECT_NE(text.find("seed-1\n"), std::string::npos) << text;
  EXPECT_NE(text.find("--out " + (out / "seed-2").string() + " "), std::string::npos) << text;
  EXPECT_FALSE(fs::exists(out));
  // A complete run is marked so (in a folder the sweep would take: its marker, as the sweep
  // writes it, and the run).
  fs::create_directories(out);
  std::ofstream(out / ".covsim-sweep") << "covsim sweep\nname: dry\n";
  ASSERT_EQ(exit_code(covsim({"run", kSmall, "--out", (out / "seed-2").string(), "--set",
                              "time.duration=2", "--set", "outputs.plots=false", "--set",
                              "render.enabled=false", "--seed", "2", "--quiet"})),
            0)
      << log();
  ASSERT_EQ(exit_code(covsim({"sweep", file.string(), "--out", out.string(), "--dry-run"})), 0);
  EXPECT_NE(log().find("seed-2  (complete)"), std::string::npos) << log();
  EXPECT_EQ(log().find("seed-1  (complete)"), std::string::npos) << log();
  EXPECT_EQ(std::distance(fs::directory_iterator(out), fs::directory_iterator()), 2);
}

// ---- --emit parallel and --emit slurm ------------------------------------------------------

TEST_F(SweepTest, ParallelListHasOneLinePerRunThatRunsUnderBash) {
  const fs::path file = small_sweep("par", "  seed: [1, 2, 3]\n", "0.3");
  const fs::path out = root_ / "my sweep";  // a space: the lines must quote it
  const fs::path jobs = root_ / "jobs.txt";
  ASSERT_EQ(exit_code(covsim({"sweep", file.string(), "--out", out.string(), "--emit", "parallel",
                              jobs.string()})),
            0)
      << log();
  EXPECT_NE(log().find("3 runs written to " + jobs.string()), std::string::npos) << log();
  const std::vector<std::string> lines = lines_of(read_file(jobs));
  ASSERT_EQ(lines.size(), 3u) << read_file(jobs);
  const SweepPlan plan = plan_sweep(file, out);
  for (std::size_t i = 0; i < lines.size(); ++i) {
    EXPECT_EQ(lines[i].rfind(std::string(COVSIM_BINARY) + " run ", 0), 0u) << lines[i];
    EXPECT_NE(lines[i].find("'" + plan.runs[i].folder.string() + "'"), std::string::npos)
        << lines[i];
    EXPECT_NE(lines[i].find("--skip-complete"), std::string::npos) << lines[i];
    EXPECT_NE(lines[i].find("2>&1"), std::string::npos) << lines[i];
  }
  // The sweep's folder is ready for them: marker, the file as it was, the run list, logs/.
  EXPECT_TRUE(fs::is_directory(out / "logs"));
  EXPECT_EQ(read_file(out / "sweep.yaml"), read_file(file));
  EXPECT_EQ(read_file(out / ".covsim-sweep"), "covsim sweep\nname: par\n");
  const std::vector<std::string> csv = lines_of(read_file(out / "runs.csv"));
  ASSERT_EQ(csv.size(), 4u);
  EXPECT_EQ(csv[0], "run,folder,scene_hash,seed");
  EXPECT_EQ(csv[2],
            "seed-2," + plan.runs[1].folder.string() + "," + plan.runs[1].scene_hash + ",2");

  // One line, as GNU parallel would run it.
  const std::string cmd = "cd " + root_.string() + " && bash -c " + "'" + [&] {
    std::string q;
    for (char c : lines[1]) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
    return q;
  }() + "'";
  ASSERT_EQ(std::system(cmd.c_str()), 0) << lines[1];
  const fs::path run = plan.runs[1].folder;
  const std::optional<RunMarker> m = read_run_marker(run);
  ASSERT_TRUE(m.has_value());
  EXPECT_EQ(m->status, RunStatus::complete);
  EXPECT_EQ(m->scene_hash, plan.runs[1].scene_hash);  // the very run the plan names
  EXPECT_TRUE(fs::exists(out / "logs" / "seed-2.log"));
  EXPECT_FALSE(fs::exists(plan.runs[0].folder));
  EXPECT_FALSE(fs::exists(plan.runs[2].folder));
  // Again: skipped, untouched.
  const auto before = mtimes(run);
  ASSERT_EQ(std::system(cmd.c_str()), 0);
  EXPECT_EQ(mtimes(run), before);
  // A local sweep over the same folder now runs only the two others.
  ASSERT_EQ(exit_code(covsim({"sweep", file.string(), "--out", out.string(), "--jobs", "2"})), 0)
      << log();
  EXPECT_NE(log().find("3 complete (1 skipped as complete before)"), std::string::npos) << log();
}

TEST_F(SweepTest, EmitRefusesToReplaceAFileWithoutOverwriteAndChecksItsOptions) {
  const fs::path file = small_sweep("emit", "  seed: [1, 2]\n", "0.3");
  const fs::path out = root_ / "out";
  const fs::path jobs = write("jobs.txt", "mine\n");
  EXPECT_EQ(exit_code(covsim({"sweep", file.string(), "--out", out.string(), "--emit", "parallel",
                              jobs.string()})),
            2);
  EXPECT_NE(log().find("--overwrite"), std::string::npos) << log();
  EXPECT_EQ(read_file(jobs), "mine\n");
  EXPECT_FALSE(fs::exists(out));
  EXPECT_EQ(exit_code(covsim({"sweep", file.string(), "--out", out.string(), "--emit", "parallel",
                              jobs.string(), "--overwrite"})),
            0)
      << log();
  EXPECT_EQ(lines_of(read_file(jobs)).size(), 2u);
  // A folder is never replaced, nor are --jobs and --emit both taken, nor --overwrite alone.
  fs::create_directories(root_ / "dir");
  EXPECT_EQ(exit_code(covsim({"sweep", file.string(), "--out", out.string(), "--emit", "slurm",
                              (root_ / "dir").string(), "--overwrite"})),
            2);
  EXPECT_TRUE(fs::is_directory(root_ / "dir"));
  // Only a plain file is replaced: a pipe, a device or a link, never, even with --overwrite.
  ASSERT_EQ(::mkfifo((root_ / "fifo").c_str(), 0600), 0);
  fs::create_symlink(jobs, root_ / "link");
  for (const fs::path& target : {root_ / "fifo", fs::path("/dev/null"), root_ / "link"}) {
    EXPECT_EQ(exit_code(covsim({"sweep", file.string(), "--out", out.string(), "--emit", "slurm",
                                target.string(), "--overwrite"})),
              2)
        << target;
    EXPECT_NE(log().find("replaces only a plain file"), std::string::npos) << log();
  }
  EXPECT_TRUE(fs::is_fifo(root_ / "fifo"));
  EXPECT_TRUE(fs::is_character_file("/dev/null"));
  EXPECT_TRUE(fs::is_symlink(root_ / "link"));
  EXPECT_EQ(lines_of(read_file(jobs)).size(), 2u);
  EXPECT_EQ(exit_code(covsim({"sweep", file.string(), "--out", out.string(), "--emit", "slurm",
                              (root_ / "s.sh").string(), "--jobs", "2"})),
            2);
  EXPECT_FALSE(fs::exists(root_ / "s.sh"));
  EXPECT_EQ(exit_code(covsim({"sweep", file.string(), "--out", out.string(), "--overwrite"})), 2);
  EXPECT_EQ(exit_code(covsim({"sweep", file.string(), "--emit", "make", "x"})), 2);
  EXPECT_NE(log().find("covsim sweep --help"), std::string::npos) << log();
}

TEST_F(SweepTest, SlurmScriptPassesBashNAndHasTheArrayAndResources) {
  const fs::path file = write(
      "slurm.yaml", "name: batch\nbase: " + kSmall +
                        "\nset:\n  time.duration: 0.3\n  outputs.plots: false\n"
                        "  render.enabled: false\naxes:\n  seed: [1, 2]\n  mode: [paper, safe]\n"
                        "slurm:\n  time: \"00:10:00\"\n  cpus_per_task: 2\n  mem: 1G\n"
                        "  partition: debug\n  sbatch: [--qos=low, --account=proj]\n");
  const fs::path out = root_ / "out";
  const fs::path script = root_ / "batch.sh";
  ASSERT_EQ(exit_code(covsim({"sweep", file.string(), "--out", out.string(), "--emit", "slurm",
                              script.string()})),
            0)
      << log();
  const std::string text = read_file(script);
  EXPECT_EQ(text.rfind("#!/bin/bash\n", 0), 0u) << text;
  EXPECT_TRUE((fs::status(script).permissions() & fs::perms::owner_exec) != fs::perms::none);
  ASSERT_EQ(std::system(("bash -n " + script.string()).c_str()), 0) << text;
  const std::vector<std::string> lines = lines_of(text);
  for (const std::string& want : std::vector<std::string>{
           "#SBATCH --job-name=batch", "#SBATCH --array=0-3", "#SBATCH --time=00:10:00",
           "#SBATCH --cpus-per-task=2", "#SBATCH --mem=1G", "#SBATCH --partition=debug",
           "#SBATCH --qos=low", "#SBATCH --account=proj",
           "#SBATCH --output=" + (out / "slurm" / "%A_%a.out").string()}) {
    EXPECT_NE(std::find(lines.begin(), lines.end(), want), lines.end()) << want << "\n" << text;
  }
  // sbatch reads #SBATCH lines only before the first command.
  std::size_t first_command = lines.size(), last_sbatch = 0;
  for (std::size_t i = 1; i < lines.size(); ++i) {
    if (lines[i].rfind("#SBATCH", 0) == 0) last_sbatch = i;
    if (first_command == lines.size() && !lines[i].empty() && lines[i][0] != '#') first_command = i;
  }
  EXPECT_LT(last_sbatch, first_command) << text;
  EXPECT_TRUE(fs::is_directory(out / "slurm"));
  EXPECT_TRUE(fs::is_directory(out / "logs"));

  // An array task runs its run, as Slurm would start it.
  const SweepPlan plan = plan_sweep(file, out);
  ASSERT_EQ(std::system(("cd " + root_.string() + " && SLURM_ARRAY_TASK_ID=2 bash " +
                         script.string() + " > task.txt 2>&1")
                            .c_str()),
            0)
      << read_file(root_ / "task.txt");
  const fs::path run = plan.runs[2].folder;
  EXPECT_EQ(run.filename(), "seed-2_mode-paper");
  const std::optional<RunMarker> m = read_run_marker(run);
  ASSERT_TRUE(m.has_value()) << read_file(out / "logs" / "seed-2_mode-paper.log");
  EXPECT_EQ(m->status, RunStatus::complete);
  EXPECT_EQ(m->scene_hash, plan.runs[2].scene_hash);
  EXPECT_EQ(Json::parse(read_file(run / "summary.json"))["threads"], 2);  // cpus_per_task
  for (std::size_t i : {0u, 1u, 3u}) EXPECT_FALSE(fs::exists(plan.runs[i].folder)) << i;
  // A task with no run, or no task at all, fails.
  const int none = std::system(("cd " + root_.string() + " && SLURM_ARRAY_TASK_ID=4 bash " +
                                script.string() + " > task.txt 2>&1")
                                   .c_str());
  EXPECT_TRUE(WIFEXITED(none) && WEXITSTATUS(none) == 2) << read_file(root_ / "task.txt");
  const int unset = std::system(("cd " + root_.string() + " && env -u SLURM_ARRAY_TASK_ID bash " +
                                 script.string() + " > task.txt 2>&1")
                                    .c_str());
  EXPECT_NE(unset, 0);
}

// The words sbatch makes of an #SBATCH line: split at whitespace, quotes group, a backslash
// escapes the next character (Slurm's src/sbatch/opt.c, _get_argument).
std::vector<std::string> sbatch_words(const std::string& line) {
  std::vector<std::string> words;
  std::string w;
  bool in_word = false, escape = false;
  char quote = 0;
  for (char c : line) {
    if (escape) {
      w += c;
      escape = false;
    } else if (c == '\\') {
      escape = in_word = true;
    } else if (quote != 0) {
      if (c == quote)
        quote = 0;
      else
        w += c;
    } else if (c == '"' || c == '\'') {
      quote = c;
      in_word = true;
    } else if (std::isspace(static_cast<unsigned char>(c)) != 0) {
      if (in_word) words.push_back(w);
      w.clear();
      in_word = false;
    } else {
      w += c;
      in_word = true;
    }
  }
  if (in_word) words.push_back(w);
  return words;
}

// Slurm reads `#SBATCH --output=...` as words: a sweep folder with a space in its path must
// still be one word, or Slurm writes the task output elsewhere (or refuses the script).
TEST_F(SweepTest, SlurmOutputInAFolderWithASpaceIsOneWord) {
  const fs::path file = small_sweep("spaced", "  seed: [1, 2]\n", "0.3");
  const fs::path out = root_ / "my sweep";
  const fs::path script = root_ / "batch.sh";
  ASSERT_EQ(exit_code(covsim({"sweep", file.string(), "--out", out.string(), "--emit", "slurm",
                              script.string()})),
            0)
      << log();
  const std::string want = "--output=" + (out / "slurm" / "%A_%a.out").string();
  bool found = false;
  for (const std::string& line : lines_of(read_file(script))) {
    if (line.rfind("#SBATCH", 0) != 0) continue;
    const std::vector<std::string> words = sbatch_words(line.substr(7));
    if (words.empty() || words[0].rfind("--output", 0) != 0) continue;
    found = true;
    EXPECT_EQ(words, std::vector<std::string>{want}) << line;
  }
  EXPECT_TRUE(found) << read_file(script);
  // The run itself is quoted for the shell: a task runs.
  ASSERT_EQ(std::system(("cd " + root_.string() + " && SLURM_ARRAY_TASK_ID=0 bash " +
                         script.string() + " > task.txt 2>&1")
                            .c_str()),
            0)
      << read_file(root_ / "task.txt");
  EXPECT_EQ(status_of(out / "seed-1"), RunStatus::complete);
}

// The shell command that runs one line of a job list under bash in root_, as GNU parallel
// would.
std::string bash_line(const fs::path& dir, const std::string& line) {
  std::string q;
  for (char c : line) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return "cd '" + dir.string() + "' && bash -c '" + q + "'";
}

// A job submitted again (parallel < jobs.txt, sbatch job.sbatch) reaches runs that completed:
// they are skipped, and their logs keep what the runs wrote.
TEST_F(SweepTest, AResubmittedJobKeepsTheLogOfTheRunItSkips) {
  const fs::path file = small_sweep("again", "  seed: [1, 2]\n", "0.3");
  const fs::path out = root_ / "out";
  const fs::path jobs = root_ / "jobs.txt";
  const fs::path script = root_ / "batch.sh";
  ASSERT_EQ(exit_code(covsim({"sweep", file.string(), "--out", out.string(), "--emit", "parallel",
                              jobs.string()})),
            0)
      << log();
  ASSERT_EQ(exit_code(covsim({"sweep", file.string(), "--out", out.string(), "--emit", "slurm",
                              script.string()})),
            0)
      << log();
  const std::vector<std::string> lines = lines_of(read_file(jobs));
  ASSERT_EQ(lines.size(), 2u) << read_file(jobs);

  const fs::path first_log = out / "logs" / "seed-1.log";
  ASSERT_EQ(std::system(bash_line(root_, lines[0]).c_str()), 0) << lines[0];
  ASSERT_EQ(status_of(out / "seed-1"), RunStatus::complete) << read_file(first_log);
  const std::string ran = read_file(first_log);
  ASSERT_NE(ran.find("covsim: outputs in"), std::string::npos) << ran;
  ASSERT_EQ(std::system(bash_line(root_, lines[0]).c_str()), 0) << lines[0];
  EXPECT_EQ(read_file(first_log), ran);

  const fs::path second_log = out / "logs" / "seed-2.log";
  const std::string task = "cd '" + root_.string() + "' && SLURM_ARRAY_TASK_ID=1 bash '" +
                           script.string() + "' > task.txt 2>&1";
  ASSERT_EQ(std::system(task.c_str()), 0) << read_file(root_ / "task.txt");
  ASSERT_EQ(status_of(out / "seed-2"), RunStatus::complete) << read_file(second_log);
  const std::string task_ran = read_file(second_log);
  ASSERT_NE(task_ran.find("covsim: outputs in"), std::string::npos) << task_ran;
  ASSERT_EQ(std::system(task.c_str()), 0) << read_file(root_ / "task.txt");
  EXPECT_EQ(read_file(second_log), task_ran);
}

// slurm.setup's lines (modules, a virtualenv, exports) run in each task before its run, after
// every #SBATCH line; a failing one stops the task, and a bad entry is refused up front.
TEST_F(SweepTest, SlurmSetupLinesRunBeforeTheRun) {
  const fs::path seen = root_ / "setup.txt";
  const auto sweep_with = [&](const std::string& name, const std::string& setup) {
    return write(name + ".yaml", "name: " + name + "\nbase: " + kSmall +
                                     "\nset:\n  time.duration: 0.3\n  outputs.plots: false\n"
                                     "  render.enabled: false\naxes:\n  seed: [1]\nslurm:\n"
                                     "  sbatch: [--qos=low]\n  setup:\n" +
                                     setup);
  };
  const fs::path file = sweep_with("setup",
                                   "    - export COVSIM_SETUP_TEST=yes\n"
                                   "    - test -z \"$COVSIM_NEVER_SET\"\n"
                                   "    - echo \"$COVSIM_SETUP_TEST\" > " +
                                       seen.string() + "\n");
  const fs::path out = root_ / "out";
  const fs::path script = root_ / "batch.sh";
  ASSERT_EQ(exit_code(covsim({"sweep", file.string(), "--out", out.string(), "--emit", "slurm",
                              script.string()})),
            0)
      << log();
  const std::string text = read_file(script);
  ASSERT_EQ(std::system(("bash -n '" + script.string() + "'").c_str()), 0) << text;
  const std::vector<std::string> lines = lines_of(text);
  const auto at = [&lines](const std::string& line) {
    return static_cast<std::size_t>(std::find(lines.begin(), lines.end(), line) - lines.begin());
  };
  const std::size_t first = at("export COVSIM_SETUP_TEST=yes");
  ASSERT_LT(first, lines.size()) << text;
  EXPECT_EQ(at("test -z \"$COVSIM_NEVER_SET\""), first + 1) << text;
  EXPECT_EQ(at("echo \"$COVSIM_SETUP_TEST\" > " + seen.string()), first + 2) << text;
  EXPECT_LT(at("#SBATCH --qos=low"), first) << text;
  EXPECT_LT(first + 2, at("case \"${SLURM_ARRAY_TASK_ID:?not a Slurm array task}\" in")) << text;

  const std::string task = "cd '" + root_.string() + "' && SLURM_ARRAY_TASK_ID=0 bash '" +
                           script.string() + "' > task.txt 2>&1";
  ASSERT_EQ(std::system(task.c_str()), 0) << read_file(root_ / "task.txt") << text;
  EXPECT_EQ(read_file(seen), "yes\n");
  EXPECT_EQ(status_of(out / "seed-1"), RunStatus::complete);

  const fs::path failing = sweep_with("failing", "    - \"false\"\n");
  const fs::path failing_out = root_ / "failing_out";
  ASSERT_EQ(exit_code(covsim({"sweep", failing.string(), "--out", failing_out.string(), "--emit",
                              "slurm", script.string(), "--overwrite"})),
            0)
      << log();
  EXPECT_NE(std::system(task.c_str()), 0) << read_file(root_ / "task.txt");
  EXPECT_FALSE(fs::exists(failing_out / "seed-1"));

  const fs::path bad = sweep_with("bad", "    - [module, load]\n");
  EXPECT_EQ(exit_code(covsim({"sweep", bad.string(), "--out", (root_ / "bad_out").string(),
                              "--emit", "slurm", (root_ / "bad.sh").string()})),
            2);
  EXPECT_NE(log().find("slurm.setup[0]: expected a shell line"), std::string::npos) << log();
  EXPECT_FALSE(fs::exists(root_ / "bad.sh"));
}

// ---- local runs ----------------------------------------------------------------------------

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

TEST_F(SweepTest, AFolderThatIsNotThisSweepsIsRefused) {
  const fs::path file = small_sweep("mine", "  seed: [1]\n", "0.3");
  const fs::path user = root_ / "user";
  fs::create_directories(user);
  std::ofstream(user / "notes.txt") << "keep";
  EXPECT_EQ(exit_code(covsim({"sweep", file.string(), "--out", user.string(), "--jobs", "1"})), 2);
  EXPECT_NE(log().find("not a covsim sweep"), std::string::npos) << log();
  EXPECT_EQ(std::distance(fs::directory_iterator(user), fs::directory_iterator()), 1);
  // The dry run says so too, instead of passing what the real run refuses.
  EXPECT_EQ(exit_code(covsim({"sweep", file.string(), "--out", user.string(), "--dry-run"})), 2);
  EXPECT_NE(log().find("not a covsim sweep"), std::string::npos) << log();
  EXPECT_EQ(std::distance(fs::directory_iterator(user), fs::directory_iterator()), 1);
  const fs::path other = small_sweep("other", "  seed: [1]\n", "0.3");
  const fs::path out = root_ / "out";
  ASSERT_EQ(exit_code(covsim({"sweep", other.string(), "--out", out.string(), "--jobs", "1"})), 0)
      << log();
  EXPECT_EQ(exit_code(covsim({"sweep", file.string(), "--out", out.string(), "--jobs", "1"})), 2);
  EXPECT_NE(log().find("holds another sweep"), std::string::npos) << log();
  EXPECT_EQ(read_file(out / ".covsim-sweep"), "covsim sweep\nname: other\n");
}

}  // namespace
}  // namespace covsim
