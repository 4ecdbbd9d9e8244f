#include "io/output_dir.hpp"

#include <unistd.h>

#include <fstream>
#include <iterator>
#include <string>

#include <gtest/gtest.h>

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
  std::size_t entries() const {
    return static_cast<std::size_t>(std::distance(fs::directory_iterator(root_), fs::directory_iterator()));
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

TEST_F(OutputDirTest, CommitReplacesAnExistingFolderWhole) {
  const fs::path final_dir = root_ / "run";
  fs::create_directories(final_dir / "sub");
  write(final_dir / "stale.txt", "old");
  write(final_dir / "a.txt", "old");
  {
    StagedDir staged(final_dir);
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
  { StagedDir staged(final_dir); }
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

}  // namespace
