// The plan of a sweep: the runs a sweep file names, each checked against the base scene before
// any starts, and the `covsim run` command of each. Every run is a plain
// `covsim run BASE --set ... --out FOLDER --skip-complete`, so any engine that runs the commands
// gets the same folders, and a re-run skips what is complete.
#pragma once

#include <cstddef>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "covsim/app/resources.hpp"
#include "covsim/io/sweep_file.hpp"

namespace covsim {

struct SweepRun {
  std::string name;                 ///< folder name: `key-value_key-value`, in axis order
  std::filesystem::path folder;     ///< absolute
  std::vector<Override> overrides;  ///< the sweep's `set`, then this run's axis values
  std::string scene_hash;           ///< of the resolved scene
};

struct SweepPlan {
  SweepSpec spec;
  std::filesystem::path out;  ///< the sweep's folder, absolute
  std::vector<SweepRun> runs;
};

/// The runs of the sweep file, each checked by loading the base scene with its overrides: an
/// axis value the scene rejects throws SceneError naming the sweep file, the axis, the value
/// and the scene's reason, before any run starts; so does a run that would need more memory
/// than `limit` (default: half of physical memory). `out` overrides the file's `out`.
SweepPlan plan_sweep(const std::filesystem::path& file,
                     const std::optional<std::filesystem::path>& out,
                     const std::optional<MemoryLimit>& limit = std::nullopt);

/// The command that runs one run of the plan, as argv (absolute paths).
std::vector<std::string> run_command(const SweepPlan& plan, const SweepRun& run,
                                     const std::filesystem::path& covsim_binary, int threads,
                                     bool overwrite);

/// `1 run`, `n runs`: how the sweep's messages count runs.
std::string runs_word(std::size_t n);

}  // namespace covsim
