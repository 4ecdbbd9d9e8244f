// `covsim sweep`: the runs a sweep file names, checked before any starts (app/sweep_plan.hpp),
// then run locally in N processes (app/sweep_runner.hpp) or written out as a GNU parallel job
// list or a Slurm job-array script (app/sweep_emit.hpp), into the sweep's folder
// (app/sweep_folder.hpp).
#pragma once

#include "covsim/app/command_line.hpp"

namespace covsim {

/// Adds `sweep` to `covsim`. Its run returns the exit status (0 every run complete, 1 a run
/// failed, 128 + signal when interrupted) and throws UsageError (a bad COVSIM_MAX_MEMORY
/// too), SceneError or OutputRefused for bad input, before anything is written.
Subcommand add_sweep_command(CLI::App& covsim);

}  // namespace covsim
