// `covsim sweep` as a command: --dry-run lists the runs and writes nothing, --emit refuses to
// replace what is not a plain file (or a file, without --overwrite) and options that do not go
// together, and a folder that is not this sweep's is refused.
#include "covsim/app/sweep.hpp"

#include <gtest/gtest.h>
#include <sys/stat.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "app/sweep_fixture.hpp"

namespace covsim {
namespace {

using namespace sweep_test;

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
                              "render.enabled=false", "--set", "outputs.replay=false", "--seed",
                              "2", "--quiet"})),
            0)
      << log();
  ASSERT_EQ(exit_code(covsim({"sweep", file.string(), "--out", out.string(), "--dry-run"})), 0);
  EXPECT_NE(log().find("seed-2  (complete)"), std::string::npos) << log();
  EXPECT_EQ(log().find("seed-1  (complete)"), std::string::npos) << log();
  EXPECT_EQ(std::distance(fs::directory_iterator(out), fs::directory_iterator()), 2);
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
