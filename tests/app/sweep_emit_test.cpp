// --emit parallel and --emit slurm: the GNU parallel list and the Slurm script hold one
// working command per run, quoted for the shell and for sbatch; a job submitted again skips the
// complete runs and keeps their logs; slurm.setup runs before the run.
#include "covsim/app/sweep_emit.hpp"

#include <gtest/gtest.h>
#include <sys/wait.h>

#include <algorithm>
#include <cctype>
#include <cstdlib>
#include <filesystem>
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

// The shell command that runs one line of a job list under bash in `dir`, as GNU parallel
// would.
std::string bash_line(const fs::path& dir, const std::string& line) {
  std::string q;
  for (char c : line) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return "cd '" + dir.string() + "' && bash -c '" + q + "'";
}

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
  const std::string cmd = bash_line(root_, lines[1]);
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

TEST_F(SweepTest, SlurmScriptPassesBashNAndHasTheArrayAndResources) {
  const fs::path file = write(
      "slurm.yaml", "name: batch\nbase: " + kSmall +
                        "\nset:\n  time.duration: 0.3\n  outputs.plots: false\n"
                        "  render.enabled: false\naxes:\n  seed: [1, 2]\n  mode: [paper, safe]\n"
                        "slurm:\n  time: \"00:10:00\"\n  cpus_per_task: 2\n  mem: 1G\n"
                        "  partition: debug\n  sbatch: [--qos=low, --account=proj]\n");
  const fs::path out = root_ / "out";
  const fs::path script = root_ / "batch.sh";
  std::string text;
  ASSERT_TRUE(emit_slurm(file, out, script, text));
  EXPECT_EQ(text.rfind("#!/bin/bash\n", 0), 0u) << text;
  EXPECT_TRUE((fs::status(script).permissions() & fs::perms::owner_exec) != fs::perms::none);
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
  std::string text;
  ASSERT_TRUE(emit_slurm(file, out, script, text));
  const std::string want = "--output=" + (out / "slurm" / "%A_%a.out").string();
  bool found = false;
  for (const std::string& line : lines_of(text)) {
    if (line.rfind("#SBATCH", 0) != 0) continue;
    const std::vector<std::string> words = sbatch_words(line.substr(7));
    if (words.empty() || words[0].rfind("--output", 0) != 0) continue;
    found = true;
    EXPECT_EQ(words, std::vector<std::string>{want}) << line;
  }
  EXPECT_TRUE(found) << text;
  // The run itself is quoted for the shell: a task runs.
  ASSERT_EQ(std::system(("cd " + root_.string() + " && SLURM_ARRAY_TASK_ID=0 bash " +
                         script.string() + " > task.txt 2>&1")
                            .c_str()),
            0)
      << read_file(root_ / "task.txt");
  EXPECT_EQ(status_of(out / "seed-1"), RunStatus::complete);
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
  std::string text;
  ASSERT_TRUE(emit_slurm(file, out, script, text));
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
  std::string text;
  ASSERT_TRUE(emit_slurm(file, out, script, text));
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
  std::string failing_text;
  ASSERT_TRUE(emit_slurm(failing, failing_out, script, failing_text, true));
  EXPECT_NE(std::system(task.c_str()), 0) << read_file(root_ / "task.txt");
  EXPECT_FALSE(fs::exists(failing_out / "seed-1"));

  const fs::path bad = sweep_with("bad", "    - [module, load]\n");
  EXPECT_EQ(exit_code(covsim({"sweep", bad.string(), "--out", (root_ / "bad_out").string(),
                              "--emit", "slurm", (root_ / "bad.sh").string()})),
            2);
  EXPECT_NE(log().find("slurm.setup[0]: expected a shell line"), std::string::npos) << log();
  EXPECT_FALSE(fs::exists(root_ / "bad.sh"));
}

}  // namespace
}  // namespace covsim
