#include "io/output_dir.hpp"

#include <gtest/gtest.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

namespace fs = std::filesystem;
using covsim::StagedDir;
using covsim::write_file_atomic;

namespace {

// A fresh empty folder per test, removed afterwards.
class OutputDirTest : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    root_ = fs::temp_directory_path() /
            ("covsim_output_dir_" + std::string(info->name()) + "_" + std::to_string(::getpid()));
    fs::remove_all(root_);
    fs::create_directories(root_);
  }
  void TearDown() override { fs::remove_all(root_); }

  static std::string read(const fs::path& p) {
    std::ifstream in(p, std::ios::binary);
    return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
  }
  static void write(const fs::path& p, const std::string& s) { std::ofstream(p) << s; }
  static void mark_run(const fs::path& dir) {
    write(dir / covsim::kRunMarker, "covsim run\nstatus: complete\n");
  }
  // The output folder must be refused, and left exactly as it was.
  static void expect_refused(const fs::path& dir, bool replace_run, const std::string& why) {
    try {
      StagedDir staged(dir, replace_run);
      ADD_FAILURE() << "expected " << dir << " to be refused";
    } catch (const covsim::OutputRefused& e) {
      const std::string msg = e.what();
      EXPECT_NE(msg.find(dir.string()), std::string::npos) << msg;
      EXPECT_NE(msg.find(why), std::string::npos) << msg;
    }
  }
  std::size_t entries() const {
    return static_cast<std::size_t>(
        std::distance(fs::directory_iterator(root_), fs::directory_iterator()));
  }

  fs::path root_;
};

TEST_F(OutputDirTest, StagesInAHiddenSiblingAndCommitCreatesTheFolder) {
  const fs::path final_dir = root_ / "run";
  StagedDir staged(final_dir);
  EXPECT_EQ(staged.path().parent_path(), root_);
  EXPECT_EQ(staged.path().filename().string().rfind(".run.partial-", 0), 0u) << staged.path();
  EXPECT_TRUE(fs::is_directory(staged.path()));
  EXPECT_FALSE(fs::exists(final_dir));
  write(staged.path() / "a.txt", "new");
  staged.commit();
  EXPECT_TRUE(staged.committed());
  EXPECT_EQ(read(final_dir / "a.txt"), "new");
  EXPECT_EQ(entries(), 1u);  // no temporary or old folder left beside it
}

TEST_F(OutputDirTest, CommitReplacesAnEarlierRunWhole) {
  const fs::path final_dir = root_ / "run";
  fs::create_directories(final_dir / "sub");
  write(final_dir / "stale.txt", "old");
  write(final_dir / "a.txt", "old");
  mark_run(final_dir);
  {
    StagedDir staged(final_dir, true);
    write(staged.path() / "a.txt", "new");
    EXPECT_EQ(read(final_dir / "a.txt"), "old");  // untouched until commit
    staged.commit();
  }
  EXPECT_EQ(read(final_dir / "a.txt"), "new");
  EXPECT_FALSE(fs::exists(final_dir / "stale.txt"));
  EXPECT_FALSE(fs::exists(final_dir / "sub"));
  EXPECT_EQ(entries(), 1u);
}

TEST_F(OutputDirTest, UncommittedStagedDirLeavesNothingBehind) {
  const fs::path final_dir = root_ / "run";
  fs::path temp;
  {
    StagedDir staged(final_dir);
    temp = staged.path();
    fs::create_directories(staged.path() / "frames");
    write(staged.path() / "frames" / "f.png", "x");
  }
  EXPECT_FALSE(fs::exists(temp));
  EXPECT_FALSE(fs::exists(final_dir));
  EXPECT_EQ(entries(), 0u);
}

TEST_F(OutputDirTest, UncommittedStagedDirKeepsThePreviousFolder) {
  const fs::path final_dir = root_ / "run";
  fs::create_directories(final_dir);
  write(final_dir / "a.txt", "old");
  mark_run(final_dir);
  { StagedDir staged(final_dir, true); }
  EXPECT_EQ(read(final_dir / "a.txt"), "old");
  EXPECT_EQ(entries(), 1u);
}

TEST_F(OutputDirTest, TwoStagedDirsForOneFolderDoNotCollide) {
  StagedDir a(root_ / "run");
  StagedDir b(root_ / "run");
  EXPECT_NE(a.path(), b.path());
}

TEST_F(OutputDirTest, CreatesMissingParents) {
  const fs::path final_dir = root_ / "deep" / "er" / "run";
  StagedDir staged(final_dir);
  staged.commit();
  EXPECT_TRUE(fs::is_directory(final_dir));
}

TEST_F(OutputDirTest, ParentUnderARegularFileThrowsNamingThePath) {
  write(root_ / "file", "x");
  const fs::path final_dir = root_ / "file" / "run";
  try {
    StagedDir staged(final_dir);
    FAIL() << "expected an exception";
  } catch (const std::runtime_error& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find((root_ / "file").string()), std::string::npos) << msg;
    EXPECT_NE(msg.find("Not a directory"), std::string::npos) << msg;
  }
}

TEST_F(OutputDirTest, WriteFileAtomicWritesAndReplaces) {
  const fs::path f = root_ / "summary.json";
  write_file_atomic(f, "first");
  EXPECT_EQ(read(f), "first");
  write_file_atomic(f, std::string("se\0cond", 7));
  EXPECT_EQ(read(f), std::string("se\0cond", 7));
  write_file_atomic(f, "");
  EXPECT_EQ(read(f), "");
  EXPECT_EQ(entries(), 1u);
}

TEST_F(OutputDirTest, WriteFileAtomicThrowsNamingTheFile) {
  write(root_ / "file", "x");
  const fs::path f = root_ / "file" / "summary.json";
  try {
    write_file_atomic(f, "x");
    FAIL() << "expected an exception";
  } catch (const std::runtime_error& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find(f.string()), std::string::npos) << msg;
    EXPECT_NE(msg.find("Not a directory"), std::string::npos) << msg;
  }
  EXPECT_EQ(read(root_ / "file"), "x");
}

TEST_F(OutputDirTest, RefusesWhatIsNotACovsimRunAndTouchesNothing) {
  write(root_ / "thesis.tex", "chapter 1");
  expect_refused(root_ / "thesis.tex", true, "is a file");
  EXPECT_EQ(read(root_ / "thesis.tex"), "chapter 1");

  fs::create_directories(root_ / "papers");
  write(root_ / "papers" / "thesis.tex", "chapter 2");
  expect_refused(root_ / "papers", true, "not a covsim run");
  EXPECT_EQ(read(root_ / "papers" / "thesis.tex"), "chapter 2");

  fs::create_symlink(root_ / "papers", root_ / "link");
  expect_refused(root_ / "link", true, "symbolic link");
  EXPECT_TRUE(fs::is_symlink(root_ / "link"));

  ASSERT_EQ(::mkfifo((root_ / "pipe").c_str(), 0600), 0);
  expect_refused(root_ / "pipe", true, "device, pipe or socket");
  EXPECT_TRUE(fs::is_fifo(root_ / "pipe"));
  expect_refused("/dev/null", true, "device, pipe or socket");
  EXPECT_TRUE(fs::is_character_file("/dev/null"));

  // A marker that is not covsim's own (some other file of that name) does not count.
  fs::create_directories(root_ / "fake");
  write(root_ / "fake" / covsim::kRunMarker, "not a run");
  expect_refused(root_ / "fake", true, "not a covsim run");
  EXPECT_EQ(entries(), 5u);  // no staging folder was made for any of them
}

TEST_F(OutputDirTest, AnEarlierRunIsReplacedOnlyWhenAllowed) {
  const fs::path final_dir = root_ / "run";
  fs::create_directories(final_dir);
  mark_run(final_dir);
  write(final_dir / "a.txt", "old");
  expect_refused(final_dir, false, "--overwrite");
  EXPECT_EQ(read(final_dir / "a.txt"), "old");
  EXPECT_TRUE(covsim::output_refusal(final_dir, true).empty());
}

TEST_F(OutputDirTest, AnEmptyFolderIsUsed) {
  const fs::path final_dir = root_ / "empty";
  fs::create_directories(final_dir);
  StagedDir staged(final_dir);
  write(staged.path() / "a.txt", "new");
  staged.commit();
  EXPECT_EQ(read(final_dir / "a.txt"), "new");
}

TEST_F(OutputDirTest, CommitWritesTheMarkerWithTheStatus) {
  StagedDir staged(root_ / "run");
  staged.commit(covsim::RunStatus::failed);
  EXPECT_TRUE(covsim::is_run_folder(root_ / "run"));
  EXPECT_EQ(read(root_ / "run" / covsim::kRunMarker), "covsim run\nstatus: failed\n");
}

TEST_F(OutputDirTest, AFolderOfAnotherKindReplacesOnlyItsOwnKind) {
  const fs::path report = root_ / "report";
  {
    StagedDir staged(report, true, covsim::kReportFolder);
    write(staged.path() / "report.md", "old");
    staged.commit();
  }
  EXPECT_EQ(read(report / ".covsim-report"), "covsim report\nstatus: complete\n");
  EXPECT_FALSE(covsim::is_run_folder(report));
  expect_refused(report, true, "not a covsim run");  // a run never replaces a report
  StagedDir again(report, true, covsim::kReportFolder);
  write(again.path() / "report.md", "new");
  again.commit();
  EXPECT_EQ(read(report / "report.md"), "new");

  const fs::path run = root_ / "run";
  fs::create_directories(run);
  mark_run(run);
  EXPECT_NE(covsim::output_refusal(run, true, covsim::kReportFolder)
                .find("is a folder that is not a covsim report (it has no .covsim-report marker)"),
            std::string::npos);
  EXPECT_THROW(StagedDir(run, true, covsim::kReportFolder), covsim::OutputRefused);
  EXPECT_TRUE(covsim::is_run_folder(run));
}

TEST_F(OutputDirTest, SomethingThatAppearsBeforeCommitIsNotRemoved) {
  const fs::path final_dir = root_ / "run";
  StagedDir staged(final_dir);
  fs::create_directories(final_dir);
  write(final_dir / "notes.txt", "mine");
  EXPECT_THROW(staged.commit(), covsim::OutputRefused);
  EXPECT_EQ(read(final_dir / "notes.txt"), "mine");
}

// A pid that no process has: a child's, after it was reaped.
pid_t dead_pid() {
  const pid_t child = ::fork();
  if (child == 0) ::_exit(0);
  ::waitpid(child, nullptr, 0);
  return child;
}

TEST_F(OutputDirTest, StaleStagingOfDeadRunsIsRemovedOthersAreKept) {
  std::string host;
  {
    StagedDir probe(root_ / "probe");
    // .probe.partial-<host>-<pid>-<n>
    const std::string name = probe.path().filename().string();
    const std::string tail = "-" + std::to_string(::getpid()) + "-";
    host = name.substr(std::string(".probe.partial-").size(),
                       name.rfind(tail) - std::string(".probe.partial-").size());
  }
  ASSERT_FALSE(host.empty());
  const std::string dead = std::to_string(dead_pid());
  const fs::path stale = root_ / (".a.partial-" + host + "-" + dead + "-0");
  const fs::path live = root_ / (".b.partial-" + host + "-" + std::to_string(::getpid()) + "-7");
  const fs::path other_host = root_ / (".c.partial-otherhost" + host + "-" + dead + "-0");
  const fs::path moved_aside = root_ / (".d.old-" + host + "-" + dead);
  for (const fs::path& d : {stale, live, other_host, moved_aside}) {
    fs::create_directories(d);
    write(d / "timeseries.csv", "t\n");
  }
  StagedDir staged(root_ / "run");
  EXPECT_FALSE(fs::exists(stale));
  EXPECT_TRUE(fs::exists(live));
  EXPECT_TRUE(fs::exists(other_host));
  // A previous run moved aside by a commit that died is the only copy: it goes back.
  EXPECT_FALSE(fs::exists(moved_aside));
  EXPECT_EQ(read(root_ / "d" / "timeseries.csv"), "t\n");
}

// This host as staging folders spell it: `.probe.partial-<host>-<pid>-<n>`.
std::string staging_host(const fs::path& root) {
  StagedDir probe(root / "probe");
  const std::string name = probe.path().filename().string();
  const std::string head = ".probe.partial-";
  return name.substr(head.size(), name.rfind("-" + std::to_string(::getpid()) + "-") - head.size());
}

TEST_F(OutputDirTest, ReadRunMarkerGivesStatusAndSceneHash) {
  const fs::path run = root_ / "run";
  EXPECT_FALSE(covsim::read_run_marker(run).has_value());  // absent
  fs::create_directories(run);
  EXPECT_FALSE(covsim::read_run_marker(run).has_value());  // no marker
  const auto marker_says = [&](const std::string& text) {
    write(run / covsim::kRunMarker, text);
    return covsim::read_run_marker(run);
  };
  auto m = marker_says("covsim run\nstatus: complete\nscene_hash: 0123abcd\n");
  ASSERT_TRUE(m.has_value());
  EXPECT_EQ(m->status, covsim::RunStatus::complete);
  EXPECT_EQ(m->scene_hash, "0123abcd");
  m = marker_says("covsim run\nstatus: interrupted\nscene_hash: ff\n");
  ASSERT_TRUE(m.has_value());
  EXPECT_EQ(m->status, covsim::RunStatus::interrupted);
  EXPECT_EQ(m->scene_hash, "ff");
  // Written before the marker carried the hash.
  m = marker_says("covsim run\nstatus: complete\n");
  ASSERT_TRUE(m.has_value());
  EXPECT_EQ(m->status, covsim::RunStatus::complete);
  EXPECT_EQ(m->scene_hash, "");
  // No final line break.
  m = marker_says("covsim run\nstatus: complete\nscene_hash: 77");
  ASSERT_TRUE(m.has_value());
  EXPECT_EQ(m->status, covsim::RunStatus::complete);
  EXPECT_EQ(m->scene_hash, "77");
  // A status it cannot read is never taken for a complete run.
  for (const char* text :
       {"covsim run\nstatus: completed\n", "covsim run\nstatus: complete\r\n", "covsim run\n",
        "covsim run\nstatus:complete\n", "covsim run\nnot_status: complete\n"}) {
    m = marker_says(text);
    ASSERT_TRUE(m.has_value()) << text;
    EXPECT_EQ(m->status, covsim::RunStatus::failed) << text;
  }
  // Not covsim's run marker.
  EXPECT_FALSE(marker_says("status: complete\n").has_value());
  EXPECT_FALSE(marker_says("covsim report\nstatus: complete\n").has_value());
  // Links are not followed: neither to a run folder nor to a marker.
  write(run / covsim::kRunMarker, "covsim run\nstatus: complete\n");
  fs::create_directory_symlink(run, root_ / "link");
  EXPECT_FALSE(covsim::read_run_marker(root_ / "link").has_value());
  const fs::path other = root_ / "other";
  fs::create_directories(other);
  fs::create_symlink(run / covsim::kRunMarker, other / covsim::kRunMarker);
  EXPECT_FALSE(covsim::read_run_marker(other).has_value());
}

TEST_F(OutputDirTest, CommitWritesAMarkerThatReadsBack) {
  for (const auto status :
       {covsim::RunStatus::complete, covsim::RunStatus::interrupted, covsim::RunStatus::failed}) {
    const fs::path run = root_ / (std::string("run_") + covsim::to_string(status));
    StagedDir staged(run);
    staged.commit(status, "cafe0123");
    const auto m = covsim::read_run_marker(run);
    ASSERT_TRUE(m.has_value());
    EXPECT_EQ(m->status, status);
    EXPECT_EQ(m->scene_hash, "cafe0123");
  }
}

TEST_F(OutputDirTest, RemoveStaleStagingDryRunListsTheSameAndTouchesNothing) {
  const std::string host = staging_host(root_);
  ASSERT_FALSE(host.empty());
  const std::string dead = std::to_string(dead_pid());
  const fs::path stale = root_ / (".a.partial-" + host + "-" + dead + "-0");
  const fs::path stale2 = root_ / (".b.c.partial-" + host + "-" + dead + "-12");
  const fs::path live = root_ / (".d.partial-" + host + "-" + std::to_string(::getpid()) + "-0");
  const fs::path other_host = root_ / (".e.partial-x" + host + "-" + dead + "-0");
  // Moved aside by a commit that died: it goes back to its name if that is free, else it goes.
  const fs::path aside_free = root_ / (".f.old-" + host + "-" + dead);
  const fs::path aside_taken = root_ / (".g.old-" + host + "-" + dead);
  const fs::path user = root_ / ".h.partial-notes";
  for (const fs::path& d : {stale, stale2, live, other_host, aside_free, aside_taken, user}) {
    fs::create_directories(d);
    write(d / "timeseries.csv", "t\n");
  }
  fs::create_directories(root_ / "g");
  write(root_ / "g" / "new.txt", "new");
  write(root_ / (".i.partial-" + host + "-" + dead + "-0"), "a file, not a folder");
  const auto sorted = [](std::vector<fs::path> v) {
    std::sort(v.begin(), v.end());
    return v;
  };
  const std::vector<fs::path> expected = sorted({stale, stale2, aside_taken});

  const std::size_t before = entries();
  EXPECT_EQ(sorted(covsim::remove_stale_staging(root_, true)), expected);
  EXPECT_EQ(entries(), before);
  for (const fs::path& d : {stale, stale2, live, other_host, aside_free, aside_taken, user})
    EXPECT_EQ(read(d / "timeseries.csv"), "t\n") << d;
  EXPECT_FALSE(fs::exists(root_ / "f"));

  EXPECT_EQ(sorted(covsim::remove_stale_staging(root_)), expected);
  for (const fs::path& d : expected) EXPECT_FALSE(fs::exists(d)) << d;
  for (const fs::path& d : {live, other_host, user}) EXPECT_TRUE(fs::exists(d)) << d;
  EXPECT_FALSE(fs::exists(aside_free));
  EXPECT_EQ(read(root_ / "f" / "timeseries.csv"), "t\n");
  EXPECT_EQ(read(root_ / "g" / "new.txt"), "new");
  EXPECT_TRUE(covsim::remove_stale_staging(root_).empty());  // nothing left to do
  EXPECT_TRUE(covsim::remove_stale_staging(root_ / "absent", true).empty());
}

}  // namespace
