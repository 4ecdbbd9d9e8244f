// Files and folders for tests: a file's bytes, and temporary folders that tests running at once
// in several processes do not share.
#pragma once

#include <filesystem>
#include <string>

namespace covsim {

// The bytes of the file at `path`; "" when it cannot be opened, so that the check on what it
// should hold fails rather than the test aborting.
std::string read_file(const std::filesystem::path& path);

// `<temp>/covsim_<name>_<pid>`, with whatever an earlier run left there removed. It is not
// created: a test may check that the code under test creates it, or writes nothing at all.
std::filesystem::path fresh_temp_dir(const std::string& name);

// The running test's suite and name, the '/' of parameterised ones as '_': part of a folder
// name that no other test in the process shares.
std::string test_name();

// A fresh_temp_dir, created, and removed with this object, also when an assertion ends the
// test early.
class TempDir {
 public:
  explicit TempDir(const std::string& name);
  ~TempDir();
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;

  const std::filesystem::path& path() const { return path_; }

 private:
  std::filesystem::path path_;
};

}  // namespace covsim
