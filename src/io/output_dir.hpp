// Output folders that appear whole or not at all: a run writes into a temporary sibling and
// commit() swaps it into place, so a crash or a full disk never leaves a half-written folder
// where a complete one is expected.
#pragma once

#include <filesystem>
#include <string>

namespace covsim {

/// A fresh temporary folder `<parent>/.<name>.partial-<pid>-<n>` next to `final_dir`.
/// commit() replaces `final_dir` by it; otherwise the destructor removes it.
class StagedDir {
 public:
  /// Creates the parents of `final_dir` and the temporary folder; throws std::runtime_error
  /// naming the path and the reason when it cannot.
  explicit StagedDir(std::filesystem::path final_dir);
  ~StagedDir();
  StagedDir(const StagedDir&) = delete;
  StagedDir& operator=(const StagedDir&) = delete;

  /// The temporary folder to write into (before commit), or the final one (after).
  const std::filesystem::path& path() const { return committed_ ? final_ : temp_; }
  const std::filesystem::path& final_path() const { return final_; }
  bool committed() const { return committed_; }

  /// Moves an existing `final_dir` aside to `.<name>.old-<pid>`, renames the temporary folder
  /// to `final_dir`, then removes the old one. Throws std::runtime_error naming the paths;
  /// on failure the old folder is put back where possible. A second call is a no-op.
  void commit();

 private:
  std::filesystem::path final_;
  std::filesystem::path temp_;
  bool committed_ = false;
};

/// Writes `content` to `file` through a temporary sibling and a rename, so readers never see
/// a partial file. Throws std::runtime_error naming the file on any failure (a full disk
/// included: the stream is checked after flush and close).
void write_file_atomic(const std::filesystem::path& file, const std::string& content);

}  // namespace covsim
