// Sweep files: a base scene, axes of scene keys with their values, how the axes combine, and
// the resources of a batch job. Parsed here (yaml-cpp stays in io); src/app/sweep_plan.hpp
// turns a spec into runs, and `covsim sweep` (src/app/sweep.hpp) runs them.
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "covsim/io/scene.hpp"

namespace covsim {

/// One swept scene key and its values, as YAML scalars' text. Lines are 0-based lines of the
/// sweep file, -1 where unknown, so that a value the base scene rejects is named with its line.
struct SweepAxis {
  std::string key;
  std::vector<std::string> values;
  int line = -1;                 ///< the axis's key
  std::vector<int> value_lines;  ///< per value: its own line, or its range's
};

enum class SweepCombine { product, zip };

/// What an sbatch job-array script asks of Slurm for each run.
struct SlurmResources {
  std::string time = "01:00:00";  ///< Slurm's --time (minutes, MM:SS, HH:MM:SS, D-HH:MM ...)
  int cpus_per_task = 1;
  std::string mem = "2G";  ///< Slurm's --mem (a number with K, M, G or T)
  std::optional<std::string> partition;
  std::vector<std::string> sbatch;  ///< further `#SBATCH` options, e.g. --qos=low
  /// Shell lines each task runs before its run, e.g. `module load gcc`,
  /// `source venv/bin/activate`, `export OMP_NUM_THREADS=1`: one line each, no line break.
  std::vector<std::string> setup;
};

struct SweepSpec {
  std::filesystem::path file;  ///< the sweep file
  std::string name;            ///< `name`, default the file's stem
  std::filesystem::path base;  ///< `base`: the scene, resolved against the sweep file's folder
  std::optional<std::filesystem::path> out;  ///< `out`, relative to the current folder
  SweepCombine combine = SweepCombine::product;
  std::vector<Override> set;    ///< `set`: overrides every run shares
  std::vector<SweepAxis> axes;  ///< in the file's order
  int base_line = -1;           ///< 0-based line of `base`
  std::vector<int> set_lines;   ///< per entry of `set`: its 0-based line
  int axes_line = -1;           ///< 0-based line of `axes`
  SlurmResources slurm;
};

/// The most runs one sweep may expand to.
inline constexpr std::size_t kMaxSweepRuns = 10000;

/// Reads and checks a sweep file. Throws SceneError as `file:line: field: reason` for an
/// unreadable file, unknown or duplicate keys, a base that is missing, not a regular file or
/// the sweep file itself, an empty or duplicate axis, a value that is not a scalar, a bad or
/// reversed range, zip axes of unequal length, too many runs, bad Slurm resources or a Slurm
/// set-up that is not a list of single lines.
/// Whether the base scene accepts the values is checked by plan_sweep (src/app/sweep_plan.hpp).
SweepSpec load_sweep(const std::filesystem::path& file);

}  // namespace covsim
