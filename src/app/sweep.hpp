// `covsim sweep`: the runs a sweep file names, checked before any starts, then run locally in
// N processes or written out as a GNU parallel job list or a Slurm job-array script. Every run
// is a plain `covsim run BASE --set ... --out FOLDER --skip-complete`, so any engine that runs
// the commands gets the same folders, and a re-run skips what is complete.
#pragma once

#include <filesystem>
#include <iosfwd>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "app/command_line.hpp"
#include "app/resources.hpp"
#include "io/sweep_file.hpp"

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

/// The text of a GNU parallel job list: one shell command a line, output into the run's log.
std::string parallel_job_list(const SweepPlan& plan, const std::filesystem::path& covsim_binary,
                              bool overwrite);

/// The text of an sbatch job-array script: one array task per run, resources from the file.
std::string slurm_script(const SweepPlan& plan, const std::filesystem::path& covsim_binary,
                         bool overwrite);

/// Adds `sweep` to `covsim`. Its run returns the exit status (0 every run complete, 1 a run
/// failed, 128 + signal when interrupted) and throws UsageError (a bad COVSIM_MAX_MEMORY
/// too), SceneError or OutputRefused for bad input, before anything is written.
Subcommand add_sweep_command(CLI::App& covsim);

}  // namespace covsim
