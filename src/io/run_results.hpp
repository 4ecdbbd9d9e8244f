// Finished run folders read back, for merging many runs into a report: where they are below
// a folder, what their summary.json (schema 2) says, and E(t) from their global.csv.
// nlohmann-json lives here only.
#pragma once

#include <cstdint>
#include <filesystem>
#include <map>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "covsim/core/statistics.hpp"
#include "covsim/io/output_dir.hpp"

namespace covsim {

/// The layout of summary.json: what covsim run writes and the only one this reader merges.
inline constexpr std::int64_t kSummarySchemaVersion = 2;

/// A run folder that cannot be merged: its message names the file and the reason.
class RunReadError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// A summary.json of another schema (an older covsim, or a newer one): not mixed in.
class OtherSchemaError : public RunReadError {
 public:
  using RunReadError::RunReadError;
};

/// What a run's summary.json says about it. Optional numbers are null in the summary: a
/// time never reached, a distance without a second robot or an obstacle, a diverged value.
/// Where each number is in the summary, and what it means: io/summary_fields.hpp.
struct RunResult {
  std::filesystem::path folder;
  RunStatus status = RunStatus::failed;
  std::string stop_reason;  ///< `failure` of a failed run, `interrupted_by` of an interrupted one
  std::string scene;
  std::string scene_hash;
  std::int64_t seed = 0;
  std::vector<std::string> command_line;
  /// Scene key path -> value as given on the command line (--set, --seed, --duration).
  std::map<std::string, std::string> overrides;
  std::string host;
  std::string started_at;  ///< ISO 8601 UTC
  std::string ended_at;
  /// E at or below which the run counts as covered: the scene's own, so runs of different
  /// scenes mean different things by covered (crowded 1 %, panagou2015 0.1 %).
  std::optional<double> covered_threshold;
  std::optional<double> time_to_covered;      ///< s, first E <= covered_threshold
  std::optional<double> time_to_E_1pct;       ///< s, first E <= 1 %
  std::optional<double> time_to_E_tenth_pct;  ///< s, first E <= 0.1 %
  std::optional<double> time_to_E_zero;       ///< s, first E = 0
  std::optional<double> E_180;                ///< coverage.E_180, E at t = 180 s
  /// coverage.final_uncovered_fraction: E at the end of the run
  std::optional<double> final_uncovered_fraction;
  std::optional<double> min_pair_distance;       ///< m
  std::optional<double> min_obstacle_clearance;  ///< m
  std::optional<double> r;                       ///< the avoidance radius, m
  std::optional<double> contacts;
  std::optional<double> violations;
  std::optional<double> distance;        ///< m, all robots' paths together
  std::optional<double> control_energy;  ///< integral of u^2 + omega^2, all robots together
  std::optional<double> sim_time;        ///< s
  std::optional<double> wall_s;
};

/// The run folders at or below `root` (a folder itself holding the run marker is the only
/// one), sorted. Hidden folders (staging folders of runs in progress) are not entered, nor
/// are run folders or symbolic links. Throws std::runtime_error naming a folder that cannot
/// be listed.
std::vector<std::filesystem::path> find_run_folders(const std::filesystem::path& root);

/// Reads the run folder `dir`: its marker and summary.json, which must agree on the status.
/// Throws OtherSchemaError for a summary without schema_version 2, RunReadError for a
/// missing or unreadable summary, one that is not JSON, or a field missing or of the wrong
/// type (named with its path, e.g. coverage.time_to_E.1%).
RunResult read_run_result(const std::filesystem::path& dir);

/// E(t) of the run folder `dir`, from the t and E columns of its global.csv. Throws
/// RunReadError naming the file (and the line) when it is missing, has another header, no
/// rows, or a row whose t and E are not numbers with t increasing.
Series read_error_series(const std::filesystem::path& dir);

}  // namespace covsim
