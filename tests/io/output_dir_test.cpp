#include "covsim/io/output_dir.hpp"

#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <fstream>
#include <functional>
#include <iterator>
#include <map>
#include <string>
#include <vector>

#include "covsim/io/target_lock.hpp"
#include "support/child_process.hpp"
#include "support/files.hpp"

namespace fs = std::filesystem;
using covsim::dead_pid;
using covsim::read_file;
using covsim::StagedDir;
using covsim::write_file_atomic;

namespace {

// A fresh empty folder per test, removed afterwards.
class OutputDirTest : public ::testing::Test {
 protected:
  static void write(const fs::path& p, const std::string& s) { std::ofstream(p) << s; }
  // A run folder as covsim writes it, marker and manifest included, holding `files`.
  static void make_run(const fs::path& dir,
                       const std::vector<std::pair<std::string, std::string>>& files,
                       covsim::RunStatus status = covsim::RunStatus::complete) {
    StagedDir staged(dir, true);
    for (const auto& [name, text] : files) {
      fs::create_directories((staged.path() / name).parent_path());
      write(staged.path() / name, text);
    }
    staged.commit(status, "0123abcd");
  }
  // The same, made elsewhere and moved to `dir`: a name of a leftover's shape is made without
  // a StagedDir's start-up tidying the leftovers already in place.
  void make_run_as(const fs::path& dir,
                   const std::vector<std::pair<std::string, std::string>>& files) {
    const fs::path scratch = root_.string() + "_scratch";
    fs::remove_all(scratch);
    make_run(scratch / "run", files);
    fs::rename(scratch / "run", dir);
    fs::remove_all(scratch);
  }
  // Every entry below `dir`: path, kind, and a file's content or a link's target.
  static std::map<std::string, std::string> snapshot(const fs::path& dir) {
    std::map<std::string, std::string> s;
    for (auto it = fs::recursive_directory_iterator(dir); it != fs::recursive_directory_iterator();
         ++it) {
      const std::string rel = it->path().lexically_relative(dir).generic_string();
      if (it->is_symlink()) {
        s[rel] = "link " + fs::read_symlink(it->path()).string();
      } else if (it->is_directory()) {
        s[rel] = "folder";
      } else {
        s[rel] = "file " + read_file(it->path());
      }
    }
    return s;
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

  const covsim::TempDir temp_{"output_dir_" + covsim::test_name()};
  const fs::path root_ = temp_.path();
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
  EXPECT_EQ(read_file(final_dir / "a.txt"), "new");
  EXPECT_EQ(entries(), 1u);  // no temporary or old folder left beside it
}

TEST_F(OutputDirTest, CommitReplacesAnEarlierRunWhole) {
  const fs::path final_dir = root_ / "run";
  make_run(final_dir, {{"sub/x.txt", "old"}, {"stale.txt", "old"}, {"a.txt", "old"}});
  {
    StagedDir staged(final_dir, true);
    write(staged.path() / "a.txt", "new");
    EXPECT_EQ(read_file(final_dir / "a.txt"), "old");  // untouched until commit
    staged.commit();
  }
  EXPECT_EQ(read_file(final_dir / "a.txt"), "new");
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
  make_run(final_dir, {{"a.txt", "old"}});
  { StagedDir staged(final_dir, true); }
  EXPECT_EQ(read_file(final_dir / "a.txt"), "old");
  EXPECT_EQ(entries(), 1u);
}

TEST_F(OutputDirTest, StagedDirsForTwoFoldersOfOneParentDoNotCollide) {
  StagedDir a(root_ / "run");
  StagedDir b(root_ / "run2");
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
  EXPECT_EQ(read_file(f), "first");
  write_file_atomic(f, std::string("se\0cond", 7));
  EXPECT_EQ(read_file(f), std::string("se\0cond", 7));
  write_file_atomic(f, "");
  EXPECT_EQ(read_file(f), "");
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
  EXPECT_EQ(read_file(root_ / "file"), "x");
}

TEST_F(OutputDirTest, RefusesWhatIsNotACovsimRunAndTouchesNothing) {
  write(root_ / "thesis.tex", "chapter 1");
  expect_refused(root_ / "thesis.tex", true, "is a file");
  EXPECT_EQ(read_file(root_ / "thesis.tex"), "chapter 1");

  fs::create_directories(root_ / "papers");
  write(root_ / "papers" / "thesis.tex", "chapter 2");
  expect_refused(root_ / "papers", true, "not a covsim run");
  EXPECT_EQ(read_file(root_ / "papers" / "thesis.tex"), "chapter 2");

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
  make_run(final_dir, {{"a.txt", "old"}});
  expect_refused(final_dir, false, "--overwrite");
  EXPECT_EQ(read_file(final_dir / "a.txt"), "old");
  EXPECT_TRUE(covsim::output_refusal(final_dir, true).empty());
}

TEST_F(OutputDirTest, AnEmptyFolderIsUsed) {
  const fs::path final_dir = root_ / "empty";
  fs::create_directories(final_dir);
  StagedDir staged(final_dir);
  write(staged.path() / "a.txt", "new");
  staged.commit();
  EXPECT_EQ(read_file(final_dir / "a.txt"), "new");
}

TEST_F(OutputDirTest, CommitWritesTheMarkerWithTheStatus) {
  StagedDir staged(root_ / "run");
  staged.commit(covsim::RunStatus::failed);
  EXPECT_TRUE(covsim::is_run_folder(root_ / "run"));
  EXPECT_EQ(read_file(root_ / "run" / covsim::kRunMarker),
            "covsim run\nstatus: failed\nfiles: 0\n");
}

TEST_F(OutputDirTest, AFolderOfAnotherKindReplacesOnlyItsOwnKind) {
  const fs::path report = root_ / "report";
  {
    StagedDir staged(report, true, covsim::kReportFolder);
    write(staged.path() / "report.md", "old");
    staged.commit();
  }
  EXPECT_EQ(read_file(report / ".covsim-report"),
            "covsim report\nstatus: complete\nfiles: 1\nf 3 report.md\n");
  EXPECT_FALSE(covsim::is_run_folder(report));
  expect_refused(report, true, "not a covsim run");  // a run never replaces a report
  StagedDir again(report, true, covsim::kReportFolder);
  write(again.path() / "report.md", "new");
  again.commit();
  EXPECT_EQ(read_file(report / "report.md"), "new");

  const fs::path run = root_ / "run";
  make_run(run, {});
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
  EXPECT_EQ(read_file(final_dir / "notes.txt"), "mine");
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
  // A status covsim never writes makes it no covsim marker: never a complete run.
  for (const char* text : {"covsim run\nstatus: completed\n", "covsim run\nstatus: complete\r\n",
                           "covsim run\n", "covsim run\nstatus:complete\n",
                           "covsim run\nnot_status: complete\n", "covsim run\nstatus: weird\n"}) {
    EXPECT_FALSE(marker_says(text).has_value()) << text;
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

// A staging folder as covsim makes it for `pid` of this host: its marker names it.
void make_staging(const fs::path& dir, const std::string& host, const std::string& pid) {
  fs::create_directories(dir);
  std::ofstream(dir / covsim::kStagingMarker)
      << "covsim staging\nfolder: " << dir.filename().string() << "\nhost: " << host
      << "\npid: " << pid << "\n";
  std::ofstream(dir / "timeseries.csv") << "t\n";
}

std::vector<fs::path> paths_of(const std::vector<covsim::LeftoverAction>& actions,
                               covsim::LeftoverAction::Kind kind) {
  std::vector<fs::path> v;
  for (const auto& a : actions) {
    if (a.kind == kind) v.push_back(a.path);
  }
  std::sort(v.begin(), v.end());
  return v;
}

TEST_F(OutputDirTest, StaleLeftoversAreCovsimsOnlyAndTheDryRunSaysTheSame) {
  using K = covsim::LeftoverAction::Kind;
  const std::string host = staging_host(root_);
  ASSERT_FALSE(host.empty());
  const std::string dead = std::to_string(dead_pid());
  const fs::path stale = root_ / (".a.partial-" + host + "-" + dead + "-0");
  const fs::path stale2 = root_ / (".b.c.partial-" + host + "-" + dead + "-12");
  const fs::path live = root_ / (".d.partial-" + host + "-" + std::to_string(::getpid()) + "-0");
  const fs::path other_host = root_ / (".e.partial-x" + host + "-" + dead + "-0");
  for (const fs::path& d : {stale, stale2}) make_staging(d, host, dead);
  make_staging(live, host, std::to_string(::getpid()));
  make_staging(other_host, "x" + host, dead);
  // Moved aside by a commit that died: back to its name if that is free, else removed.
  const fs::path aside_free = root_ / (".f.old-" + host + "-" + dead);
  const fs::path aside_taken = root_ / (".g.old-" + host + "-" + dead);
  make_run_as(aside_free, {{"timeseries.csv", "t\n"}});
  make_run_as(aside_taken, {{"timeseries.csv", "t\n"}});
  fs::create_directories(root_ / "g");
  write(root_ / "g" / "new.txt", "new");
  // A user's folders under such names: no marker, a marker naming another folder, a run
  // folder holding the user's own file. None is touched.
  const fs::path user_plain = root_ / (".mywork.partial-" + host + "-" + dead + "-0");
  fs::create_directories(user_plain / "chapters");
  write(user_plain / "thesis.tex", "mine");
  const fs::path user_copied = root_ / (".copy.partial-" + host + "-" + dead + "-1");
  make_staging(user_copied, host, dead);
  fs::copy_file(stale / covsim::kStagingMarker, user_copied / covsim::kStagingMarker,
                fs::copy_options::overwrite_existing);
  const fs::path user_backup = root_ / (".backup.old-" + host + "-" + dead);
  fs::create_directories(user_backup);
  write(user_backup / "thesis.tex", "mine");
  const fs::path user_run_aside = root_ / (".h.old-" + host + "-" + dead);
  make_run_as(user_run_aside, {{"timeseries.csv", "t\n"}});
  write(user_run_aside / "notes.md", "mine");
  write(root_ / (".i.partial-" + host + "-" + dead + "-0"), "a file, not a folder");
  const auto mine = snapshot(root_);

  const std::vector<covsim::LeftoverAction> dry = covsim::stale_leftovers(root_, true);
  EXPECT_EQ(snapshot(root_), mine);  // the dry run touches nothing
  const std::vector<fs::path> removed = {stale, stale2, aside_taken};
  EXPECT_EQ(paths_of(dry, K::remove), removed);
  EXPECT_EQ(paths_of(dry, K::restore), std::vector<fs::path>{aside_free});
  std::vector<fs::path> skipped = {user_plain, user_copied, user_backup, user_run_aside,
                                   root_ / (".i.partial-" + host + "-" + dead + "-0")};
  std::sort(skipped.begin(), skipped.end());
  EXPECT_EQ(paths_of(dry, K::skip), skipped);

  const std::vector<covsim::LeftoverAction> real = covsim::stale_leftovers(root_);
  ASSERT_EQ(real.size(), dry.size());
  // The same words: "would remove P (why)" for "removed P (why)", and so on.
  const auto tail = [](std::string text, int words) {
    for (int i = 0; i < words; ++i) text.erase(0, text.find(' ') + 1);
    return text;
  };
  for (std::size_t i = 0; i < real.size(); ++i) {
    EXPECT_EQ(real[i].kind, dry[i].kind);
    EXPECT_EQ(tail(covsim::describe(dry[i], true), 2), tail(covsim::describe(real[i], false), 1));
  }
  for (const fs::path& d : removed) EXPECT_FALSE(fs::exists(d)) << d;
  EXPECT_TRUE(fs::exists(live));
  EXPECT_TRUE(fs::exists(other_host));
  EXPECT_FALSE(fs::exists(aside_free));
  EXPECT_EQ(read_file(root_ / "f" / "timeseries.csv"), "t\n");
  EXPECT_EQ(read_file(root_ / "g" / "new.txt"), "new");
  for (const fs::path& u : {user_plain, user_copied, user_backup, user_run_aside}) {
    const std::string rel = u.filename().string();
    for (const auto& [path, what] : mine) {
      if (path.rfind(rel, 0) == 0) {
        EXPECT_EQ(snapshot(root_).at(path), what) << path;
      }
    }
  }
  EXPECT_FALSE(fs::exists(root_ / "backup"));
  EXPECT_TRUE(paths_of(covsim::stale_leftovers(root_), K::remove).empty());  // nothing left
  EXPECT_TRUE(covsim::stale_leftovers(root_ / "absent", true).empty());
}

TEST_F(OutputDirTest, OverwriteRemovesExactlyWhatTheManifestLists) {
  const fs::path run = root_ / "run";
  make_run(run, {{"summary.json", "{}"}, {"frames/robot_0/f.png", "png"}});
  // The user's own files, a nested one, a folder and a link: each refuses the replacement.
  const std::vector<std::pair<std::string, std::function<void()>>> additions = {
      {"notes.md", [&] { write(run / "notes.md", "mine"); }},
      {"analysis", [&] { fs::create_directories(run / "analysis"); }},
      {"frames/robot_0/notes.txt", [&] { write(run / "frames" / "robot_0" / "notes.txt", "n"); }},
      {"link", [&] { fs::create_symlink(root_ / "target", run / "link"); }},
  };
  write(root_ / "target", "the link's target");
  for (const auto& [name, add] : additions) {
    add();
    const auto before = snapshot(root_);
    expect_refused(run, true, name);
    expect_refused(run, true, "move that out of the folder, or remove the folder yourself");
    EXPECT_EQ(snapshot(root_), before) << name;
    EXPECT_THROW(covsim::remove_owned_folder(run), covsim::OutputRefused);
    EXPECT_EQ(snapshot(root_), before) << name;
    fs::remove_all(run / name);
    EXPECT_FALSE(fs::exists(run / name));
  }
  EXPECT_EQ(read_file(root_ / "target"), "the link's target");
  StagedDir again(run, true);
  write(again.path() / "summary.json", "{\"new\": 1}");
  again.commit();
  EXPECT_EQ(read_file(run / "summary.json"), "{\"new\": 1}");
  EXPECT_FALSE(fs::exists(run / "frames"));
}

TEST_F(OutputDirTest, AForgedDamagedOrCopiedMarkerIsNotCovsims) {
  const fs::path forged = root_ / "F";
  fs::create_directories(forged / "chapters");
  write(forged / "thesis.tex", "t");
  write(forged / covsim::kRunMarker, "covsim run\nstatus: complete\n");
  auto before = snapshot(root_);
  expect_refused(forged, true, "no manifest");
  EXPECT_EQ(snapshot(root_), before);

  // A genuine marker copied into another folder does not match that folder.
  make_run(root_ / "real", {{"summary.json", "{}"}});
  const fs::path copied = root_ / "copied";
  fs::create_directories(copied);
  write(copied / "summary.json", "{\"mine\": true}");
  fs::copy_file(root_ / "real" / covsim::kRunMarker, copied / covsim::kRunMarker);
  before = snapshot(root_);
  expect_refused(copied, true, "does not match its folder");
  EXPECT_EQ(snapshot(root_), before);

  // A listed file the user edited, or removed.
  write(root_ / "real" / "summary.json", "{\"edited\": true}");
  expect_refused(root_ / "real", true, "summary.json");
  fs::remove(root_ / "real" / "summary.json");
  expect_refused(root_ / "real", true, "is missing");
  EXPECT_EQ(covsim::check_folder(root_ / "real").state, covsim::FolderCheck::State::damaged);

  // A manifest that climbs out of its folder is no manifest.
  const fs::path climbing = root_ / "climbing";
  fs::create_directories(climbing);
  write(climbing / covsim::kRunMarker, "covsim run\nstatus: complete\nfiles: 1\nf 1 ../target\n");
  expect_refused(climbing, true, "no manifest");
  write(forged / covsim::kRunMarker, "covsim run\nstatus: failed\n");
  expect_refused(forged, true, "no manifest");
  write(forged / covsim::kRunMarker, "covsim run\nstatus: weird\n");
  expect_refused(forged, true, "which covsim never writes");
  EXPECT_EQ(read_file(forged / "thesis.tex"), "t");
}

TEST_F(OutputDirTest, ASecondWriterOfOneTargetIsRefusedAtTheStart) {
  const fs::path run = root_ / "run";
  StagedDir first(run);
  try {
    StagedDir second(run);
    ADD_FAILURE() << "a second writer of " << run << " was let in";
  } catch (const covsim::OutputRefused& e) {
    EXPECT_NE(std::string(e.what()).find("another covsim process"), std::string::npos) << e.what();
  }
  EXPECT_TRUE(fs::exists(covsim::lock_path_of(run)));
  first.commit();
  EXPECT_FALSE(fs::exists(covsim::lock_path_of(run)));  // released at commit
  { StagedDir third(run, true); }
  EXPECT_FALSE(fs::exists(covsim::lock_path_of(run)));  // released when dropped
  EXPECT_EQ(entries(), 1u);
}

TEST_F(OutputDirTest, AStaleLockIsTakenOverAndAnotherHostsIsReported) {
  const fs::path run = root_ / "run";
  const std::string host = staging_host(root_);
  write(covsim::lock_path_of(run),
        "covsim lock\nhost: " + host + "\npid: " + std::to_string(dead_pid()) + "\n");
  EXPECT_TRUE(covsim::is_stale_lock(covsim::lock_path_of(run)));
  { StagedDir taken(run); }
  EXPECT_FALSE(fs::exists(covsim::lock_path_of(run)));
  write(covsim::lock_path_of(run), "covsim lock\nhost: elsewhere\npid: 1\n");
  expect_refused(run, false, "on host elsewhere");
  EXPECT_FALSE(covsim::is_stale_lock(covsim::lock_path_of(run)));
  write(covsim::lock_path_of(run), "my own file");
  expect_refused(run, false, "not a covsim lock");
  EXPECT_EQ(read_file(covsim::lock_path_of(run)), "my own file");
}

}  // namespace
