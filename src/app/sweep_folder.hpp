// The sweep's folder: new, empty, or one this sweep wrote before. It holds the marker
// `.covsim-sweep`, the sweep file as it was (`sweep.yaml`), the run list (`runs.csv`), each
// run's log (`logs/<run>.log`), the Slurm output (`slurm/`) and the runs' folders.
#pragma once

#include <filesystem>

#include "covsim/app/sweep_plan.hpp"

namespace covsim {

/// Refuses (OutputRefused) a sweep folder that is not new, empty or this sweep's; touches nothing.
void check_sweep_folder(const SweepPlan& plan);

/// Checks the folder as check_sweep_folder does, then makes it ready for the runs: logs/,
/// slurm/, the marker, sweep.yaml and runs.csv.
void prepare_sweep_folder(const SweepPlan& plan);

/// `<out>/logs/<run>.log`, where each attempt at the run appends its output.
std::filesystem::path run_log(const SweepPlan& plan, const SweepRun& run);

/// Whether the run's folder holds a complete run of the run's very scene.
bool run_is_complete(const SweepRun& run);

}  // namespace covsim
