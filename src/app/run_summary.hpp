// summary.json: what a run's outcome is, in one object, from the scene, the last record and
// what the run followed along the way (when E fell to each level, E over the reachable cells,
// the run's provenance).
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "covsim/app/step_record.hpp"
#include "covsim/io/output_dir.hpp"
#include "covsim/io/run_log.hpp"
#include "covsim/io/scene.hpp"

namespace covsim {

std::string utc_now();  ///< ISO 8601, seconds
std::string host_name();

// Provenance of a run, for summary.json.
struct RunIdentity {
  std::vector<std::string> command_line;
  std::vector<Override> overrides;
  std::string host;
  std::string started_at;
  std::string ended_at;
  int stop_signal = 0;
  /// What stopped an interrupted run: the signal's name, or what the caller said (a Python
  /// KeyboardInterrupt); empty while it runs on.
  std::string interrupted_by{};
};

// When E first fell to 1 %, 0.1 % and 0.
struct CoverageTimes {
  /// The time at which coverage comparisons read E (the paper's figures end at 180 s).
  static constexpr double kHorizon = 180.0;
  std::optional<double> one_percent, tenth_percent, zero;
  std::optional<double> E_at_horizon;
  void update(const StepRecord& rec) {
    if (!one_percent && rec.E <= 0.01) one_percent = rec.t_end;
    if (!tenth_percent && rec.E <= 0.001) tenth_percent = rec.t_end;
    if (!zero && rec.E <= 0.0) zero = rec.t_end;
    if (!E_at_horizon && rec.t_end >= kHorizon - 1e-9) E_at_horizon = rec.E;
  }
  /// E at the horizon; a run that stopped covered before it holds its final E (E never
  /// rises); a run cut short otherwise has none.
  std::optional<double> E_180(const StepRecord& rec, bool covered) const {
    if (E_at_horizon) return E_at_horizon;
    if (covered) return rec.E;
    return std::nullopt;
  }
};

// E over the cells some footprint can reach (core/reachable.hpp), held r from obstacles: E
// itself counts cells that no robot of the run can see, which no controller brings E below.
struct ReachableCoverage {
  double standoff = 0.0, reach = 0.0;
  std::vector<std::size_t> unreachable;
  std::int64_t reachable = 0;
  double E = 1.0;
  std::optional<double> one_percent, tenth_percent;

  void init(const Scene& s, const CoverageMap& global);
  void update(const StepRecord& rec);
  JsonObject json(const CoverageMap& global) const;
};

/// summary.json without the outputs' own parts (render, longest_stretch, chatter, ...).
JsonObject summary_of(const Scene& s, const StepRecord& rec, double wall_s,
                      std::optional<double> time_to_covered, const CoverageTimes& times,
                      int threads, const JsonObject& render,
                      const std::vector<std::string>& warnings, RunStatus status,
                      const std::optional<std::string>& failure, const RunIdentity& id);

}  // namespace covsim
