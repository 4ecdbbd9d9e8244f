// Output folders that appear whole or not at all, and never at the cost of a user's data.
// A run writes into a temporary sibling and commit() swaps it into place, so a crash or a
// full disk never leaves a half-written folder where a complete one is expected; the swap
// only ever replaces nothing, an empty folder, or a folder that carries covsim's marker.
#pragma once

#include <filesystem>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace covsim {

/// The output path may not be used: it holds something that is not a covsim run (or a run
/// that may not be replaced). Bad input, exit 2; nothing was touched.
class OutputRefused : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// How a run folder ended; written to its marker file and to summary.json.
enum class RunStatus { complete, interrupted, failed };
const char* to_string(RunStatus s);

/// The marker file that makes a folder a covsim run folder.
inline constexpr const char* kRunMarker = ".covsim-run";

/// A kind of folder covsim writes, known by its marker file, whose first line is
/// "covsim <noun>": a staged folder only ever replaces a folder of its own kind.
struct FolderKind {
  const char* noun;    ///< "run", "report"
  const char* marker;  ///< the marker file's name
};
inline constexpr FolderKind kRunFolder{"run", kRunMarker};
inline constexpr FolderKind kReportFolder{"report", ".covsim-report"};

/// Whether `dir` is a folder (not a link) holding covsim's run marker.
bool is_run_folder(const std::filesystem::path& dir);

/// What a run folder's marker says: how the run ended and the hash of its resolved scene
/// (empty for folders written before the marker carried it).
struct RunMarker {
  RunStatus status = RunStatus::failed;
  std::string scene_hash;
};

/// The marker of the run folder `dir`, or nothing when `dir` is not a run folder. A status
/// that cannot be read counts as `failed`: such a folder is never taken for a complete run.
std::optional<RunMarker> read_run_marker(const std::filesystem::path& dir);

/// Why a run (or another `kind` of folder) may not be written to `dir`, or an empty string
/// when it may: `dir` is absent, an empty folder, or a folder of that kind and `replace_run`
/// is set. A file, a device, a symbolic link or a folder with anything else in it (a folder
/// of another kind too) is never replaced.
std::string output_refusal(const std::filesystem::path& dir, bool replace_run,
                           const FolderKind& kind = kRunFolder);

/// A fresh temporary folder `<parent>/.<name>.partial-<host>-<pid>-<n>` next to `final_dir`.
/// commit() replaces `final_dir` by it; otherwise the destructor removes it.
class StagedDir {
 public:
  /// Refuses (OutputRefused) a `final_dir` that output_refusal() refuses; removes stale
  /// staging folders of runs on this host that are no longer alive from the parent; creates
  /// the parents and the temporary folder. Throws std::runtime_error naming the path and the
  /// reason when it cannot.
  /// `kind` is what the folder becomes: its marker is written at commit.
  explicit StagedDir(std::filesystem::path final_dir, bool replace_run = false,
                     const FolderKind& kind = kRunFolder);
  ~StagedDir();
  StagedDir(const StagedDir&) = delete;
  StagedDir& operator=(const StagedDir&) = delete;

  /// The temporary folder to write into (before commit), or the final one (after).
  const std::filesystem::path& path() const { return committed_ ? final_ : temp_; }
  const std::filesystem::path& final_path() const { return final_; }
  bool committed() const { return committed_; }

  /// Writes the marker of its kind with `status` and `scene_hash`, moves an existing folder
  /// at `final_dir` aside, renames the temporary folder to `final_dir`, then removes the old one.
  /// The target is checked again first: whatever appeared there meanwhile is refused, never
  /// removed. Throws naming the paths; on failure the old folder is put back where possible. A
  /// second call is a no-op.
  void commit(RunStatus status = RunStatus::complete, const std::string& scene_hash = {});

 private:
  std::filesystem::path final_;
  std::filesystem::path temp_;
  bool replace_run_ = false;
  FolderKind kind_ = kRunFolder;
  bool committed_ = false;
};

/// Removes `<parent>/.<anything>.partial-<host>-<pid>-<n>` and `.old-<host>-<pid>` folders
/// whose process on this host is gone (killed, crashed); returns the paths it removed (an
/// `.old-` folder whose original name is free is put back instead, and not listed).
/// Folders of live processes, and of other hosts sharing the file system, are kept.
/// With `dry_run` nothing is touched and the paths that would go are returned.
std::vector<std::filesystem::path> remove_stale_staging(const std::filesystem::path& parent,
                                                        bool dry_run = false);

/// Writes `content` to `file` through a temporary sibling and a rename, so readers never see
/// a partial file. Throws std::runtime_error naming the file on any failure (a full disk
/// included: the stream is checked after flush and close).
void write_file_atomic(const std::filesystem::path& file, const std::string& content);

}  // namespace covsim
