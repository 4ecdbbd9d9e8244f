// `covsim clean`: removes the staging folders of dead runs on this host, and with --incomplete
// interrupted and failed run folders, below every folder it is given; keeps staging folders
// of live runs and of other hosts, complete runs, and everything that is not covsim's;
// --dry-run lists the same and removes nothing.
#include "covsim/app/clean.hpp"

#include <gtest/gtest.h>
#include <signal.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "covsim/app/cli.hpp"
#include "covsim/io/output_dir.hpp"
#include "covsim/io/target_lock.hpp"
#include "support/child_process.hpp"
#include "support/files.hpp"

namespace covsim {
namespace {

namespace fs = std::filesystem;

struct Result {
  int code;
  std::string out, err;
};

Result clean(const std::vector<std::string>& args) {
  std::vector<std::string> a{"clean"};
  a.insert(a.end(), args.begin(), args.end());
  std::ostringstream out, err;
  const int code = cli_main(a, out, err);
  return {code, out.str(), err.str()};
}

// Every path below `dir`, with its contents: to show that nothing was touched.
std::string snapshot(const fs::path& dir) {
  std::vector<std::string> lines;
  for (const auto& e : fs::recursive_directory_iterator(dir)) {
    std::string line = e.path().string();
    if (e.is_regular_file() && !e.is_symlink()) line += " = " + read_file(e.path());
    lines.push_back(line);
  }
  std::sort(lines.begin(), lines.end());
  std::string out;
  for (const std::string& l : lines) out += l + "\n";
  return out;
}

class CleanTest : public ::testing::Test {
 protected:
  void SetUp() override {
    // This host as staging folders spell it: `.probe.partial-<host>-<pid>-<n>`.
    {
      StagedDir probe(root_ / "probe");
      const std::string name = probe.path().filename().string();
      const std::string head = ".probe.partial-";
      host_ = name.substr(head.size(),
                          name.rfind("-" + std::to_string(::getpid()) + "-") - head.size());
    }
    dead_ = std::to_string(dead_pid());
  }

  // A folder with one file in it.
  static fs::path folder(const fs::path& p) {
    fs::create_directories(p);
    std::ofstream(p / "timeseries.csv") << "t\n";
    return p;
  }
  // A run folder as covsim writes it (marker and manifest), with one file in it; made elsewhere
  // and moved in, so that the staging's start-up does not tidy the leftovers already in place.
  fs::path run_folder(const fs::path& p, RunStatus status) const {
    const fs::path scratch = root_.string() + "_scratch";
    fs::remove_all(scratch);
    {
      StagedDir staged(scratch / "run", true);
      std::ofstream(staged.path() / "timeseries.csv") << "t\n";
      staged.commit(status, "abc");
    }
    fs::create_directories(p.parent_path());
    fs::rename(scratch / "run", p);
    fs::remove_all(scratch);
    return p;
  }
  // A folder with a marker covsim did not write.
  static fs::path forged_run(const fs::path& p, const std::string& status) {
    folder(p);
    std::ofstream(p / kRunMarker) << "covsim run\nstatus: " << status << "\nscene_hash: abc\n";
    return p;
  }
  std::string staging(const std::string& name, const std::string& pid) const {
    return "." + name + ".partial-" + host_ + "-" + pid + "-0";
  }
  // A staging folder as a run of `pid` on this host makes it, its marker naming it.
  fs::path staged_folder(const fs::path& p, const std::string& pid) const {
    folder(p);
    std::ofstream(p / kStagingMarker) << "covsim staging\nfolder: " << p.filename().string()
                                      << "\nhost: " << host_ << "\npid: " << pid << "\n";
    return p;
  }

  const TempDir temp_{"clean_test_" + test_name()};
  const fs::path root_ = temp_.path();
  std::string host_, dead_;
};

TEST_F(CleanTest, RemovesStagingOfDeadRunsOnlyAndKeepsEverythingElse) {
  const fs::path stale = staged_folder(root_ / staging("x", dead_), dead_);
  const fs::path nested = staged_folder(root_ / "sweep" / staging("seed-1", dead_), dead_);
  const fs::path deep = staged_folder(root_ / "sweep" / "group" / staging("seed-2", dead_), dead_);
  const fs::path too_deep = staged_folder(root_ / "a" / "b" / "c" / staging("s", dead_), dead_);
  const fs::path live =
      staged_folder(root_ / staging("y", std::to_string(::getpid())), std::to_string(::getpid()));
  const fs::path init = staged_folder(root_ / staging("z", "1"), "1");  // alive, another user's
  const fs::path other_host = folder(root_ / (".w.partial-other" + host_ + "-" + dead_ + "-0"));
  const fs::path unmarked = folder(root_ / staging("mywork", dead_));
  const fs::path user_hidden = folder(root_ / ".my_notes");
  const fs::path user = folder(root_ / "thesis");
  std::ofstream(root_ / ("." + std::string("f.partial-") + host_ + "-" + dead_ + "-0")) << "a file";
  const fs::path complete = run_folder(root_ / "sweep" / "seed-3", RunStatus::complete);
  const fs::path interrupted = run_folder(root_ / "sweep" / "seed-4", RunStatus::interrupted);

  const Result r = clean({root_.string()});
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_FALSE(fs::exists(stale));
  EXPECT_FALSE(fs::exists(nested));
  EXPECT_FALSE(fs::exists(deep));
  for (const fs::path& p :
       {live, init, other_host, user_hidden, user, complete, interrupted, unmarked, too_deep})
    EXPECT_TRUE(fs::exists(p / "timeseries.csv")) << p;
  EXPECT_NE(r.out.find("skipped " + unmarked.string() + " (named like a staging folder"),
            std::string::npos)
      << r.out;
  EXPECT_TRUE(
      fs::is_regular_file(root_ / ("." + std::string("f.partial-") + host_ + "-" + dead_ + "-0")));
  for (const fs::path& p : {stale, nested, deep}) {
    EXPECT_NE(r.out.find("removed " + p.string() + " (staging folder of a dead run)"),
              std::string::npos)
        << p << "\n"
        << r.out;
  }
  EXPECT_EQ(std::count(r.out.begin(), r.out.end(), '\n'), 5) << r.out;
  EXPECT_NE(r.err.find("removed 3 leftovers"), std::string::npos) << r.err;
  EXPECT_EQ(r.err.find("incomplete"), std::string::npos) << r.err;
}

TEST_F(CleanTest, IncompleteRemovesInterruptedAndFailedRunsAndKeepsCompleteOnes) {
  const fs::path complete = run_folder(root_ / "a" / "complete", RunStatus::complete);
  const fs::path interrupted = run_folder(root_ / "a" / "interrupted", RunStatus::interrupted);
  const fs::path failed = run_folder(root_ / "b" / "c" / "failed", RunStatus::failed);
  const fs::path unreadable = forged_run(root_ / "unreadable", "who knows");
  const fs::path forged = forged_run(root_ / "forged", "failed");
  std::ofstream(forged / "thesis.tex") << "mine";
  // A real interrupted run the user added notes to is the user's now.
  const fs::path annotated = run_folder(root_ / "a" / "annotated", RunStatus::interrupted);
  std::ofstream(annotated / "notes.md") << "mine";
  fs::create_directories(annotated / "my_analysis");
  const fs::path user = folder(root_ / "a" / "mine");
  // A run folder's own content is not searched for runs.
  const fs::path inside = forged_run(complete / "sub", "interrupted");
  // Links are not followed: a run elsewhere stays.
  const fs::path elsewhere = root_.string() + "_elsewhere";
  fs::remove_all(elsewhere);
  const fs::path away = run_folder(elsewhere / "away", RunStatus::interrupted);
  fs::create_directory_symlink(elsewhere, root_ / "link");
  fs::create_directory_symlink(away, root_ / "link_to_run");
  const fs::path stale = staged_folder(root_ / "a" / staging("run", dead_), dead_);
  const std::string kept = snapshot(forged) + snapshot(annotated) + snapshot(unreadable);

  const Result r = clean({root_.string(), "--incomplete"});
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_TRUE(fs::exists(complete / "timeseries.csv"));
  EXPECT_TRUE(fs::exists(inside / "timeseries.csv"));
  EXPECT_TRUE(fs::exists(user / "timeseries.csv"));
  EXPECT_FALSE(fs::exists(interrupted));
  EXPECT_FALSE(fs::exists(failed));
  // Markers covsim did not write and runs holding the user's files are never removed.
  EXPECT_EQ(snapshot(forged) + snapshot(annotated) + snapshot(unreadable), kept);
  EXPECT_NE(r.out.find("skipped " + annotated.string() + " (run interrupted, not removed: "),
            std::string::npos)
      << r.out;
  EXPECT_NE(r.out.find("'my_analysis' (a folder), which covsim did not write"), std::string::npos)
      << r.out;
  EXPECT_NE(r.out.find("skipped " + forged.string()), std::string::npos) << r.out;
  EXPECT_FALSE(fs::exists(stale));
  EXPECT_TRUE(fs::exists(away / "timeseries.csv"));
  EXPECT_TRUE(fs::is_symlink(root_ / "link_to_run"));
  EXPECT_NE(r.out.find("removed " + interrupted.string() + " (run interrupted)"), std::string::npos)
      << r.out;
  EXPECT_NE(r.out.find("removed " + failed.string() + " (run failed)"), std::string::npos) << r.out;
  EXPECT_NE(r.err.find("removed 1 leftover and 2 incomplete runs; skipped 2"), std::string::npos)
      << r.err;
  fs::remove_all(elsewhere);
}

TEST_F(CleanTest, DryRunListsTheSameAndRemovesNothing) {
  const fs::path stale = staged_folder(root_ / staging("x", dead_), dead_);
  const fs::path nested = staged_folder(root_ / "sweep" / staging("seed-1", dead_), dead_);
  staged_folder(root_ / staging("y", std::to_string(::getpid())), std::to_string(::getpid()));
  run_folder(root_ / "sweep" / "seed-2", RunStatus::complete);
  const fs::path interrupted = run_folder(root_ / "sweep" / "seed-3", RunStatus::interrupted);
  // A commit that died after moving the previous run aside: the only copy of it.
  const fs::path aside =
      run_folder(root_ / (".old_run.old-" + host_ + "-" + dead_), RunStatus::complete);
  // A user's folders under leftover names.
  const fs::path user_backup = folder(root_ / (".backup.old-" + host_ + "-" + dead_));
  const fs::path user_partial = folder(root_ / (".mywork.partial-" + host_ + "-" + dead_ + "-0"));
  const std::string before = snapshot(root_);

  const Result dry = clean({root_.string(), "--incomplete", "--dry-run"});
  EXPECT_EQ(dry.code, 0) << dry.err;
  EXPECT_EQ(snapshot(root_), before);
  for (const fs::path& p : {stale, nested}) {
    EXPECT_NE(dry.out.find("would remove " + p.string() + " (staging folder of a dead run)"),
              std::string::npos)
        << dry.out;
  }
  EXPECT_NE(dry.out.find("would remove " + interrupted.string() + " (run interrupted)"),
            std::string::npos)
      << dry.out;
  EXPECT_NE(dry.out.find("would restore " + aside.string() + " to " + (root_ / "old_run").string()),
            std::string::npos)
      << dry.out;
  for (const fs::path& p : {user_backup, user_partial})
    EXPECT_NE(dry.out.find("would skip " + p.string()), std::string::npos) << dry.out;
  EXPECT_EQ(dry.out.find("removed"), std::string::npos) << dry.out;
  EXPECT_NE(dry.err.find("would remove 2 leftovers, would restore 1 and 1 incomplete run"),
            std::string::npos)
      << dry.err;

  // Without --dry-run: exactly what was listed goes; the moved-aside run goes back.
  const Result real = clean({root_.string(), "--incomplete"});
  EXPECT_EQ(real.code, 0) << real.err;
  std::string listed = dry.out;
  for (const auto& [would, did] : {std::pair<std::string, std::string>{"would remove ", "removed "},
                                   {"would restore ", "restored "},
                                   {"would skip ", "skipped "}}) {
    for (std::size_t at; (at = listed.find(would)) != std::string::npos;)
      listed.replace(at, would.size(), did);
  }
  EXPECT_EQ(real.out, listed);
  EXPECT_TRUE(fs::exists(user_backup / "timeseries.csv"));
  EXPECT_TRUE(fs::exists(user_partial / "timeseries.csv"));
  EXPECT_FALSE(fs::exists(root_ / "backup"));
  EXPECT_FALSE(fs::exists(stale));
  EXPECT_FALSE(fs::exists(interrupted));
  EXPECT_FALSE(fs::exists(aside));
  EXPECT_TRUE(fs::exists(root_ / "old_run" / "timeseries.csv"));
}

TEST_F(CleanTest, SeveralFoldersAndBadArguments) {
  const fs::path a = root_ / "a", b = root_ / "b";
  const fs::path sa = staged_folder(a / staging("x", dead_), dead_);
  const fs::path sb = staged_folder(b / staging("y", dead_), dead_);
  const Result r = clean({a.string(), b.string()});
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_FALSE(fs::exists(sa));
  EXPECT_FALSE(fs::exists(sb));
  EXPECT_NE(r.err.find("removed 2 leftovers"), std::string::npos) << r.err;

  const Result bogus = clean({root_.string(), "--bogus"});
  EXPECT_EQ(bogus.code, 2);
  EXPECT_NE(bogus.err.find("unknown option '--bogus'"), std::string::npos) << bogus.err;
  EXPECT_NE(bogus.err.find("covsim clean --help"), std::string::npos) << bogus.err;
  const Result missing = clean({(root_ / "nope").string()});
  EXPECT_EQ(missing.code, 2);
  EXPECT_NE(missing.err.find((root_ / "nope").string() + "' is not a folder"), std::string::npos)
      << missing.err;
  std::ofstream(root_ / "file") << "x";
  EXPECT_EQ(clean({(root_ / "file").string()}).code, 2);
  // A bad folder anywhere in the list: nothing is removed at all.
  const fs::path sc = staged_folder(a / staging("z", dead_), dead_);
  EXPECT_EQ(clean({a.string(), (root_ / "nope").string()}).code, 2);
  EXPECT_TRUE(fs::exists(sc));
  // Folders that hold far more than runs: a usage error, nothing walked.
  for (const std::string wide : {"/", "/tmp", "/tmp/", "/.."}) {
    const Result w = clean({wide, "--incomplete", "--dry-run"});
    EXPECT_EQ(w.code, 2) << wide;
    EXPECT_EQ(w.out, "") << wide;
    EXPECT_NE(w.err.find("name the folder of runs"), std::string::npos) << w.err;
  }
  if (const char* home = std::getenv("HOME"); home != nullptr && fs::is_directory(home)) {
    const Result h = clean({home, "--dry-run"});
    EXPECT_EQ(h.code, 2);
    EXPECT_NE(h.err.find("is the home folder itself"), std::string::npos) << h.err;
  }
  const Result help = clean({"--help"});
  EXPECT_EQ(help.code, 0);
  EXPECT_NE(help.out.find("usage: covsim clean"), std::string::npos);
}

// Through the binary, after a real run killed before it could save: the staging folder it
// left is what clean removes, and the default folder is ./output.
TEST_F(CleanTest, BinaryRemovesWhatAKilledRunLeftInOutput) {
  const fs::path out = root_ / "output" / "small" / "run";
  Child child({COVSIM_BINARY, "run", COVSIM_TEST_DIR "/scenes/small.yaml", "--out", out.string(),
               "--duration", "2000", "--no-render", "--quiet"},
              "/dev/null");
  const std::string prefix = ".run.partial-" + host_ + "-" + std::to_string(child.pid()) + "-";
  fs::path staged;
  poll_until(
      [&] {
        for (const fs::path& s : staging_of(out)) {
          if (s.filename().string().rfind(prefix, 0) == 0 && fs::exists(s / "timeseries.csv"))
            staged = s;
        }
        return !staged.empty();
      },
      10);
  ::kill(child.pid(), SIGKILL);
  ASSERT_TRUE(child.wait(10).has_value());
  ASSERT_FALSE(staged.empty()) << "the run never staged its folder";
  ASSERT_TRUE(fs::exists(staged));
  const std::string cmd =
      "cd " + root_.string() + " && " + COVSIM_BINARY + " clean > clean.txt 2>&1";
  ASSERT_EQ(std::system(cmd.c_str()), 0);
  EXPECT_FALSE(fs::exists(staged));
  const std::string said = read_file(root_ / "clean.txt");
  EXPECT_NE(said.find(staged.filename().string() + " (staging folder of a dead run)"),
            std::string::npos)
      << said;
  // The killed run's lock went too: a new run into the folder is not refused.
  EXPECT_FALSE(fs::exists(lock_path_of(out)));
}

}  // namespace
}  // namespace covsim
