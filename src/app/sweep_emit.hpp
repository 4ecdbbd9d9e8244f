// A sweep's runs written out for another engine: a GNU parallel job list, or a Slurm job-array
// script. Each line runs `covsim run ... --skip-complete` with its output appended to the run's
// log, so that a job submitted again skips the complete runs and keeps their logs.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "covsim/app/sweep_plan.hpp"

namespace covsim {

/// argv as one shell line: each word quoted only when the shell would split or expand it, so
/// that the job lists stay readable.
std::string shell_line(const std::vector<std::string>& argv);

/// The text of a GNU parallel job list: one shell command a line, output into the run's log.
std::string parallel_job_list(const SweepPlan& plan, const std::filesystem::path& covsim_binary,
                              bool overwrite);

/// The text of an sbatch job-array script: one array task per run, resources from the file.
/// Throws OutputRefused for a sweep folder that an #SBATCH line cannot carry.
std::string slurm_script(const SweepPlan& plan, const std::filesystem::path& covsim_binary,
                         bool overwrite);

}  // namespace covsim
